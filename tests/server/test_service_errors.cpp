// The service in-process over a real channel: first start, reads, and bad input that must be
// refused with the right code and reason while changing nothing.
#include <grpcpp/generic/generic_stub.h>

#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <thread>
#include <utility>

#include "grpc/health/v1/health.grpc.pb.h"
#include "service_fixture.hpp"

namespace spg::server::testing {
namespace {

using grpc::StatusCode;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST_F(ServiceTest, FirstStartHasTheShippedModelAndTemplates) {
  v1::ListModelsResponse models;
  auto c1 = ctx();
  ASSERT_TRUE(stub_->ListModels(c1.get(), {}, &models).ok());
  ASSERT_EQ(models.models_size(), 1);
  EXPECT_TRUE(models.models(0).active());
  EXPECT_EQ(models.models(0).source(), "builtin");
  EXPECT_EQ(models.models(0).lines_size(), 10);

  v1::ListTemplatesResponse templates;
  auto c2 = ctx();
  ASSERT_TRUE(stub_->ListTemplates(c2.get(), {}, &templates).ok());
  std::vector<std::string> labels;
  for (const auto& t : templates.templates()) labels.push_back(t.label());
  EXPECT_EQ(labels, (std::vector<std::string>{"medium", "slim", "thick", "thin"}));

  v1::GetInfoResponse info;
  auto c3 = ctx();
  ASSERT_TRUE(stub_->GetInfo(c3.get(), {}, &info).ok());
  EXPECT_EQ(info.gripper_id(), "test-gripper");
  EXPECT_EQ(info.driver_kind(), "mock");
  EXPECT_EQ(info.api_version(), "spg.v1");
  EXPECT_DOUBLE_EQ(info.limits().max_pressure_kpa(), 100.0);

  const v1::GripperState s = state();
  EXPECT_EQ(s.kind(), v1::GRIPPER_STATE_KIND_IDLE);
  EXPECT_EQ(s.active_model_id(), models.models(0).id());
}

TEST_F(ServiceTest, RestartDoesNotSeedAgain) {
  restart();
  v1::ListModelsResponse models;
  auto c = ctx();
  ASSERT_TRUE(stub_->ListModels(c.get(), {}, &models).ok());
  EXPECT_EQ(models.models_size(), 1);
}

TEST_F(ServiceTest, UnknownIdsAreNotFound) {
  v1::StiffnessProfile p;
  v1::GetProfileRequest req;
  req.set_id("profile-99");
  auto c = ctx();
  const grpc::Status s = stub_->GetProfile(c.get(), req, &p);
  EXPECT_EQ(s.error_code(), StatusCode::NOT_FOUND);
  EXPECT_EQ(detail_of(*c).reason(), "PROFILE_NOT_FOUND");

  v1::SpaModel m;
  v1::SetActiveModelRequest act;
  act.set_id("model-42");
  auto c2 = ctx();
  EXPECT_EQ(stub_->SetActiveModel(c2.get(), act, &m).error_code(), StatusCode::NOT_FOUND);
  EXPECT_EQ(detail_of(*c2).reason(), "MODEL_NOT_FOUND");

  v1::GraspRequest g;
  g.set_target_force_n(1.0);
  g.set_profile_id("profile-7");
  v1::GraspResponse gr;
  auto c3 = ctx();
  EXPECT_EQ(stub_->Grasp(c3.get(), g, &gr).error_code(), StatusCode::NOT_FOUND);
}

TEST_F(ServiceTest, GraspBeforeAnyProfileIsFailedPrecondition) {
  v1::GraspRequest g;
  g.set_target_force_n(1.0);
  v1::GraspResponse r;
  auto c = ctx();
  const grpc::Status s = stub_->Grasp(c.get(), g, &r);
  EXPECT_EQ(s.error_code(), StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(detail_of(*c).reason(), "NO_PROFILE");
  EXPECT_NE(s.error_message().find("[NO_PROFILE]"), std::string::npos);
}

TEST_F(ServiceTest, NanAndNegativeTargetsAreInvalidArguments) {
  struct Case {
    double force;
    const char* reason;
  };
  for (const Case& k : {Case{kNaN, "NOT_FINITE"}, Case{-1.0, "NEGATIVE_VALUE"},
                        Case{std::numeric_limits<double>::infinity(), "NOT_FINITE"}}) {
    v1::GraspRequest g;
    g.set_target_force_n(k.force);
    v1::GraspResponse r;
    auto c = ctx();
    EXPECT_EQ(stub_->Grasp(c.get(), g, &r).error_code(), StatusCode::INVALID_ARGUMENT);
    const auto d = detail_of(*c);
    EXPECT_EQ(d.reason(), k.reason);
    EXPECT_EQ(d.field(), "target_force_n");
  }
  v1::GraspRequest none;
  v1::GraspResponse r;
  auto c = ctx();
  EXPECT_EQ(stub_->Grasp(c.get(), none, &r).error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c).reason(), "MISSING_TARGET");
}

TEST_F(ServiceTest, BadSweepRequestsMoveNothingAndStoreNothing) {
  const auto refuse = [&](const v1::SenseStiffnessRequest& req, StatusCode code,
                          const char* reason) {
    v1::SenseStiffnessResponse r;
    auto c = ctx();
    EXPECT_EQ(stub_->SenseStiffness(c.get(), req, &r).error_code(), code) << reason;
    EXPECT_EQ(detail_of(*c).reason(), reason);
    EXPECT_EQ(detail_of(*c).field(), "pressures_kpa");
  };
  v1::SenseStiffnessRequest nan_req;
  nan_req.add_pressures_kpa(10);
  nan_req.add_pressures_kpa(kNaN);
  refuse(nan_req, StatusCode::INVALID_ARGUMENT, "NOT_FINITE");
  v1::SenseStiffnessRequest neg;
  neg.add_pressures_kpa(-10);
  neg.add_pressures_kpa(20);
  refuse(neg, StatusCode::INVALID_ARGUMENT, "NEGATIVE_VALUE");
  v1::SenseStiffnessRequest high;
  high.add_pressures_kpa(50);
  high.add_pressures_kpa(150);
  {
    v1::SenseStiffnessResponse r;
    auto c = ctx();
    EXPECT_EQ(stub_->SenseStiffness(c.get(), high, &r).error_code(), StatusCode::OUT_OF_RANGE);
    const auto d = detail_of(*c);
    EXPECT_EQ(d.reason(), "PRESSURE_OUT_OF_RANGE");
    EXPECT_DOUBLE_EQ(d.range().hi(), 100.0);
  }
  v1::SenseStiffnessRequest dup;
  dup.add_pressures_kpa(10);
  dup.add_pressures_kpa(20);
  dup.add_pressures_kpa(10);
  refuse(dup, StatusCode::INVALID_ARGUMENT, "DUPLICATE_PRESSURE");
  for (double rate : {-1.0, kNaN, 50.5}) {  // a ramp's rate: (0, 50] kPa/s, 0 the default
    v1::SenseStiffnessRequest ramp;
    ramp.set_mode(v1::SENSE_MODE_RAMP);
    ramp.set_ramp_rate_kpa_per_s(rate);
    v1::SenseStiffnessResponse r;
    auto c = ctx();
    EXPECT_EQ(stub_->SenseStiffness(c.get(), ramp, &r).error_code(), StatusCode::INVALID_ARGUMENT)
        << rate;
    EXPECT_EQ(detail_of(*c).reason(), "INVALID_PLAN");
    EXPECT_EQ(detail_of(*c).field(), "ramp_rate_kpa_per_s");
  }

  v1::ListProfilesResponse profiles;
  auto c = ctx();
  ASSERT_TRUE(stub_->ListProfiles(c.get(), {}, &profiles).ok());
  EXPECT_EQ(profiles.profiles_size(), 0);
  EXPECT_EQ(state().kind(), v1::GRIPPER_STATE_KIND_IDLE);
}

TEST_F(ServiceTest, MalformedTablesChangeNoStoredData) {
  for (const char* table : {"delta_s_mm,pressure_kpa,force_n\n1,abc,2\n", "garbage", ""}) {
    v1::FitSPAModelRequest req;
    req.set_table_csv(table);
    req.set_activate(true);
    v1::FitSPAModelResponse r;
    auto c = ctx();
    EXPECT_EQ(stub_->FitSPAModel(c.get(), req, &r).error_code(), StatusCode::INVALID_ARGUMENT)
        << table;
    EXPECT_EQ(detail_of(*c).field(), "table_csv");
    EXPECT_FALSE(detail_of(*c).reason().empty());
  }
  v1::ImportTemplateRequest imp;
  imp.set_table_csv("delta_o_mm,thin_n\n1,oops\n");
  imp.set_replace(true);
  v1::ImportTemplateResponse ir;
  auto c = ctx();
  EXPECT_EQ(stub_->ImportTemplate(c.get(), imp, &ir).error_code(), StatusCode::INVALID_ARGUMENT);

  v1::ListModelsResponse models;
  auto c2 = ctx();
  ASSERT_TRUE(stub_->ListModels(c2.get(), {}, &models).ok());
  EXPECT_EQ(models.models_size(), 1);
  EXPECT_TRUE(models.models(0).active());
  v1::GetTemplateRequest tq;
  tq.set_label("thin");
  v1::StiffnessTemplate thin;
  auto c3 = ctx();
  ASSERT_TRUE(stub_->GetTemplate(c3.get(), tq, &thin).ok());
  EXPECT_GT(thin.points_size(), 10);
}

TEST_F(ServiceTest, FitsTheStudyTableAndReportsRejectedPoints) {
  v1::FitSPAModelRequest req;
  req.set_table_csv(read_text(std::string(SPG_TEST_DATA) + "/spa_calibration_srt_m3064.csv"));
  req.set_name("study");
  v1::FitSPAModelResponse r;
  auto c = ctx();
  const grpc::Status s = stub_->FitSPAModel(c.get(), req, &r);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(r.model().lines_size(), 10);
  EXPECT_FALSE(r.model().active());
  bool outlier_at_4_8 = false;
  for (const auto& p : r.rejected_points())
    if (p.reason() == "OUTLIER" && std::abs(p.deflection_mm() - 4.8) < 1e-9 &&
        std::abs(p.pressure_kpa() - 10) < 1e-9)
      outlier_at_4_8 = true;
  EXPECT_TRUE(outlier_at_4_8) << "the study's typo at 4.8 mm / 10 kPa must be reported";
  for (const auto& l : r.model().lines()) {
    EXPECT_LT(l.slope_n_per_mm(), 0.0);
    EXPECT_GT(l.points_used(), 3);
  }
  // Stored, not active; activating it changes the state's active model.
  v1::SetActiveModelRequest act;
  act.set_id(r.model().id());
  v1::SpaModel m;
  auto c2 = ctx();
  ASSERT_TRUE(stub_->SetActiveModel(c2.get(), act, &m).ok());
  EXPECT_EQ(state().active_model_id(), r.model().id());
}

TEST_F(ServiceTest, HealthServiceServes) {
  auto channel = grpc::CreateChannel(daemon_->address(), grpc::InsecureChannelCredentials());
  // The health service is generic: call it without generated stubs of grpc.health.v1.
  grpc::GenericStub generic(channel);
  grpc::ClientContext c;
  c.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  grpc::ByteBuffer empty_request;  // HealthCheckRequest{service: ""} encodes to nothing
  grpc::Slice slice("", 0);
  empty_request = grpc::ByteBuffer(&slice, 1);
  grpc::ByteBuffer response;
  grpc::Status status;
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  generic.UnaryCall(&c, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &empty_request,
                    &response, [&](grpc::Status s) {
                      std::lock_guard<std::mutex> lock(m);
                      status = std::move(s);
                      done = true;
                      cv.notify_one();
                    });
  std::unique_lock<std::mutex> lock(m);
  cv.wait(lock, [&] { return done; });
  ASSERT_TRUE(status.ok()) << status.error_message();
  std::vector<grpc::Slice> slices;
  ASSERT_TRUE(response.Dump(&slices).ok());
  std::string bytes;
  for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  EXPECT_EQ(bytes, std::string("\x08\x01", 2));  // status: SERVING
}

// spgd's own health service (server/daemon/src/health.hpp) answers as gRPC's default one did.
TEST_F(ServiceTest, HealthCheckAndWatchFollowTheServingStatus) {
  namespace health = grpc::health::v1;
  auto stub = health::Health::NewStub(
      grpc::CreateChannel(daemon_->address(), grpc::InsecureChannelCredentials()));
  const auto deadline = [] { return std::chrono::system_clock::now() + std::chrono::seconds(30); };
  health::HealthCheckRequest unknown;
  unknown.set_service("no.such.Service");
  {
    grpc::ClientContext c;
    c.set_deadline(deadline());
    health::HealthCheckResponse r;
    EXPECT_EQ(stub->Check(&c, unknown, &r).error_code(), grpc::StatusCode::NOT_FOUND);
  }
  {
    grpc::ClientContext c;
    c.set_deadline(deadline());
    auto unknown_watch = stub->Watch(&c, unknown);
    health::HealthCheckResponse r;
    ASSERT_TRUE(unknown_watch->Read(&r));
    EXPECT_EQ(r.status(), health::HealthCheckResponse::SERVICE_UNKNOWN);
    c.TryCancel();
    while (unknown_watch->Read(&r)) {
    }
    EXPECT_EQ(unknown_watch->Finish().error_code(), grpc::StatusCode::CANCELLED);
  }
  grpc::ClientContext c;
  c.set_deadline(deadline());
  health::HealthCheckRequest gripper;
  gripper.set_service(v1::Gripper::service_full_name());
  auto watch = stub->Watch(&c, gripper);
  health::HealthCheckResponse r;
  ASSERT_TRUE(watch->Read(&r));
  EXPECT_EQ(r.status(), health::HealthCheckResponse::SERVING);
  // The shutdown ends the watch (after NOT_SERVING, unless the server's cancellation is first).
  std::thread stopper([this] { daemon_->shutdown(); });
  while (watch->Read(&r)) EXPECT_EQ(r.status(), health::HealthCheckResponse::NOT_SERVING);
  EXPECT_FALSE(watch->Finish().ok());
  stopper.join();
}

}  // namespace
}  // namespace spg::server::testing
