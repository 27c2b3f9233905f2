#include "security.hpp"

#include <spdlog/spdlog.h>

#include <fstream>
#include <sstream>

#include "spg/core/error.hpp"

namespace spg::server {
namespace {

std::string read_pem(const std::string& key, const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  if (in) os << in.rdbuf();
  if (!in || os.str().find("-----BEGIN ") == std::string::npos)
    throw ConfigError(key, "cannot read a PEM file at '" + path + "'");
  return os.str();
}

}  // namespace

std::shared_ptr<grpc::ServerCredentials> server_credentials(const DaemonConfig& cfg) {
  const TlsConfig& t = cfg.tls;
  if (!t.enabled()) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions options;
  options.pem_key_cert_pairs.push_back({read_pem("tls.key", t.key), read_pem("tls.cert", t.cert)});
  if (!t.client_ca.empty()) {
    options.pem_root_certs = read_pem("tls.client_ca", t.client_ca);
    options.client_certificate_request =
        t.require_client_cert ? GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY
                              : GRPC_SSL_REQUEST_CLIENT_CERTIFICATE_AND_VERIFY;
  } else {
    options.client_certificate_request = GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE;
  }
  return grpc::SslServerCredentials(options);
}

api::AccessSettings access_settings(const DaemonConfig& cfg) {
  api::AccessSettings s;
  const AuthConfig& a = cfg.auth;
  if (!a.token_file.empty()) {
    try {
      s.tokens = access::TokenStore::load(a.token_file);
    } catch (const Error& e) {
      throw ConfigError("auth.token_file", e.what());
    }
    s.tokens_enabled = true;
  }
  for (const auto& [name, role] : a.identities) s.identities[name] = *access::parse_role(role);
  const bool any_identity = s.tokens_enabled || !cfg.tls.client_ca.empty();
  const std::string anonymous =
      !a.anonymous_role.empty() ? a.anonymous_role : (any_identity ? "none" : "admin");
  s.anonymous = *access::parse_role(anonymous);
  return s;
}

void log_security(const DaemonConfig& cfg, const api::AccessSettings& access) {
  const TlsConfig& t = cfg.tls;
  if (t.enabled())
    spdlog::info("gRPC over TLS{}", t.require_client_cert  ? " with required client certificates"
                                    : !t.client_ca.empty() ? " (client certificates verified)"
                                                           : "");
  else if (!is_loopback_listen(cfg.listen))
    spdlog::critical(
        "INSECURE: plaintext gRPC on the non-loopback address {} (insecure: true): anyone on the "
        "network can read the traffic{}",
        cfg.listen, access.anonymous != access::Role::kNone ? " and command the gripper" : "");
  else
    spdlog::info("gRPC in plaintext on loopback {}", cfg.listen);
  spdlog::info("access: {} token identities, {} certificate identities, anonymous callers: {}",
               access.tokens.size(), access.identities.size(), access::role_name(access.anonymous));
  if (cfg.leases.enabled) spdlog::info("leases enabled: timeout {} s", cfg.leases.timeout_s);
}

}  // namespace spg::server
