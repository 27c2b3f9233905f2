// Motions through the service: one at a time, Stop interrupts, cancellation and deadlines stop a
// sweep and leave the daemon ready; reads are not blocked by a running sweep.
#include <atomic>
#include <cmath>
#include <future>

#include "service_fixture.hpp"

namespace spg::server::testing {
namespace {

using grpc::StatusCode;

bool busy_sensing(const v1::GripperState& s) {
  return s.kind() == v1::GRIPPER_STATE_KIND_BUSY && s.operation() == "SenseStiffness";
}
bool idle(const v1::GripperState& s) { return s.operation().empty(); }

TEST_F(ServiceTest, SenseThenGraspOnTheProfile) {
  const auto sensed = sense_ok();
  const auto& p = sensed.profile();
  EXPECT_EQ(p.id(), "profile-1");
  EXPECT_EQ(p.steps_size(), 11);
  EXPECT_GT(p.gap_mm(), 0.0);
  EXPECT_GT(p.object_width_mm(), 15.0);
  EXPECT_FALSE(p.classification().label().empty());
  EXPECT_EQ(p.classification().ranking_size(), 4);
  EXPECT_EQ(state().latest_profile_id(), p.id());

  // Dry run: a plan, nothing moves.
  v1::GraspRequest dry;
  dry.set_target_force_n(0.5);
  dry.set_dry_run(true);
  v1::GraspResponse planned;
  auto c = ctx();
  ASSERT_TRUE(stub_->Grasp(c.get(), dry, &planned).ok());
  EXPECT_EQ(planned.outcome(), v1::GRASP_OUTCOME_PLANNED);
  EXPECT_GT(planned.plan().pressure_kpa(), 0.0);
  EXPECT_LE(planned.plan().pressure_kpa(), 100.0);
  EXPECT_NEAR(planned.plan().predicted_force_n(), 0.5, 1e-6);
  EXPECT_TRUE(std::isnan(planned.measured_deformation_mm()));

  // An unreachable force: OUT_OF_RANGE with the reachable range.
  v1::GraspRequest far;
  far.set_target_force_n(50.0);
  v1::GraspResponse r;
  auto c2 = ctx();
  EXPECT_EQ(stub_->Grasp(c2.get(), far, &r).error_code(), StatusCode::OUT_OF_RANGE);
  const auto d = detail_of(*c2);
  EXPECT_EQ(d.reason(), "TARGET_UNREACHABLE");
  EXPECT_EQ(d.field(), "target_force_n");
  EXPECT_GT(d.range().hi(), 0.0);
  EXPECT_LT(d.range().hi(), 50.0);

  // Open loop by pressure: applied and held.
  v1::GraspRequest byp;
  byp.set_target_pressure_kpa(40);
  v1::GraspResponse held;
  auto c3 = ctx();
  const grpc::Status s = stub_->Grasp(c3.get(), byp, &held);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(held.outcome(), v1::GRASP_OUTCOME_APPLIED);
  EXPECT_DOUBLE_EQ(held.applied_pressure_kpa(), 40.0);
  EXPECT_EQ(state().kind(), v1::GRIPPER_STATE_KIND_HOLDING);

  v1::ReleaseResponse rel;
  auto c4 = ctx();
  ASSERT_TRUE(stub_->Release(c4.get(), {}, &rel).ok());
  EXPECT_EQ(state().kind(), v1::GRIPPER_STATE_KIND_IDLE);
}

TEST_F(ServiceTest, SecondMotionIsAbortedAndReadsAreNotBlocked) {
  auto sweep_ctx = ctx();
  v1::SenseStiffnessResponse sweep;
  auto running = std::async(std::launch::async,
                            [&] { return stub_->SenseStiffness(sweep_ctx.get(), {}, &sweep); });
  ASSERT_TRUE(wait_state(busy_sensing));
  // Reads answer while the sweep runs.
  v1::GetInfoResponse info;
  auto ci = ctx();
  EXPECT_TRUE(stub_->GetInfo(ci.get(), {}, &info).ok());
  // A second motion is refused, naming the running one.
  v1::GraspRequest g;
  g.set_target_pressure_kpa(20);
  v1::GraspResponse gr;
  auto cg = ctx();
  const grpc::Status refused = stub_->Grasp(cg.get(), g, &gr);
  EXPECT_EQ(refused.error_code(), StatusCode::ABORTED);
  EXPECT_EQ(detail_of(*cg).reason(), "MOTION_IN_PROGRESS");
  EXPECT_EQ(detail_of(*cg).running_operation(), "SenseStiffness");
  EXPECT_NE(refused.error_message().find("SenseStiffness"), std::string::npos);
  v1::SenseStiffnessResponse sr;
  auto cs = ctx();
  EXPECT_EQ(stub_->SenseStiffness(cs.get(), {}, &sr).error_code(), StatusCode::ABORTED);

  const grpc::Status first = running.get();
  EXPECT_TRUE(first.ok()) << first.error_message();
  EXPECT_EQ(sweep.profile().steps_size(), 11);
}

TEST_F(ServiceTest, StopInterruptsASweepAndVents) {
  auto sweep_ctx = ctx();
  v1::SenseStiffnessResponse sweep;
  auto running = std::async(std::launch::async,
                            [&] { return stub_->SenseStiffness(sweep_ctx.get(), {}, &sweep); });
  ASSERT_TRUE(wait_state(busy_sensing));
  v1::StopResponse stop;
  auto c = ctx();
  ASSERT_TRUE(stub_->Stop(c.get(), {}, &stop).ok());
  EXPECT_EQ(stop.interrupted_operation(), "SenseStiffness");
  const grpc::Status s = running.get();
  EXPECT_EQ(s.error_code(), StatusCode::ABORTED);
  EXPECT_EQ(detail_of(*sweep_ctx).reason(), "STOPPED");
  EXPECT_TRUE(wait_state(idle));
  EXPECT_DOUBLE_EQ(state().commanded_pressure_kpa(), 0.0);
  // Nothing half-done was stored, and the next motion runs.
  v1::ListProfilesResponse profiles;
  auto cl = ctx();
  ASSERT_TRUE(stub_->ListProfiles(cl.get(), {}, &profiles).ok());
  EXPECT_EQ(profiles.profiles_size(), 0);
  EXPECT_EQ(sense_ok().profile().steps_size(), 11);
}

TEST_F(ServiceTest, ClientCancelStopsTheSweepAndTheNextCallSucceeds) {
  auto sweep_ctx = ctx();
  v1::SenseStiffnessResponse sweep;
  auto running = std::async(std::launch::async,
                            [&] { return stub_->SenseStiffness(sweep_ctx.get(), {}, &sweep); });
  ASSERT_TRUE(wait_state(busy_sensing));
  sweep_ctx->TryCancel();
  EXPECT_EQ(running.get().error_code(), StatusCode::CANCELLED);
  ASSERT_TRUE(wait_state(idle));  // the server noticed, vented and released the gripper
  v1::ListOperationsResponse ops;
  auto co = ctx();
  ASSERT_TRUE(stub_->ListOperations(co.get(), {}, &ops).ok());
  bool logged_cancel = false;
  for (const auto& op : ops.operations())
    if (op.name() == "SenseStiffness" && op.status_code() == "CANCELLED") logged_cancel = true;
  EXPECT_TRUE(logged_cancel);
  EXPECT_EQ(sense_ok().profile().steps_size(), 11);
}

TEST_F(ServiceTest, DeadlineMidSweepStopsItAndTheNextCallSucceeds) {
  auto short_ctx = ctx(std::chrono::milliseconds(400));
  v1::SenseStiffnessResponse sweep;
  const grpc::Status s = stub_->SenseStiffness(short_ctx.get(), {}, &sweep);
  EXPECT_EQ(s.error_code(), StatusCode::DEADLINE_EXCEEDED);
  ASSERT_TRUE(wait_state(idle));
  EXPECT_DOUBLE_EQ(state().commanded_pressure_kpa(), 0.0);
  EXPECT_EQ(sense_ok().profile().id(), "profile-1");
}

TEST_F(ServiceTest, StoredDataSurvivesARestart) {
  const auto sensed = sense_ok();
  restart();
  v1::GetProfileRequest q;
  q.set_id(sensed.profile().id());
  v1::StiffnessProfile p;
  auto c = ctx();
  ASSERT_TRUE(stub_->GetProfile(c.get(), q, &p).ok());
  EXPECT_EQ(p.steps_size(), sensed.profile().steps_size());
  EXPECT_DOUBLE_EQ(p.gap_mm(), sensed.profile().gap_mm());
  EXPECT_EQ(p.classification().label(), sensed.profile().classification().label());
  EXPECT_EQ(state().latest_profile_id(), sensed.profile().id());
}

}  // namespace
}  // namespace spg::server::testing

namespace spg::server::testing {
namespace {

TEST_F(ServiceTest, ClosedLoopGraspReachesTheForceInTheMocksTruth) {
  sense_ok();
  v1::GraspRequest g;
  g.set_target_force_n(1.0);
  g.set_closed_loop(true);
  v1::GraspResponse r;
  auto c = ctx();
  const grpc::Status s = stub_->Grasp(c.get(), g, &r);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(r.outcome(), v1::GRASP_OUTCOME_CONVERGED);
  EXPECT_GE(r.iterations_size(), 1);
  const auto truth = state().mock_truth();
  EXPECT_NEAR(0.5 * (truth.left_force_n() + truth.right_force_n()), 1.0, 0.05);
  EXPECT_NEAR(r.measured_force_n(), 1.0, 0.05);
}

TEST_F(ServiceTest, OpenLoopGraspByDeformationIsNearTheTruth) {
  sense_ok();
  v1::GraspRequest g;
  g.set_target_deformation_mm(2.0);
  v1::GraspResponse r;
  auto c = ctx();
  const grpc::Status s = stub_->Grasp(c.get(), g, &r);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(r.outcome(), v1::GRASP_OUTCOME_APPLIED);
  EXPECT_NEAR(r.plan().predicted_deformation_mm(), 2.0, 1e-6);
  const auto truth = state().mock_truth();
  // The study's open-loop accuracy for deformation: within 0.5 mm.
  EXPECT_NEAR(0.5 * (truth.left_deformation_mm() + truth.right_deformation_mm()), 2.0, 0.5);
  EXPECT_NEAR(r.measured_deformation_mm(), 2.0, 0.5);
}

}  // namespace
}  // namespace spg::server::testing

namespace spg::server::testing {
namespace {

TEST_F(ServiceTest, FitsAModelOnTheMocksRig) {
  v1::FitSPAModelRequest req;
  auto* g = req.mutable_rig_grid();
  g->set_deflection_start_mm(0);
  g->set_deflection_stop_mm(4);
  g->set_deflection_step_mm(1);
  g->set_pressure_start_kpa(20);
  g->set_pressure_stop_kpa(60);
  g->set_pressure_step_kpa(20);
  req.set_activate(true);
  v1::FitSPAModelResponse r;
  auto c = ctx();
  const grpc::Status s = stub_->FitSPAModel(c.get(), req, &r);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(r.model().source(), "rig");
  ASSERT_EQ(r.model().lines_size(), 3);
  EXPECT_DOUBLE_EQ(r.model().lines(0).pressure_kpa(), 20.0);
  EXPECT_DOUBLE_EQ(r.model().lines(2).pressure_kpa(), 60.0);
  for (const auto& l : r.model().lines()) EXPECT_LT(l.slope_n_per_mm(), 0.0);
  EXPECT_EQ(state().active_model_id(), r.model().id());
  EXPECT_DOUBLE_EQ(state().commanded_pressure_kpa(), 0.0);

  v1::FitSPAModelRequest bad = req;
  bad.mutable_rig_grid()->set_deflection_step_mm(-1);
  auto c2 = ctx();
  EXPECT_EQ(stub_->FitSPAModel(c2.get(), bad, &r).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c2).field(), "rig_grid.deflection_step_mm");
}

TEST_F(ServiceTest, AFingerSideOutOfRangeIsInvalidSideAndChangesNothing) {
  v1::SetActiveModelRequest q;
  q.set_id("model-1");
  q.set_side(static_cast<v1::FingerSide>(3));
  v1::SpaModel m;
  auto c = ctx();
  const grpc::Status s = stub_->SetActiveModel(c.get(), q, &m);
  EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c).reason(), "INVALID_SIDE");
  EXPECT_EQ(detail_of(*c).field(), "side");

  v1::FitSPAModelRequest fit;
  fit.mutable_rig_grid();
  fit.set_side(static_cast<v1::FingerSide>(-2));
  v1::FitSPAModelResponse r;
  auto c2 = ctx();
  EXPECT_EQ(stub_->FitSPAModel(c2.get(), fit, &r).error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(detail_of(*c2).reason(), "INVALID_SIDE");
  EXPECT_DOUBLE_EQ(state().commanded_pressure_kpa(), 0.0);
  EXPECT_EQ(state().left_active_model_id(), "model-1");
  EXPECT_EQ(state().right_active_model_id(), "model-1");
}

TEST_F(ServiceTest, ARigFitForTheFingerTheRigDoesNotBlockIsFailedPrecondition) {
  v1::FitSPAModelRequest fit;
  fit.mutable_rig_grid();               // the study's grid, if it ran
  fit.set_side(v1::FINGER_SIDE_RIGHT);  // the mock's rig is on the left
  fit.set_activate(true);
  v1::FitSPAModelResponse r;
  auto c = ctx();
  EXPECT_EQ(stub_->FitSPAModel(c.get(), fit, &r).error_code(), StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(detail_of(*c).reason(), "RIG_SIDE_UNREACHABLE");
  const auto st = state();
  EXPECT_DOUBLE_EQ(st.commanded_pressure_kpa(), 0.0);
  EXPECT_NEAR(st.mock_truth().true_pressure_kpa(), 0.0, 0.5);
  EXPECT_EQ(st.right_active_model_id(), "model-1");
}

TEST_F(ServiceTest, ClosedLoopGraspByDeformation) {
  sense_ok();
  v1::GraspRequest g;
  g.set_target_deformation_mm(1.5);
  g.set_closed_loop(true);
  v1::GraspResponse r;
  auto c = ctx();
  const grpc::Status s = stub_->Grasp(c.get(), g, &r);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(r.outcome(), v1::GRASP_OUTCOME_CONVERGED);
  const auto truth = state().mock_truth();
  EXPECT_NEAR(0.5 * (truth.left_deformation_mm() + truth.right_deformation_mm()), 1.5, 0.3);
}

}  // namespace
}  // namespace spg::server::testing
