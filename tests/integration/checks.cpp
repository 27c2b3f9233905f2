#include "checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace spg::test {
namespace {

// Tolerances. The mock's camera adds 0.1 px of noise at 190 mm depth and the daemon senses with
// the model fitted from the study's table while the mock follows the shipped SRT M3064 model, so
// sensed values differ a little from the exact equilibrium:
constexpr double kDeflectionTolMm = 0.25;  // per step, sensed vs true tip deflection
constexpr double kForceTolN = 0.10;        // per step, sensed vs true force
constexpr double kGapTolMm = 0.30;         // sensed vs configured gap
constexpr double kWidthTolMm = 0.50;       // sensed vs configured object width
constexpr double kOcclusionMm = 3.8;       // tips sink into the tube beyond ~4 mm: not checked
constexpr double kModelMaxDeflectionMm = 10.0;
// Grasps. Open loop inherits the profile's errors (the study saw up to 0.5 mm and 0.9 N);
// closed loop must reach the 0.05 N on force.
constexpr double kOpenForceTolN = 0.15;
constexpr double kOpenDeformationTolMm = 0.30;
constexpr double kClosedForceTolN = 0.05;
constexpr double kClosedDeformationTolMm = 0.10;

}  // namespace

double max_accepted_force_n(const v1::StiffnessProfile& p) {
  double m = 0.0;
  for (const auto& s : p.steps()) {
    if (s.accepted()) m = std::max(m, s.force_n());
  }
  return m;
}

double max_accepted_deformation_mm(const v1::StiffnessProfile& p) {
  double m = 0.0;
  for (const auto& s : p.steps()) {
    if (s.accepted()) m = std::max(m, s.deformation_mm());
  }
  return m;
}

int accepted_steps(const v1::StiffnessProfile& p) {
  return static_cast<int>(std::count_if(p.steps().begin(), p.steps().end(),
                                        [](const v1::ProfileStep& s) { return s.accepted(); }));
}

void expect_model_matches_study(const v1::FitSPAModelResponse& fit) {
  const auto published = published_fit();
  ASSERT_EQ(fit.model().lines_size(), 10) << "one line per calibrated pressure 10..100 kPa";
  for (const auto& line : fit.model().lines()) {
    const auto it = published.find(line.pressure_kpa());
    ASSERT_NE(it, published.end()) << line.pressure_kpa();
    // docs/method.md, SPA model: the fit reproduces the published coefficients to about the third
    // decimal; 50 kPa is not reproducible and 60 kPa's published intercept is a typo.
    if (line.pressure_kpa() == 50.0) continue;
    EXPECT_NEAR(line.slope_n_per_mm(), it->second.first, 0.006) << line.pressure_kpa() << " kPa";
    if (line.pressure_kpa() != 60.0) {
      EXPECT_NEAR(line.intercept_n(), it->second.second, 0.02) << line.pressure_kpa() << " kPa";
    }
    EXPECT_GT(line.points_used(), 10);
    EXPECT_GT(line.slope_ci95_n_per_mm(), 0.0);
  }
  // The table's evident typo (0.61 N at 4.8 mm / 10 kPa) is reported, as are the zero forces.
  bool typo = false;
  int zeros = 0;
  for (const auto& r : fit.rejected_points()) {
    if (r.pressure_kpa() == 10.0 && std::fabs(r.deflection_mm() - 4.8) < 1e-9 &&
        std::fabs(r.force_n() - 0.61) < 1e-9) {
      typo = true;
      EXPECT_EQ(r.reason(), "OUTLIER");
    }
    if (r.force_n() == 0.0) {
      ++zeros;
      EXPECT_EQ(r.reason(), "NO_CONTACT");
    }
  }
  EXPECT_TRUE(typo) << "0.61 N at 4.8 mm / 10 kPa not reported";
  EXPECT_GT(zeros, 0);
}

void expect_profile_matches_truth(const v1::StiffnessProfile& p, const MockTruth& truth,
                                  const std::string& tube) {
  EXPECT_FALSE(p.id().empty());
  ASSERT_EQ(p.steps_size(), 11) << "the study's sweep 0, 10, ..., 100 kPa";
  for (int i = 0; i < p.steps_size(); ++i) EXPECT_DOUBLE_EQ(p.steps(i).pressure_kpa(), 10.0 * i);
  EXPECT_NEAR(p.gap_mm(), truth.gap_mm(), kGapTolMm);
  EXPECT_NEAR(p.object_width_mm(), truth.object_width_mm(), kWidthTolMm);
  EXPECT_GE(accepted_steps(p), 3) << tube;

  const Curve study = compression_curve(tube);
  for (const auto& s : p.steps()) {
    const Equilibrium t = truth.at(s.pressure_kpa());
    const std::string where = tube + " at " + std::to_string(s.pressure_kpa()) + " kPa";
    if (!t.touching || t.deflection_mm < truth.gap_mm() - kDeflectionTolMm) {
      EXPECT_FALSE(s.accepted()) << where << ": no contact in truth";
      continue;
    }
    if (t.deflection_mm > kModelMaxDeflectionMm + kDeflectionTolMm) {
      EXPECT_FALSE(s.accepted()) << where << ": beyond the model's 10 mm in truth";
      continue;
    }
    if (!s.accepted() || t.deformation_mm > kOcclusionMm) continue;
    EXPECT_NEAR(s.deflection_mm(), t.deflection_mm, kDeflectionTolMm) << where;
    EXPECT_NEAR(s.deformation_mm(), t.deformation_mm, kDeflectionTolMm) << where;
    EXPECT_NEAR(s.force_n(), t.force_n, kForceTolN) << where;
    // The study's compression curve at the sensed deformation; the tolerance grows with the
    // curve's slope times the deformation tolerance.
    const double f_study = study.at(s.deformation_mm());
    if (std::isfinite(f_study)) {
      const double slope = (study.at(std::min(s.deformation_mm() + 0.1, study.x.back())) -
                            study.at(std::max(s.deformation_mm() - 0.1, 0.0))) /
                           0.2;
      EXPECT_NEAR(s.force_n(), f_study, kForceTolN + kDeflectionTolMm * std::fabs(slope))
          << where << " vs compression test";
    }
  }
  EXPECT_EQ(p.classification().label(), tube);
  ASSERT_GE(p.classification().ranking_size(), 4);
  EXPECT_EQ(p.classification().ranking(0).label(), tube);
  EXPECT_GT(p.classification().score(), p.classification().ranking(1).score());
}

void expect_force_grasp(const v1::GraspResponse& r, double target_n, Loop loop,
                        const MockTruth& truth) {
  EXPECT_NEAR(r.plan().predicted_force_n(), target_n, 1e-3) << "the plan inverts the prediction";
  EXPECT_EQ(r.outcome(),
            loop == Loop::kClosed ? v1::GRASP_OUTCOME_CONVERGED : v1::GRASP_OUTCOME_APPLIED);
  if (loop == Loop::kOpen) {
    EXPECT_NEAR(r.applied_pressure_kpa(), r.plan().pressure_kpa(), 0.11);
  }
  const Equilibrium t = truth.at(r.applied_pressure_kpa());
  EXPECT_TRUE(t.touching);
  EXPECT_NEAR(t.force_n, target_n, loop == Loop::kClosed ? kClosedForceTolN : kOpenForceTolN)
      << "true force at " << r.applied_pressure_kpa() << " kPa";
  if (std::isfinite(r.measured_deformation_mm()) && t.deformation_mm < kOcclusionMm) {
    EXPECT_NEAR(r.measured_deformation_mm(), t.deformation_mm, kDeflectionTolMm);
  }
}

void expect_deformation_grasp(const v1::GraspResponse& r, double target_mm, Loop loop,
                              const MockTruth& truth) {
  EXPECT_NEAR(r.plan().predicted_deformation_mm(), target_mm, 1e-3);
  EXPECT_EQ(r.outcome(),
            loop == Loop::kClosed ? v1::GRASP_OUTCOME_CONVERGED : v1::GRASP_OUTCOME_APPLIED);
  const Equilibrium t = truth.at(r.applied_pressure_kpa());
  EXPECT_NEAR(t.deformation_mm, target_mm,
              loop == Loop::kClosed ? kClosedDeformationTolMm : kOpenDeformationTolMm)
      << "true deformation at " << r.applied_pressure_kpa() << " kPa";
}

void expect_pressure_grasp(const v1::GraspResponse& r, double pressure_kpa,
                           const MockTruth& truth) {
  EXPECT_NEAR(r.plan().pressure_kpa(), pressure_kpa, 1e-9);
  EXPECT_NEAR(r.applied_pressure_kpa(), pressure_kpa, 0.11);
  EXPECT_EQ(r.outcome(), v1::GRASP_OUTCOME_APPLIED);
  const Equilibrium t = truth.at(pressure_kpa);
  // The study's criterion for the predicted deformation was 0.5 mm; the mock allows tighter.
  EXPECT_NEAR(r.plan().predicted_deformation_mm(), t.deformation_mm, kOpenDeformationTolMm);
  EXPECT_NEAR(r.plan().predicted_force_n(), t.force_n, kOpenForceTolN);
  if (std::isfinite(r.measured_deformation_mm()) && t.deformation_mm < kOcclusionMm) {
    EXPECT_NEAR(r.measured_deformation_mm(), t.deformation_mm, kDeflectionTolMm);
  }
}

}  // namespace spg::test
