// Every RPC of spg.v1.Gripper (from the service descriptor) x every kind of caller: no identity,
// a wrong token, and each role's token. The expected role of each RPC is written here, from the
// issue's role list, independently of the server's rule table; an RPC that is added to the proto
// without an entry here fails MethodsAreAllListed. Leases are enabled and no call carries one,
// so a motion that passes the role check stops at LEASE_REQUIRED and nothing moves.
#include <google/protobuf/descriptor.h>

#include <set>

#include "fixture.hpp"
#include "spg/api/access.hpp"
#include "spg/v1/gripper.grpc.pb.h"

namespace spg::security_test {
namespace {

using grpc::StatusCode;

struct Expected {
  const char* role;  ///< the least role that may call it
  bool needs_lease;
};

const std::map<std::string, Expected>& expected() {
  static const std::map<std::string, Expected> e{
      {"GetState", {"observer", false}},         {"GetInfo", {"observer", false}},
      {"ListModels", {"observer", false}},       {"GetModel", {"observer", false}},
      {"ListProfiles", {"observer", false}},     {"GetProfile", {"observer", false}},
      {"ListTemplates", {"observer", false}},    {"GetTemplate", {"observer", false}},
      {"ListOperations", {"observer", false}},   {"FitSPAModel", {"operator", true}},
      {"SenseStiffness", {"operator", true}},    {"Grasp", {"operator", true}},
      {"Release", {"operator", true}},           {"SetActiveModel", {"operator", true}},
      {"ImportTemplate", {"operator", true}},    {"Stop", {"operator", false}},
      {"AcquireLease", {"operator", false}},     {"RetainLease", {"operator", false}},
      {"ReturnLease", {"operator", false}},      {"TakeLease", {"admin", false}},
      {"DeleteModel", {"admin", true}},          {"DeleteProfile", {"admin", true}},
      {"DeleteTemplate", {"admin", true}},       {"CalibrateCamera", {"operator", true}},
      {"FitSPAModelStream", {"operator", true}}, {"SenseStiffnessStream", {"operator", true}},
      {"GraspStream", {"operator", true}},
  };
  return e;
}

int rank(const std::string& role) {
  static const std::map<std::string, int> r{{"observer", 1}, {"operator", 2}, {"admin", 3}};
  return r.at(role);
}

std::vector<std::string> service_methods() {
  std::vector<std::string> names;
  const auto* service = google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(
      v1::Gripper::service_full_name());
  EXPECT_NE(service, nullptr);
  if (service == nullptr) return names;
  for (int i = 0; i < service->method_count(); ++i) names.push_back(service->method(i)->name());
  return names;
}

TEST(AccessMatrix, MethodsAreAllListed) {
  const auto methods = service_methods();
  ASSERT_GE(methods.size(), 27u);
  for (const auto& m : methods) {
    EXPECT_EQ(expected().count(m), 1u) << m << ": no expected role in this test";
    EXPECT_NE(api::find_rule(m), nullptr) << m << ": no rule in the server's table";
  }
  EXPECT_EQ(expected().size(), methods.size()) << "the test lists a method the proto lacks";
  EXPECT_EQ(api::method_rules().size(), methods.size()) << "the server lists a method too many";
}

class MatrixTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto c = base_config(dir_.path());
    c.auth.token_file = Pki::get().path("tokens.txt");
    c.leases.enabled = true;
    daemon_ = std::make_unique<server::Daemon>(c);
    channel_ = plain_channel(daemon_->address());
  }
  TempFolder dir_;
  std::unique_ptr<server::Daemon> daemon_;
  std::shared_ptr<grpc::Channel> channel_;
};

TEST_F(MatrixTest, EveryMethodEveryRole) {
  const std::vector<std::pair<std::string, std::string>> callers{
      {"observer-1", "observer"}, {"operator-1", "operator"}, {"admin-1", "admin"}};
  for (const auto& method : service_methods()) {
    const Expected want = expected().at(method);
    SCOPED_TRACE(method);
    // No identity and a wrong token: UNAUTHENTICATED.
    const Reply none = raw_call(channel_, method, {});
    EXPECT_EQ(none.status.error_code(), StatusCode::UNAUTHENTICATED) << none.status.error_message();
    const Reply wrong = raw_call(channel_, method, {{"authorization", "Bearer not-a-token"}});
    EXPECT_EQ(wrong.status.error_code(), StatusCode::UNAUTHENTICATED);
    EXPECT_EQ(wrong.detail.reason(), "TOKEN_INVALID");
    for (const auto& [name, role] : callers) {
      SCOPED_TRACE(role);
      const Reply r = raw_call(channel_, method, as(name));
      const auto code = r.status.error_code();
      if (rank(role) < rank(want.role)) {
        EXPECT_EQ(code, StatusCode::PERMISSION_DENIED) << r.status.error_message();
        EXPECT_EQ(r.detail.reason(), "ROLE_REQUIRED");
        EXPECT_NE(r.status.error_message().find("'" + std::string(want.role) + "'"),
                  std::string::npos)
            << r.status.error_message();
      } else if (want.needs_lease) {
        EXPECT_EQ(code, StatusCode::FAILED_PRECONDITION) << r.status.error_message();
        EXPECT_EQ(r.detail.reason(), "LEASE_REQUIRED");
      } else {
        EXPECT_NE(code, StatusCode::UNAUTHENTICATED) << r.status.error_message();
        EXPECT_NE(code, StatusCode::PERMISSION_DENIED) << r.status.error_message();
      }
    }
  }
}

TEST_F(MatrixTest, TokensValidInvalidAbsent) {
  v1::GetStateResponse state;
  EXPECT_TRUE(
      call(channel_, "GetState", as("observer-1"), v1::GetStateRequest{}, &state).status.ok());
  EXPECT_EQ(state.state().gripper_id(), "secure-gripper");
  // A valid token with one character changed, a token without "Bearer ", none at all.
  std::string token = Pki::get().token("admin-1");
  token[0] = token[0] == 'a' ? 'b' : 'a';
  for (const Metadata& md : std::vector<Metadata>{{{"authorization", "Bearer " + token}},
                                                  {{"authorization", Pki::get().token("admin-1")}},
                                                  {}}) {
    const Reply r = raw_call(channel_, "GetState", md);
    EXPECT_EQ(r.status.error_code(), StatusCode::UNAUTHENTICATED) << r.status.error_message();
    EXPECT_EQ(r.status.error_message().find(token), std::string::npos) << "token echoed";
  }
}

}  // namespace
}  // namespace spg::security_test
