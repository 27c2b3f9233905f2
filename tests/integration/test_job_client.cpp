// The full job through the C++ client against a real spgd (mock driver), one daemon per tube:
// fit the model from the study's table, sense, check the profile and classification, grasp by
// force, deformation and pressure in open and closed loop, release.
#include <gtest/gtest.h>

#include "checks.hpp"
#include "daemon.hpp"
#include "spg/client/client.hpp"

namespace spg::test {
namespace {

using namespace std::chrono_literals;

class JobClient : public ::testing::TestWithParam<std::string> {};

v1::GraspRequest by_force(double n, const std::string& profile, bool closed) {
  v1::GraspRequest r;
  r.set_target_force_n(n);
  r.set_profile_id(profile);
  r.set_closed_loop(closed);
  return r;
}

v1::GraspRequest by_deformation(double mm, const std::string& profile, bool closed) {
  v1::GraspRequest r;
  r.set_target_deformation_mm(mm);
  r.set_profile_id(profile);
  r.set_closed_loop(closed);
  return r;
}

TEST_P(JobClient, FitSenseClassifyGraspRelease) {
  const std::string tube = GetParam();
  TempDir dir("spg-job-" + tube);
  const auto options = DaemonOptions::for_object(tube);
  Daemon daemon(dir.path(), options);
  const MockTruth truth(options.driver);
  const client::Client c({daemon.address(), 60s});

  const auto info = c.get_info();
  EXPECT_EQ(info.driver_kind(), "mock");
  EXPECT_EQ(info.api_version(), "spg.v1");

  v1::FitSPAModelRequest fit_request;
  fit_request.set_table_csv(read_data("spa_calibration_srt_m3064.csv"));
  fit_request.set_activate(true);
  fit_request.set_name("study table");
  const auto fit = c.fit_model(fit_request);
  expect_model_matches_study(fit);
  EXPECT_TRUE(fit.model().active());
  EXPECT_EQ(c.get_state().state().active_model_id(), fit.model().id());

  const auto sensed = c.sense();
  const auto& profile = sensed.profile();
  expect_profile_matches_truth(profile, truth, tube);
  EXPECT_EQ(profile.model_id(), fit.model().id());
  EXPECT_EQ(c.get_state().state().latest_profile_id(), profile.id());
  ASSERT_GE(accepted_steps(profile), 3);

  // Targets in the middle of what the profile reaches.
  const double force_n = 0.5 * max_accepted_force_n(profile);
  const double deformation_mm = 0.5 * max_accepted_deformation_mm(profile);

  // Dry run: the plan only, nothing moves.
  auto dry = by_force(force_n, profile.id(), false);
  dry.set_dry_run(true);
  const auto planned = c.grasp(dry);
  EXPECT_EQ(planned.outcome(), v1::GRASP_OUTCOME_PLANNED);
  EXPECT_NEAR(planned.plan().predicted_force_n(), force_n, 1e-3);
  EXPECT_NEAR(c.get_state().state().commanded_pressure_kpa(), 0.0, 1e-9);

  expect_force_grasp(c.grasp(by_force(force_n, profile.id(), false)), force_n, Loop::kOpen, truth);
  EXPECT_EQ(c.get_state().state().kind(), v1::GRIPPER_STATE_KIND_HOLDING);
  c.release();
  expect_force_grasp(c.grasp(by_force(force_n, profile.id(), true)), force_n, Loop::kClosed, truth);
  c.release();
  expect_deformation_grasp(c.grasp(by_deformation(deformation_mm, profile.id(), false)),
                           deformation_mm, Loop::kOpen, truth);
  c.release();
  expect_deformation_grasp(c.grasp(by_deformation(deformation_mm, profile.id(), true)),
                           deformation_mm, Loop::kClosed, truth);
  c.release();
  v1::GraspRequest by_pressure;
  by_pressure.set_target_pressure_kpa(45.0);  // between swept steps: interpolated
  expect_pressure_grasp(c.grasp(by_pressure), 45.0, truth);

  const auto released = c.release();
  EXPECT_LT(released.pressure_kpa(), 1.0);
  const auto state = c.get_state().state();
  EXPECT_EQ(state.kind(), v1::GRIPPER_STATE_KIND_IDLE);
  EXPECT_NEAR(state.commanded_pressure_kpa(), 0.0, 1e-9);

  // The stored profile is the one returned.
  const auto stored = c.get_profile(profile.id());
  EXPECT_EQ(stored.SerializeAsString(), profile.SerializeAsString());
  EXPECT_EQ(daemon.stop(), 0) << daemon.log();
}

INSTANTIATE_TEST_SUITE_P(Tubes, JobClient, ::testing::Values("thin", "slim", "medium", "thick"));

}  // namespace
}  // namespace spg::test
