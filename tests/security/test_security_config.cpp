// The security keys of the daemon configuration: plaintext only on loopback unless insecure:
// true, TLS keys that go together, roles spelled right, paths resolved.
#include <gtest/gtest.h>

#include "spg/server/config.hpp"

namespace spg::server {
namespace {

std::string error_key(const std::string& yaml, std::string* message = nullptr) {
  try {
    parse_config(yaml, "/etc/spg");
  } catch (const ConfigError& e) {
    if (message) *message = e.what();
    return e.key();
  }
  return "";
}

TEST(SecurityConfig, PlaintextOnlyOnLoopback) {
  for (const char* host : {"127.0.0.1", "127.1.2.3", "localhost", "[::1]"})
    EXPECT_EQ(error_key(std::string("listen: \"") + host + ":0\""), "") << host;
  for (const char* host : {"0.0.0.0", "[::]", "10.1.2.3", "cell.example", "127.evil.example"}) {
    std::string msg;
    EXPECT_EQ(error_key(std::string("listen: \"") + host + ":50051\"", &msg), "listen") << host;
    EXPECT_NE(msg.find("plaintext"), std::string::npos) << msg;
    EXPECT_NE(msg.find("insecure: true"), std::string::npos) << msg;
  }
  const DaemonConfig c = parse_config("listen: 0.0.0.0:50051\ninsecure: true\n");
  EXPECT_TRUE(c.insecure);
  // With TLS any address may be bound.
  const DaemonConfig t =
      parse_config("listen: 0.0.0.0:50051\ntls: {cert: s.crt, key: s.key}\n", "/etc/spg");
  EXPECT_EQ(t.tls.cert, "/etc/spg/s.crt");
  EXPECT_EQ(t.tls.key, "/etc/spg/s.key");
  EXPECT_TRUE(t.tls.enabled());
}

TEST(SecurityConfig, KeysThatGoTogether) {
  EXPECT_EQ(error_key("tls: {cert: s.crt}"), "tls.key");
  EXPECT_EQ(error_key("tls: {key: s.key}"), "tls.cert");
  EXPECT_EQ(error_key("tls: {client_ca: ca.crt}"), "tls.client_ca");
  EXPECT_EQ(error_key("tls: {cert: s.crt, key: s.key, require_client_cert: true}"),
            "tls.require_client_cert");
  EXPECT_EQ(error_key("auth: {identities: {plc: operator}}"), "auth.identities");
  EXPECT_EQ(error_key("tls: {cert: a, key: b, colour: red}"), "tls.colour");
  EXPECT_EQ(error_key("leases: {enabled: true, timeout_s: 0}"), "leases.timeout_s");
  EXPECT_EQ(error_key("insecure: maybe"), "insecure");
}

TEST(SecurityConfig, RolesAndPaths) {
  const std::string tls = "tls: {cert: s.crt, key: s.key, client_ca: ca.crt}\n";
  EXPECT_EQ(error_key(tls + "auth: {identities: {plc: root}}"), "auth.identities.plc");
  EXPECT_EQ(error_key(tls + "auth: {identities: {plc: none}}"), "auth.identities.plc");
  EXPECT_EQ(error_key("auth: {anonymous_role: superuser}"), "auth.anonymous_role");
  const DaemonConfig c = parse_config(tls +
                                          "auth: {token_file: tokens.txt, anonymous_role: observer,"
                                          " identities: {plc: operator, boss: admin}}\n"
                                          "leases: {enabled: true, timeout_s: 2.5}\n",
                                      "/etc/spg");
  EXPECT_EQ(c.auth.token_file, "/etc/spg/tokens.txt");
  EXPECT_EQ(c.auth.anonymous_role, "observer");
  EXPECT_EQ(c.auth.identities.at("plc"), "operator");
  EXPECT_EQ(c.auth.identities.at("boss"), "admin");
  EXPECT_EQ(c.tls.client_ca, "/etc/spg/ca.crt");
  EXPECT_FALSE(c.tls.require_client_cert);
  EXPECT_TRUE(c.leases.enabled);
  EXPECT_DOUBLE_EQ(c.leases.timeout_s, 2.5);
  // Defaults: no TLS, no tokens, no leases (the loopback Quick start).
  const DaemonConfig d = parse_config("");
  EXPECT_FALSE(d.tls.enabled());
  EXPECT_TRUE(d.auth.token_file.empty());
  EXPECT_FALSE(d.leases.enabled);
  EXPECT_FALSE(d.insecure);
}

}  // namespace
}  // namespace spg::server
