// Bad input gets a clear error and changes nothing: unreachable targets (OUT_OF_RANGE with the
// range), NaN and negative values (INVALID_ARGUMENT naming the field), unknown ids (NOT_FOUND),
// malformed tables (INVALID_ARGUMENT, lists unchanged), a grasp before any profile
// (FAILED_PRECONDITION). Through the C++ client and through spgctl's exit status and stderr
// (plain, and one JSON object with --json).
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "checks.hpp"
#include "daemon.hpp"
#include "spg/client/client.hpp"
#include "spgctl_runner.hpp"

namespace spg::test {
namespace {

using namespace std::chrono_literals;
using client::RpcError;

/// Everything a failed call must leave as it was.
struct Snapshot {
  v1::GripperStateKind kind{};
  double commanded_kpa = 0.0;
  std::string active_model;
  std::string latest_profile;
  std::vector<std::string> models;
  std::vector<std::string> profiles;
  std::vector<std::string> templates;

  static Snapshot of(const client::Client& c) {
    Snapshot s;
    const auto st = c.get_state().state();
    s.kind = st.kind();
    s.commanded_kpa = st.commanded_pressure_kpa();
    s.active_model = st.active_model_id();
    s.latest_profile = st.latest_profile_id();
    const auto models_list = c.list_models();
    for (const auto& m : models_list.models()) s.models.push_back(m.id());
    const auto profiles_list = c.list_profiles();
    for (const auto& p : profiles_list.profiles()) s.profiles.push_back(p.id());
    const auto templates_list = c.list_templates();
    for (const auto& t : templates_list.templates()) s.templates.push_back(t.label());
    return s;
  }
  bool operator==(const Snapshot& o) const {
    return kind == o.kind && commanded_kpa == o.commanded_kpa && active_model == o.active_model &&
           latest_profile == o.latest_profile && models == o.models && profiles == o.profiles &&
           templates == o.templates;
  }
};

/// Runs `call`, expects an RpcError with `code` and returns it.
RpcError expect_error(const std::function<void()>& call, grpc::StatusCode code,
                      const std::string& what) {
  try {
    call();
  } catch (const RpcError& e) {
    EXPECT_EQ(e.code(), code) << what << ": " << e.what();
    EXPECT_FALSE(e.reason().empty()) << what << ": no stable reason in " << e.what();
    return e;
  }
  ADD_FAILURE() << what << ": succeeded, expected " << client::status_code_name(code);
  return RpcError(grpc::StatusCode::OK, "", {});
}

v1::GraspRequest force(double n) {
  v1::GraspRequest r;
  r.set_target_force_n(n);
  return r;
}
v1::GraspRequest deformation(double mm) {
  v1::GraspRequest r;
  r.set_target_deformation_mm(mm);
  return r;
}
v1::GraspRequest pressure(double kpa) {
  v1::GraspRequest r;
  r.set_target_pressure_kpa(kpa);
  return r;
}

TEST(ErrorsBeforeProfile, GraspIsAFailedPreconditionAndChangesNothing) {
  TempDir dir("spg-err-noprofile");
  Daemon daemon(dir.path(), DaemonOptions::for_object("medium"));
  const client::Client c({daemon.address(), 60s});
  const auto before = Snapshot::of(c);
  EXPECT_TRUE(before.profiles.empty());
  expect_error([&] { c.grasp(force(1.0)); }, grpc::StatusCode::FAILED_PRECONDITION, "force");
  auto dry = deformation(1.0);
  dry.set_dry_run(true);
  expect_error([&] { c.grasp(dry); }, grpc::StatusCode::FAILED_PRECONDITION, "deformation");
  EXPECT_TRUE(Snapshot::of(c) == before);

  const Spgctl ctl(daemon.address(), dir.path());
  const auto r = ctl.run({"grasp", "--force", "1.0"}, false);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("FAILED_PRECONDITION: ", 0), 0u) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

/// One daemon with a sensed profile for the rest (sensing once keeps the suite short).
class Errors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("spg-err");
    daemon_ = new Daemon(dir_->path(), DaemonOptions::for_object("medium"));
    client_ = new client::Client({daemon_->address(), 60s});
    profile_ = new v1::StiffnessProfile(client_->sense().profile());
  }
  static void TearDownTestSuite() {
    delete profile_;
    delete client_;
    delete daemon_;
    delete dir_;
  }
  void SetUp() override { before_ = Snapshot::of(c()); }
  void TearDown() override { EXPECT_TRUE(Snapshot::of(c()) == before_) << "state changed"; }
  static const client::Client& c() { return *client_; }

  static TempDir* dir_;
  static Daemon* daemon_;
  static client::Client* client_;
  static v1::StiffnessProfile* profile_;
  Snapshot before_;
};
TempDir* Errors::dir_ = nullptr;
Daemon* Errors::daemon_ = nullptr;
client::Client* Errors::client_ = nullptr;
v1::StiffnessProfile* Errors::profile_ = nullptr;

TEST_F(Errors, UnreachableForceIsOutOfRangeWithTheRange) {
  for (bool dry : {false, true}) {
    auto request = force(50.0);
    request.set_dry_run(dry);
    const auto e =
        expect_error([&] { c().grasp(request); }, grpc::StatusCode::OUT_OF_RANGE, "50 N");
    EXPECT_EQ(e.detail().field(), "target_force_n");
    ASSERT_TRUE(e.detail().has_range());
    // The reachable range is what the profile reaches: its largest accepted force.
    EXPECT_GE(e.detail().range().lo(), 0.0);
    EXPECT_LT(e.detail().range().hi(), 50.0);
    EXPECT_NEAR(e.detail().range().hi(), max_accepted_force_n(*profile_), 0.1);
    EXPECT_NE(e.status_message().find("50"), std::string::npos) << e.status_message();
  }
  const auto e =
      expect_error([&] { c().grasp(deformation(30.0)); }, grpc::StatusCode::OUT_OF_RANGE, "30 mm");
  EXPECT_EQ(e.detail().field(), "target_deformation_mm");
  EXPECT_TRUE(e.detail().has_range());
  const auto p =
      expect_error([&] { c().grasp(pressure(150.0)); }, grpc::StatusCode::OUT_OF_RANGE, "150 kPa");
  EXPECT_EQ(p.detail().field(), "target_pressure_kpa");
  EXPECT_DOUBLE_EQ(p.detail().range().hi(), 100.0);
}

TEST_F(Errors, NanAndNegativeTargetsAreInvalidArguments) {
  const double nan = std::nan("");
  const std::vector<std::pair<std::string, v1::GraspRequest>> cases{
      {"target_force_n", force(nan)},
      {"target_force_n", force(-1.0)},
      {"target_deformation_mm", deformation(nan)},
      {"target_deformation_mm", deformation(-0.5)},
      {"target_pressure_kpa", pressure(nan)},
      {"target_pressure_kpa", pressure(-10.0)},
      {"target_force_n", force(INFINITY)}};
  for (const auto& entry : cases) {
    const auto& [field, request] = entry;
    const auto e = expect_error([&] { c().grasp(entry.second); },
                                grpc::StatusCode::INVALID_ARGUMENT, request.ShortDebugString());
    EXPECT_EQ(e.detail().field(), field) << request.ShortDebugString();
  }
  v1::SenseStiffnessRequest sweep;
  for (double p : {0.0, nan, 20.0}) sweep.add_pressures_kpa(p);
  expect_error([&] { c().sense(sweep); }, grpc::StatusCode::INVALID_ARGUMENT, "sweep with NaN");
  sweep.set_pressures_kpa(1, -20.0);
  expect_error([&] { c().sense(sweep); }, grpc::StatusCode::INVALID_ARGUMENT, "negative sweep");
}

TEST_F(Errors, UnknownIdsAreNotFound) {
  auto request = force(0.5);
  request.set_profile_id("profile-does-not-exist");
  expect_error([&] { c().grasp(request); }, grpc::StatusCode::NOT_FOUND, "grasp");
  expect_error([&] { c().get_profile("profile-does-not-exist"); }, grpc::StatusCode::NOT_FOUND,
               "profile");
  expect_error([&] { c().get_model("model-does-not-exist"); }, grpc::StatusCode::NOT_FOUND,
               "model");
  expect_error([&] { c().set_active_model("model-does-not-exist"); }, grpc::StatusCode::NOT_FOUND,
               "activate");
  expect_error([&] { c().get_template("no-such-tube"); }, grpc::StatusCode::NOT_FOUND, "template");
}

TEST_F(Errors, MalformedTablesAreInvalidAndStoreNothing) {
  const std::vector<std::string> tables{"",
                                        "# only a comment\n",
                                        "delta_s_mm,pressure_kpa,force_n\n",
                                        "deflection,p,f\n1,10,0.2\n",
                                        "delta_s_mm,pressure_kpa,force_n\n1.0,10\n",
                                        "delta_s_mm,pressure_kpa,force_n\n1.0,ten,0.2\n",
                                        "delta_s_mm,pressure_kpa,force_n\n1.0,10,0.2,7\n"};
  for (const auto& table : tables) {
    v1::FitSPAModelRequest request;
    request.set_table_csv(table);
    request.set_activate(true);
    expect_error([&] { c().fit_model(request); }, grpc::StatusCode::INVALID_ARGUMENT,
                 "table '" + table + "'");
  }
  for (const std::string table : {"", "delta_o_mm,x_n\n1,oops\n", "delta_o_mm\n1\n"}) {
    v1::ImportTemplateRequest request;
    request.set_table_csv(table);
    expect_error([&] { c().import_template(request); }, grpc::StatusCode::INVALID_ARGUMENT,
                 "template table '" + table + "'");
  }
}

TEST_F(Errors, SpgctlPrintsTheCodeAndReasonAndExitsNonZero) {
  const Spgctl ctl(daemon_->address(), dir_->path());
  const auto bad = dir_->path() / "bad.csv";
  write_file(bad, "delta_s_mm,pressure_kpa,force_n\n1.0,ten,0.2\n");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"grasp", "--force", "50"}, "OUT_OF_RANGE: "},
      {{"grasp", "--force", "nan"}, "INVALID_ARGUMENT: "},
      {{"grasp", "--force", "-1"}, "INVALID_ARGUMENT: "},
      {{"grasp", "--deformation", "-0.5", "--dry-run"}, "INVALID_ARGUMENT: "},
      {{"grasp", "--force", "0.5", "--profile", "nope"}, "NOT_FOUND: "},
      {{"profiles", "show", "nope"}, "NOT_FOUND: "},
      {{"models", "activate", "nope"}, "NOT_FOUND: "},
      {{"fit-model", "--table", bad.string()}, "INVALID_ARGUMENT: "}};
  for (const auto& [args, prefix] : cases) {
    const auto r = ctl.run(args, false);
    EXPECT_EQ(r.exit_code, 1) << Spgctl::join(args);
    EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << Spgctl::join(args) << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    // --json: the same failure as one JSON object on stderr, stdout empty, exit 1.
    const auto j = ctl.run(args, true);
    EXPECT_EQ(j.exit_code, 1) << Spgctl::join(args);
    EXPECT_TRUE(j.out.empty()) << j.out;
    google::protobuf::Struct e;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(j.err, &e).ok()) << j.err;
    const auto& f = e.fields();
    EXPECT_EQ(f.at("code").string_value() + ": ", prefix) << j.err;
    EXPECT_FALSE(f.at("reason").string_value().empty()) << j.err;
    EXPECT_EQ(f.at("message").string_value().rfind('[', 0), std::string::npos) << j.err;
    const auto& details = f.at("details").list_value().values();
    ASSERT_GE(details.size(), 2) << j.err;  // ErrorInfo first, ..., spg.v1.ErrorDetail last
    const auto& info = details.Get(0).struct_value().fields();
    EXPECT_EQ(info.at("@type").string_value(), "type.googleapis.com/google.rpc.ErrorInfo");
    EXPECT_EQ(info.at("reason").string_value(), f.at("reason").string_value());
    EXPECT_EQ(info.at("domain").string_value(), "spg");
  }
  {  // A named field: ErrorInfo metadata and BadRequest in the JSON details.
    const auto j = ctl.run({"grasp", "--force", "50"}, true);
    google::protobuf::Struct e;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(j.err, &e).ok()) << j.err;
    EXPECT_EQ(e.fields().at("code_number").number_value(), 11);
    EXPECT_EQ(e.fields().at("reason").string_value(), "TARGET_UNREACHABLE");
    const auto& details = e.fields().at("details").list_value().values();
    ASSERT_EQ(details.size(), 3) << j.err;
    EXPECT_EQ(details.Get(0)
                  .struct_value()
                  .fields()
                  .at("metadata")
                  .struct_value()
                  .fields()
                  .at("field")
                  .string_value(),
              "target_force_n");
    const auto& bad_request = details.Get(1).struct_value().fields();
    EXPECT_EQ(bad_request.at("@type").string_value(), "type.googleapis.com/google.rpc.BadRequest");
    EXPECT_EQ(bad_request.at("field_violations")
                  .list_value()
                  .values(0)
                  .struct_value()
                  .fields()
                  .at("field")
                  .string_value(),
              "target_force_n");
  }
  // The message carries the reachable range: "OUT_OF_RANGE: TARGET_UNREACHABLE: ... 0..x".
  const auto r = ctl.run({"grasp", "--force", "50"}, false);
  EXPECT_NE(r.err.find("target_force_n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(".."), std::string::npos) << r.err;
}

}  // namespace
}  // namespace spg::test
