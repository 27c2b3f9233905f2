// Two fingers, two models (issue 11, section 5) on a real spgd with the mock driver: each finger's
// model fitted on the calibration rig (the mock's rig is on one side: the left finger with
// rig_side left, then spgd restarted on the same database with rig_side right for the right
// finger), SenseStiffness against the mock's ground truth, an asymmetric mock (left finger 15 %
// stronger) against a symmetric one, and the old behaviour (one model for both fingers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "daemon.hpp"
#include "spg/client/client.hpp"
#include "truth.hpp"

namespace spg::test {
namespace {

using namespace std::chrono_literals;

// Steps whose deformation is beyond this in truth are left out (the tips sink into the tube
// there, as in checks.cpp).
constexpr double kOcclusionMm = 3.8;

std::map<std::string, std::string> driver(double left_force_scale, const std::string& rig_side) {
  return {{"object", "medium"},
          {"time_scale", "50"},
          {"clock", "stepped"},
          {"seed", "3"},
          {"left_force_scale", std::to_string(left_force_scale)},
          {"rig_side", rig_side}};
}

/// The rig grid: 0..8 mm in 0.5 mm steps x 10..100 kPa in 10 kPa steps (170 points).
v1::FitSPAModelRequest rig_fit(v1::FingerSide side) {
  v1::FitSPAModelRequest r;
  auto* g = r.mutable_rig_grid();
  g->set_deflection_start_mm(0.0);
  g->set_deflection_stop_mm(8.0);
  g->set_deflection_step_mm(0.5);
  g->set_pressure_start_kpa(10.0);
  g->set_pressure_stop_kpa(100.0);
  g->set_pressure_step_kpa(10.0);
  r.set_side(side);
  r.set_activate(true);
  r.set_name(side == v1::FINGER_SIDE_LEFT ? "left rig" : "right rig");
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Median absolute errors of a sensed profile against the mock's truth at each accepted step.
struct Errors {
  double force_n = NAN;        ///< per-side forces (left and right steps pooled)
  double mean_force_n = NAN;   ///< the step's force (mean of the sides)
  double right_force_n = NAN;  ///< the right finger's force alone
  double stiffness_n_per_mm = NAN;
  int steps = 0;
};

Errors errors_of(const v1::StiffnessProfile& p, const MockTruth& truth) {
  std::vector<double> side_force, force, right, stiffness;
  Errors e;
  for (const auto& s : p.steps()) {
    if (!s.accepted()) continue;
    const Equilibrium t = truth.at(s.pressure_kpa());
    if (!t.touching || std::max(t.left_deformation_mm, t.right_deformation_mm) > kOcclusionMm)
      continue;
    ++e.steps;
    side_force.push_back(std::fabs(s.left_force_n() - t.left_force_n));
    side_force.push_back(std::fabs(s.right_force_n() - t.right_force_n));
    force.push_back(std::fabs(s.force_n() - t.force_n));
    right.push_back(std::fabs(s.right_force_n() - t.right_force_n));
    if (std::isfinite(s.smoothed_stiffness_n_per_mm()))
      stiffness.push_back(std::fabs(s.smoothed_stiffness_n_per_mm() - t.stiffness_n_per_mm));
  }
  e.force_n = median(side_force);
  e.mean_force_n = median(force);
  e.right_force_n = median(right);
  e.stiffness_n_per_mm = median(stiffness);
  return e;
}

v1::SenseStiffnessRequest per_side_sweep() {
  v1::SenseStiffnessRequest r;
  r.set_deflection_source(v1::DEFLECTION_SOURCE_PER_SIDE);
  return r;
}

struct CaseResult {
  Errors per_finger;  ///< each finger's own rig model
  Errors one_model;   ///< the left finger's model for both (the behaviour before issue 11)
  std::string left_model, right_model;
};

/// Fits the left finger (rig left), restarts spgd on the same database with the rig on the
/// right, fits the right finger, senses with each finger's model and then with one model.
CaseResult run_case(const std::string& name, double left_force_scale) {
  TempDir dir("spg-fingers-" + name);
  CaseResult out;
  {
    DaemonOptions o;
    o.driver = driver(left_force_scale, "left");
    Daemon d(dir.path(), o);
    const client::Client c({d.address(), 120s});
    out.left_model = c.fit_model(rig_fit(v1::FINGER_SIDE_LEFT)).model().id();
    const auto st = c.get_state().state();
    EXPECT_EQ(st.left_active_model_id(), out.left_model);
    EXPECT_EQ(st.right_active_model_id(), "model-1") << "the right finger keeps the built-in";
    EXPECT_EQ(d.stop(), 0);
  }
  DaemonOptions o;
  o.driver = driver(left_force_scale, "right");
  {
    Daemon d(dir.path(), o);
    const client::Client c({d.address(), 120s});
    out.right_model = c.fit_model(rig_fit(v1::FINGER_SIDE_RIGHT)).model().id();
    const auto st = c.get_state().state();
    EXPECT_EQ(st.left_active_model_id(), out.left_model) << "kept across the restart";
    EXPECT_EQ(st.right_active_model_id(), out.right_model);
    EXPECT_EQ(st.active_model_id(), out.left_model);
    EXPECT_EQ(d.stop(), 0);
  }
  // The mock's rig stage stays where the calibration left it (0 mm, blocking its tip), as a
  // rig left mounted would: sense after a restart (same parameters, the stage not engaged).
  Daemon d(dir.path(), o);
  const MockTruth truth(o.driver);
  const client::Client c({d.address(), 120s});
  auto st = c.get_state().state();
  EXPECT_EQ(st.left_active_model_id(), out.left_model);
  EXPECT_EQ(st.right_active_model_id(), out.right_model);

  const auto sensed = c.sense(per_side_sweep()).profile();
  EXPECT_EQ(sensed.model_id(), out.left_model + "," + out.right_model);
  out.per_finger = errors_of(sensed, truth);

  c.set_active_model(out.left_model);  // UNSPECIFIED: both fingers, as before issue 11
  st = c.get_state().state();
  EXPECT_EQ(st.right_active_model_id(), out.left_model);
  const auto one = c.sense(per_side_sweep()).profile();
  EXPECT_EQ(one.model_id(), out.left_model);
  out.one_model = errors_of(one, truth);
  for (const auto* e : {&out.per_finger, &out.one_model}) {
    std::printf(
        "[ figure ] %s, %s: median |F side - truth| %.4f N (right finger %.4f N), "
        "|F - truth| %.4f N, |k - truth| %.4f N/mm over %d steps\n",
        name.c_str(), e == &out.per_finger ? "a model per finger" : "one model", e->force_n,
        e->right_force_n, e->mean_force_n, e->stiffness_n_per_mm, e->steps);
  }
  return out;
}

// Margins. The two cases differ in more than the asymmetry: two independent rig fits of two
// different fingers (load-cell noise, the linear regime of a stronger finger), and other operating
// points (the stronger left finger deforms the tube further, where its curve is steeper and
// sensing's smoothing window sees more curvature). So the asymmetric errors are held to the
// symmetric ones times 1.5 plus a floor of the noise the mock adds per step (the camera's 0.3 px
// is about 0.02 mm of deflection: 0.01 N of force, 0.03 N/mm of stiffness at these slopes).
constexpr double kRelativeMargin = 1.5;
constexpr double kForceFloorN = 0.01;
constexpr double kStiffnessFloorNPerMm = 0.03;

TEST(FingerModels, AsymmetricFingersAreSensedWithinTheSymmetricAccuracy) {
  const CaseResult sym = run_case("symmetric", 1.0);
  const CaseResult asym = run_case("asymmetric", 1.15);
  ASSERT_GE(sym.per_finger.steps, 3);
  ASSERT_GE(asym.per_finger.steps, 3);
  EXPECT_LE(asym.per_finger.force_n, kRelativeMargin * sym.per_finger.force_n + kForceFloorN);
  EXPECT_LE(asym.per_finger.mean_force_n,
            kRelativeMargin * sym.per_finger.mean_force_n + kForceFloorN);
  EXPECT_LE(asym.per_finger.stiffness_n_per_mm,
            kRelativeMargin * sym.per_finger.stiffness_n_per_mm + kStiffnessFloorNPerMm);
  // One model for both fingers on the asymmetric mock: the right finger's force is read with the
  // left finger's (15 % stronger) line, so its error and the step force's are measurably larger:
  // more than three times those of a model per finger, and beyond the noise floor.
  EXPECT_GT(asym.one_model.right_force_n, 3.0 * asym.per_finger.right_force_n);
  EXPECT_GT(asym.one_model.right_force_n - asym.per_finger.right_force_n, 3 * kForceFloorN);
  EXPECT_GT(asym.one_model.mean_force_n, 3.0 * asym.per_finger.mean_force_n);
  EXPECT_GT(asym.one_model.mean_force_n - asym.per_finger.mean_force_n, 3 * kForceFloorN);
  // On the symmetric mock one model is as good as two (both fit the same finger shape).
  EXPECT_LE(sym.one_model.force_n, kRelativeMargin * sym.per_finger.force_n + kForceFloorN);
}

TEST(FingerModels, ARigFitForTheUnblockedFingerIsRefusedBeforeAnythingMoves) {
  TempDir dir("spg-fingers-unreachable");
  DaemonOptions o;
  o.driver = driver(1.0, "left");
  Daemon d(dir.path(), o);
  const client::Client c({d.address(), 60s});
  try {
    c.fit_model(rig_fit(v1::FINGER_SIDE_RIGHT));
    ADD_FAILURE() << "a rig fit for the right finger ran with the rig on the left";
  } catch (const client::RpcError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::FAILED_PRECONDITION) << e.what();
    EXPECT_EQ(e.reason(), "RIG_SIDE_UNREACHABLE") << e.what();
  }
  const auto st = c.get_state().state();
  EXPECT_DOUBLE_EQ(st.commanded_pressure_kpa(), 0.0);
  EXPECT_NEAR(st.mock_truth().true_pressure_kpa(), 0.0, 0.5) << "the pressure never rose";
  EXPECT_EQ(st.right_active_model_id(), "model-1");
  EXPECT_EQ(c.list_models().models_size(), 1) << "nothing stored";
}

}  // namespace
}  // namespace spg::test
