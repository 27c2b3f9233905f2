// The online estimator of a profile from closed-loop measurements (docs/planning.md, "Online
// estimate"): the Kalman update by hand, and on an object stiffer than the one sensed, a revised
// profile that predicts the object's true equilibria where it was measured.
#include <gtest/gtest.h>

#include <cmath>

#include "spg/core/error.hpp"
#include "spg/core/planner.hpp"
#include "spg/core/profile_estimator.hpp"
#include "spg/core/sensing.hpp"
#include "spg/core/spa_model.hpp"

namespace spg {
namespace {

/// The equilibrium deflection of a spring of stiffness k behind gap G at pressure p, by bisection
/// of model(d, p) = k (d - G).
double spring_deflection(const SpaModel& m, double k, double gap, double p) {
  double lo = gap, hi = SpaModel::kMaxDeflectionMm;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (m.force_n(mid, p) > k * (mid - gap) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

StiffnessProfile sensed_spring(const SpaModel& m, double k, double gap) {
  SensingInput in;
  in.left_gap_mm = in.right_gap_mm = gap;
  for (const auto& l : m.lines()) {
    SweepSample s;
    s.pressure_kpa = l.pressure_kpa;
    s.symmetric_deflection_mm = spring_deflection(m, k, gap, l.pressure_kpa);
    in.samples.push_back(s);
  }
  return sense_stiffness(in, {m, m});
}

}  // namespace

// At a knot's own pressure the update is the scalar Kalman gain, by hand; the other knots move by
// the shared share of the prior covariance.
TEST(ProfileEstimator, UpdateAtAKnotIsTheKalmanGainByHand) {
  const SpaModel& m = default_srt_m3064_model();
  const double gap = 1.3;
  const StiffnessProfile p = sensed_spring(m, 0.3, gap);
  ProfileEstimatorOptions o;
  ProfileEstimator est(p, m, o);
  const ProfileStep* s50 = nullptr;
  const ProfileStep* s60 = nullptr;
  for (const auto& s : p.steps) {
    if (s.pressure_kpa == 50.0) s50 = &s;
    if (s.pressure_kpa == 60.0) s60 = &s;
  }
  ASSERT_TRUE(s50 && s60 && s50->accepted && s60->accepted);
  const double measured = s50->deflection_mm + 0.2;  // the object gives 0.2 mm more at 50 kPa
  const EstimatorUpdate u = est.update(50.0, measured);
  ASSERT_TRUE(u.used);
  EXPECT_NEAR(u.deformation_mm, measured - gap, 1e-12);
  EXPECT_NEAR(u.deformation_innovation_mm, 0.2, 1e-9);
  const double v = std::pow(s50->deformation_ci95_mm / 1.96, 2);
  const double r = o.deflection_sigma_mm * o.deflection_sigma_mm;
  const StiffnessProfile rev = est.revised();
  const ProfileStep* r50 = nullptr;
  const ProfileStep* r60 = nullptr;
  for (const auto& s : rev.steps) {
    if (s.pressure_kpa == 50.0) r50 = &s;
    if (s.pressure_kpa == 60.0) r60 = &s;
  }
  EXPECT_NEAR(r50->deformation_mm, s50->deformation_mm + v / (v + r) * 0.2, 1e-9);
  EXPECT_NEAR(r50->deformation_ci95_mm, 1.96 * std::sqrt(v - v * v / (v + r)), 1e-9);
  const double c =
      o.shared_fraction * (s50->deformation_ci95_mm / 1.96) * (s60->deformation_ci95_mm / 1.96);
  EXPECT_NEAR(r60->deformation_mm, s60->deformation_mm + c / (v + r) * 0.2, 1e-9);
  EXPECT_EQ(est.updates(), 1);
  // The curve follows the steps: contact point, then the accepted steps by deformation.
  ASSERT_EQ(rev.curve.size(), p.curve.size());
  EXPECT_EQ(rev.curve.front().deformation_mm, 0.0);
}

// Sensed on a 0.3 N/mm spring, grasping a 0.36 N/mm one: each closed-loop measurement is the
// true equilibrium (solved here). After them the revised profile predicts the new object's force
// and deformation at the measured pressures better than the sensed one did.
TEST(ProfileEstimator, RevisedProfilePredictsTheObjectItMeasured) {
  const SpaModel& m = default_srt_m3064_model();
  const double gap = 1.3, k_now = 0.36;
  const StiffnessProfile sensed = sensed_spring(m, 0.3, gap);
  ProfileEstimator est(sensed, m);
  for (double p : {42.0, 47.0, 45.5}) {
    EXPECT_TRUE(est.update(p, spring_deflection(m, k_now, gap, p)).used);
  }
  const GraspPlanner before(sensed), after(est.revised());
  for (double p : {42.0, 45.5, 47.0}) {
    const double d = spring_deflection(m, k_now, gap, p) - gap;
    const double f = k_now * d;
    const GraspPrediction b = before.predict(p), a = after.predict(p);
    std::printf("%.1f kPa: true %.4f mm %.4f N; sensed %.4f mm %.4f N; revised %.4f mm %.4f N\n", p,
                d, f, b.deformation_mm, b.force_n, a.deformation_mm, a.force_n);
    EXPECT_LT(std::fabs(a.deformation_mm - d), 0.5 * std::fabs(b.deformation_mm - d));
    EXPECT_LT(std::fabs(a.force_n - f), 0.5 * std::fabs(b.force_n - f));
  }
}

TEST(ProfileEstimator, IgnoresWhatItCannotUseAndRefusesBadInput) {
  const SpaModel& m = default_srt_m3064_model();
  const StiffnessProfile p = sensed_spring(m, 0.3, 1.3);
  ProfileEstimator est(p, m);
  EXPECT_FALSE(est.update(50.0, 1.0).used);   // below the gap: no contact
  EXPECT_FALSE(est.update(120.0, 3.0).used);  // beyond the swept pressures
  EXPECT_EQ(est.updates(), 0);
  EXPECT_THROW(est.update(NAN, 2.0), InvalidArgument);
  ProfileEstimatorOptions bad;
  bad.shared_fraction = 1.0;
  EXPECT_THROW(ProfileEstimator(p, m, bad), InvalidArgument);
  StiffnessProfile none = p;
  for (auto& s : none.steps) s.accepted = false;
  EXPECT_THROW(ProfileEstimator(none, m), FailedPrecondition);
}

}  // namespace spg
