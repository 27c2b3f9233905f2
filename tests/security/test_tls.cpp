// gRPC over TLS and mutual TLS with the test PKI: the handshake with and without a client
// certificate, a server certificate from a CA the client does not trust, a client certificate
// from a CA the server does not trust, plaintext against TLS, and identities from the
// certificate's CN mapped to roles.
#include "fixture.hpp"
#include "spg/v1/gripper.grpc.pb.h"

namespace spg::security_test {
namespace {

using grpc::StatusCode;

class TlsTest : public ::testing::Test {
 protected:
  void start(bool require_client_cert) {
    const Pki& pki = Pki::get();
    auto c = base_config(dir_.path());
    c.tls.cert = pki.path("server.crt");
    c.tls.key = pki.path("server.key");
    c.tls.client_ca = pki.path("ca.crt");
    c.tls.require_client_cert = require_client_cert;
    c.auth.token_file = pki.path("tokens.txt");
    c.auth.identities = {{"observer-1", "observer"}, {"operator-1", "operator"}};  // no admin-1
    daemon_ = std::make_unique<server::Daemon>(c);
  }
  Reply state(const std::shared_ptr<grpc::Channel>& ch, const Metadata& md = {}) {
    v1::GetStateResponse r;
    return call(ch, "GetState", md, v1::GetStateRequest{}, &r);
  }
  std::string addr() const { return daemon_->address(); }
  TempFolder dir_;
  std::unique_ptr<server::Daemon> daemon_;
};

TEST_F(TlsTest, MutualTlsIdentityFromTheCertificate) {
  start(true);
  const auto op = tls_channel(addr(), "ca.crt", "operator-1");
  EXPECT_TRUE(state(op).status.ok()) << state(op).status.error_message();
  // The CN is the identity: operator-1 may move, observer-1 may only read.
  v1::GraspResponse g;
  v1::GraspRequest dry;
  dry.set_target_pressure_kpa(20);
  dry.set_dry_run(true);
  EXPECT_TRUE(call(op, "Grasp", {}, dry, &g).status.ok());
  const auto obs = tls_channel(addr(), "ca.crt", "observer-1");
  EXPECT_TRUE(state(obs).status.ok());
  const Reply denied = call(obs, "Grasp", {}, dry, &g);
  EXPECT_EQ(denied.status.error_code(), StatusCode::PERMISSION_DENIED);
  EXPECT_NE(denied.status.error_message().find("'operator'"), std::string::npos);
  EXPECT_NE(denied.status.error_message().find("observer-1"), std::string::npos);
  // A certificate the CA signed whose name has no role: authenticated, allowed nothing.
  const Reply unmapped = state(tls_channel(addr(), "ca.crt", "admin-1"));
  EXPECT_EQ(unmapped.status.error_code(), StatusCode::PERMISSION_DENIED);
  EXPECT_NE(unmapped.status.error_message().find("'none'"), std::string::npos);
}

TEST_F(TlsTest, RequiredClientCertificateRefusesOthers) {
  start(true);
  // No client certificate: the handshake fails (also with a valid token).
  EXPECT_EQ(state(tls_channel(addr(), "ca.crt", "")).status.error_code(), StatusCode::UNAVAILABLE);
  EXPECT_EQ(state(tls_channel(addr(), "ca.crt", ""), as("admin-1")).status.error_code(),
            StatusCode::UNAVAILABLE);
  // A client certificate from the wrong CA (same CN as a real identity).
  EXPECT_EQ(state(tls_channel(addr(), "ca.crt", "rogue")).status.error_code(),
            StatusCode::UNAVAILABLE);
  // The client does not trust the server's CA.
  EXPECT_EQ(state(tls_channel(addr(), "wrong-ca.crt", "operator-1")).status.error_code(),
            StatusCode::UNAVAILABLE);
  // Plaintext against the TLS port.
  EXPECT_EQ(state(plain_channel(addr()), as("admin-1")).status.error_code(),
            StatusCode::UNAVAILABLE);
}

TEST_F(TlsTest, OptionalClientCertificateTokenOverTls) {
  start(false);
  // Without a client certificate the handshake succeeds; the identity is then the token.
  const auto ch = tls_channel(addr(), "ca.crt", "");
  const Reply none = state(ch);
  EXPECT_EQ(none.status.error_code(), StatusCode::UNAUTHENTICATED) << none.status.error_message();
  EXPECT_TRUE(state(ch, as("admin-1")).status.ok());
  // A certificate from the wrong CA is still refused when offered.
  EXPECT_EQ(state(tls_channel(addr(), "ca.crt", "rogue")).status.error_code(),
            StatusCode::UNAVAILABLE);
  // Leases are off in this configuration: the lease RPCs say so.
  v1::AcquireLeaseResponse l;
  const Reply r = call(ch, "AcquireLease", as("operator-1"), v1::AcquireLeaseRequest{}, &l);
  EXPECT_EQ(r.status.error_code(), StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(r.detail.reason(), "LEASES_DISABLED");
}

}  // namespace
}  // namespace spg::security_test
