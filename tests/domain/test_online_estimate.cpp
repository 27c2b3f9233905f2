// The online estimate (issue 11, section 3; docs/planning.md, "Online estimate"): a closed-loop
// grasp stores a revision of the profile it planned on, refined by its own measurements, and a
// second closed-loop grasp of the same object plans on it.
// - The object as it was sensed: judged by the mock's ground-truth contact force, the second grasp
//   does NOT land closer (measured below and in docs/planning.md): the sensed profile already
//   predicts what the loop measures to about 2 mN, and what is left against the truth is the SPA
//   model's own bias, which no estimate built on the model's force can see. That test asserts
//   what holds: the revision is stored and used, and a grasp planned on it lands as well.
// - An object that changed after its sweep (what the estimate is for): the second grasp lands
//   closer to the truth than the first, asserted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "domain_setup.hpp"
#include "spg/domain/controller.hpp"
#include "spg/drivers/mock.hpp"

using namespace spg;
using namespace spg::domain;

namespace {

struct Landing {
  double first_true = 0.0, second_true = 0.0;    ///< |truth - target| after each grasp
  double first_model = 0.0, second_model = 0.0;  ///< |error| of each grasp's first measurement
  std::size_t first_iterations = 0, second_iterations = 0;
};

double true_value(const drivers::MockDriver& d, bool force) {
  const drivers::MockTruth t = d.truth();
  return force ? 0.5 * (t.left.force_n + t.right.force_n)
               : 0.5 * (t.left.deformation_mm + t.right.deformation_mm);
}

/// Senses the object of `sensed_on`, then grasps it twice; with `changed_to`, the object is
/// replaced by that one (another driver, the same storage) between the sweep and the grasps.
Landing grasp_twice(const drivers::MockConfig& sensed_on,
                    const std::optional<drivers::MockConfig>& changed_to, double share, bool force,
                    double tolerance) {
  auto storage = test_setup::seeded_storage(true);
  auto driver = test_setup::active_stepped_mock(sensed_on);
  StoredProfile sensed = Controller(Settings{}, *storage, *driver, nullptr).sense({}, {}).profile;
  if (changed_to) driver = test_setup::active_stepped_mock(*changed_to);
  const drivers::MockConfig& grasped = changed_to ? *changed_to : sensed_on;
  Controller ctl(Settings{}, *storage, *driver, nullptr);
  const unsigned seed = grasped.seed;
  double lo = 1e9, hi = 0.0;
  for (const auto& s : sensed.profile.steps) {
    if (s.accepted && s.pressure_kpa >= 10.0) {
      const double v = force ? s.force_n : s.deformation_mm;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  const double target = lo + share * (hi - lo);
  GraspCommand g;
  if (force) {
    g.target = ForceTarget{target};
    g.tolerance_n = tolerance;
  } else {
    g.target = DeformationTarget{target};
    g.tolerance_mm = tolerance;
  }
  g.closed_loop = true;
  g.profile_id = sensed.id;
  Landing out;
  const GraspResult first = ctl.grasp(g, {});
  out.first_true = std::fabs(true_value(*driver, force) - target);
  out.first_iterations = first.iterations.size();
  out.first_model = std::fabs(first.iterations.at(0).error);
  ctl.release({});
  EXPECT_FALSE(first.revised_profile_id.empty());
  const StoredProfile revised = storage->get_profile(first.revised_profile_id);
  EXPECT_EQ(revised.revision, 1u);
  EXPECT_EQ(revised.revised_from, sensed.id);
  EXPECT_EQ(revised.revised_by_operation, first.operation_id);
  EXPECT_EQ(revised.estimator_updates, first.iterations.size());
  EXPECT_EQ(storage->latest_profile().id, revised.id);
  g.profile_id = revised.id;
  const GraspResult second = ctl.grasp(g, {});
  out.second_true = std::fabs(true_value(*driver, force) - target);
  out.second_iterations = second.iterations.size();
  out.second_model = std::fabs(second.iterations.at(0).error);
  ctl.release({});
  std::printf(
      "%u %s %.1f tol %.3f: target %.3f; true first %.4f (%zu it) second %.4f (%zu it); "
      "first measurement first %.4f second %.4f\n",
      seed, force ? "force" : "deformation", share, tolerance, target, out.first_true,
      out.first_iterations, out.second_true, out.second_iterations, out.first_model,
      out.second_model);
  return out;
}

drivers::MockConfig mock(drivers::MockObject object, unsigned seed) {
  drivers::MockConfig c;
  c.time_scale = 100.0;
  c.seed = seed;
  c.object = object;
  return c;
}

}  // namespace

TEST(OnlineEstimate, ASecondGraspPlansOnTheRevisionAndLandsAsWell) {
  int closer_true = 0, n = 0;
  std::vector<double> t1, t2, m1, m2;
  for (unsigned seed = 31; seed < 37; ++seed) {
    for (double share : {0.3, 0.7}) {
      const Landing l =
          grasp_twice(mock(drivers::MockObject::kMedium, seed), std::nullopt, share, true, 0.02);
      // The revision's plan: its first measurement within 10 mN of the target (observed at most
      // 3.4 mN, the sensed profile's at most 4.2 mN), before any correction.
      EXPECT_LE(l.second_model, 0.01) << seed << " " << share;
      // Against the truth, as well as the closed loop does on the sensed profile (docs/
      // accuracy.md: medium p95 8.2 mN; observed here at most 8.5 mN).
      EXPECT_LE(l.first_true, 0.012) << seed << " " << share;
      EXPECT_LE(l.second_true, 0.012) << seed << " " << share;
      closer_true += l.second_true < l.first_true;
      ++n;
      t1.push_back(l.first_true);
      t2.push_back(l.second_true);
      m1.push_back(l.first_model);
      m2.push_back(l.second_model);
    }
  }
  for (auto* v : {&t1, &t2, &m1, &m2}) std::sort(v->begin(), v->end());
  // Not asserted (see the top of the file): how often the second grasp lands closer to the truth.
  std::printf(
      "second grasp closer to the true target force in %d of %d; median |true - target| "
      "%.4f -> %.4f N; median first-measurement error %.4f -> %.4f N\n",
      closer_true, n, 0.5 * (t1[n / 2 - 1] + t1[n / 2]), 0.5 * (t2[n / 2 - 1] + t2[n / 2]),
      0.5 * (m1[n / 2 - 1] + m1[n / 2]), 0.5 * (m2[n / 2 - 1] + m2[n / 2]));
}

// The case the estimate is for: the object changed after its sweep (a 0.5 N/mm spring sensed, then
// 20 % softer or 30 % stiffer when it is grasped, like produce that ripened or a part that
// cooled). The first grasp plans on the stale profile; the second on the revision the first one
// stored. Judged by the mock's truth, the second lands closer. Observed (seeds 31..33, 12 grasp
// pairs a target kind): force closer in 12 of 12, median |true - target| 0.0148 -> 0.0080 N;
// deformation closer in 11 of 12, 0.0709 -> 0.0340 mm; the first measurement's error against the
// target smaller in 24 of 24 (docs/planning.md, "Online estimate").
TEST(OnlineEstimate, AfterTheObjectChangedASecondGraspLandsCloser) {
  for (bool force : {true, false}) {
    int closer = 0, better_first_measurement = 0;
    std::vector<double> t1, t2;
    for (double changed_to : {0.4, 0.65}) {
      for (unsigned seed = 31; seed < 34; ++seed) {
        for (double share : {0.3, 0.7}) {
          drivers::MockConfig sensed = mock(drivers::MockObject::kSpring, seed);
          sensed.spring_stiffness_n_per_mm = 0.5;
          drivers::MockConfig grasped = sensed;
          grasped.seed = seed + 100;
          grasped.spring_stiffness_n_per_mm = changed_to;
          const Landing l = grasp_twice(sensed, grasped, share, force, force ? 0.02 : 0.05);
          closer += l.second_true < l.first_true;
          better_first_measurement += l.second_model < l.first_model;
          t1.push_back(l.first_true);
          t2.push_back(l.second_true);
        }
      }
    }
    const int n = static_cast<int>(t1.size());
    std::sort(t1.begin(), t1.end());
    std::sort(t2.begin(), t2.end());
    const double median1 = 0.5 * (t1[n / 2 - 1] + t1[n / 2]);
    const double median2 = 0.5 * (t2[n / 2 - 1] + t2[n / 2]);
    std::printf(
        "changed object, %s target: second grasp closer to the truth in %d of %d, its first "
        "measurement closer to the target in %d; median |true - target| %.4f -> %.4f\n",
        force ? "force" : "deformation", closer, n, better_first_measurement, median1, median2);
    // A binomial 9 of 12 at a chance of one half is p = 0.07; observed 11-12.
    EXPECT_GE(closer, force ? 11 : 9);
    EXPECT_GE(better_first_measurement, 10);
    EXPECT_LT(median2, 0.8 * median1);
  }
}
