// The full job through the spgctl binary (--json parsed back into the proto messages), one daemon
// per tube, with the JSON field names cell-controller scripts rely on, the human tables and plot.
#include <gtest/gtest.h>

#include "checks.hpp"
#include "daemon.hpp"
#include "spgctl_runner.hpp"

namespace spg::test {
namespace {

class JobSpgctl : public ::testing::TestWithParam<std::string> {};

std::string fixed(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}

TEST_P(JobSpgctl, FitSenseClassifyGraspPlotRelease) {
  const std::string tube = GetParam();
  TempDir dir("spg-ctl-" + tube);
  const auto options = DaemonOptions::for_object(tube);
  Daemon daemon(dir.path(), options);
  const MockTruth truth(options.driver);
  const Spgctl ctl(daemon.address(), dir.path());

  const auto info = ctl.call<v1::GetInfoResponse>({"info"});
  EXPECT_EQ(info.driver_kind(), "mock");

  std::string json;
  const auto table = (data_dir() / "spa_calibration_srt_m3064.csv").string();
  const auto fit =
      ctl.call<v1::FitSPAModelResponse>({"fit-model", "--table", table, "--activate"}, &json);
  expect_model_matches_study(fit);
  expect_json_keys(json, {"model", "lines", "pressure_kpa", "slope_n_per_mm", "intercept_n",
                          "rejected_points", "deflection_mm", "force_n", "reason"});

  const auto sensed = ctl.call<v1::SenseStiffnessResponse>({"sense"}, &json);
  const auto& profile = sensed.profile();
  expect_profile_matches_truth(profile, truth, tube);
  expect_json_keys(json, {"profile", "id", "gap_mm", "object_width_mm", "steps", "pressure_kpa",
                          "deflection_mm", "symmetric_deflection_mm", "left_deflection_mm",
                          "right_deflection_mm", "force_n", "deformation_mm", "stiffness_n_per_mm",
                          "accepted", "reason", "classification", "label", "score", "ranking"});
  EXPECT_EQ(profile.model_id(), fit.model().id());

  // The human table of the stored profile names the classification.
  const auto shown = ctl.run({"profiles", "show", profile.id()}, false);
  EXPECT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_NE(shown.out.find("classification: " + tube), std::string::npos) << shown.out;

  const double force_n = 0.5 * max_accepted_force_n(profile);
  const double deformation_mm = 0.5 * max_accepted_deformation_mm(profile);
  expect_force_grasp(ctl.call<v1::GraspResponse>({"grasp", "--force", fixed(force_n)}, &json),
                     std::stod(fixed(force_n)), Loop::kOpen, truth);
  expect_json_keys(json, {"plan", "pressure_kpa", "predicted_deformation_mm", "predicted_force_n",
                          "outcome", "measured_deformation_mm"});
  ctl.call<v1::ReleaseResponse>({"release"});
  expect_force_grasp(ctl.call<v1::GraspResponse>({"grasp", "--force", fixed(force_n),
                                                  "--closed-loop", "--profile", profile.id()}),
                     std::stod(fixed(force_n)), Loop::kClosed, truth);
  ctl.call<v1::ReleaseResponse>({"release"});
  expect_deformation_grasp(
      ctl.call<v1::GraspResponse>({"grasp", "--deformation", fixed(deformation_mm)}),
      std::stod(fixed(deformation_mm)), Loop::kOpen, truth);
  ctl.call<v1::ReleaseResponse>({"release"});
  expect_deformation_grasp(ctl.call<v1::GraspResponse>(
                               {"grasp", "--deformation", fixed(deformation_mm), "--closed-loop"}),
                           std::stod(fixed(deformation_mm)), Loop::kClosed, truth);
  ctl.call<v1::ReleaseResponse>({"release"});
  expect_pressure_grasp(ctl.call<v1::GraspResponse>({"grasp", "--pressure", "65"}), 65.0, truth);

  const auto png = dir.path() / "profile.png";
  const auto plotted = ctl.run({"plot", profile.id(), "--out", png.string()}, false);
  EXPECT_EQ(plotted.exit_code, 0) << plotted.err;
  const std::string bytes = read_file(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");

  const auto released = ctl.call<v1::ReleaseResponse>({"release"});
  EXPECT_LT(released.pressure_kpa(), 1.0);
  const auto state = ctl.call<v1::GetStateResponse>({"state"});
  EXPECT_EQ(state.state().kind(), v1::GRIPPER_STATE_KIND_IDLE);

  // Listings through the human tables.
  for (const std::vector<std::string>& args : {std::vector<std::string>{"models", "list"},
                                               {"profiles", "list"},
                                               {"templates", "list"},
                                               {"operations"},
                                               {"info"},
                                               {"state"}}) {
    const auto r = ctl.run(args, false);
    EXPECT_EQ(r.exit_code, 0) << Spgctl::join(args) << ": " << r.err;
    EXPECT_FALSE(r.out.empty()) << Spgctl::join(args);
  }
  // A model per finger: the built-in model-1 for the right finger only; state shows both.
  const auto act = ctl.run({"models", "activate", "model-1", "--side", "right"}, false);
  EXPECT_EQ(act.exit_code, 0) << act.err;
  EXPECT_NE(act.out.find("active model (right finger): model-1"), std::string::npos) << act.out;
  const auto st = ctl.run({"state"}, false);
  EXPECT_NE(st.out.find("left_model"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find(fit.model().id()), std::string::npos) << st.out;
  const auto at = st.out.find("right_model");
  ASSERT_NE(at, std::string::npos) << st.out;
  EXPECT_NE(st.out.substr(at, st.out.find('\n', at) - at).find("model-1"), std::string::npos)
      << st.out;
  const auto json_state = ctl.call<v1::GetStateResponse>({"state"});
  EXPECT_EQ(json_state.state().left_active_model_id(), fit.model().id());
  EXPECT_EQ(json_state.state().right_active_model_id(), "model-1");
  // The listing says which finger each model is active for.
  const auto listed = ctl.run({"models", "list"}, false);
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  const auto line_of = [&](const std::string& id) {
    const auto pos = listed.out.find(id + " ");
    return pos == std::string::npos ? std::string()
                                    : listed.out.substr(pos, listed.out.find('\n', pos) - pos);
  };
  EXPECT_NE(line_of("model-1").find(" right "), std::string::npos) << listed.out;
  EXPECT_NE(line_of(fit.model().id()).find(" left "), std::string::npos) << listed.out;
  EXPECT_EQ(daemon.stop(), 0) << daemon.log();
}

TEST(RigSpgctl, FitModelByTheCalibrationRigRecoversTheMocksActuator) {
  TempDir dir("spg-ctl-rig");
  const auto options = DaemonOptions::for_object("none");
  Daemon daemon(dir.path(), options);
  const MockTruth truth(options.driver);
  const Spgctl ctl(daemon.address(), dir.path());
  const auto fit =
      ctl.call<v1::FitSPAModelResponse>({"fit-model", "--rig", "--deflections", "0", "6", "1",
                                         "--pressures", "20", "100", "20", "--name", "rig"});
  EXPECT_EQ(fit.model().source(), "rig");
  EXPECT_FALSE(fit.model().active()) << "not asked to activate";
  ASSERT_EQ(fit.model().lines_size(), 5);
  for (const auto& line : fit.model().lines()) {
    const double p = line.pressure_kpa();
    const double b = truth.model_force_n(0.0, p);
    const double a = (truth.model_force_n(5.0, p) - b) / 5.0;
    // The load cell reads with 0.002 N noise and 0.001 N resolution.
    EXPECT_NEAR(line.intercept_n(), b, 0.01) << p << " kPa";
    EXPECT_NEAR(line.slope_n_per_mm(), a, 0.003) << p << " kPa";
  }
}

INSTANTIATE_TEST_SUITE_P(Tubes, JobSpgctl, ::testing::Values("thin", "slim", "medium", "thick"));

}  // namespace
}  // namespace spg::test
