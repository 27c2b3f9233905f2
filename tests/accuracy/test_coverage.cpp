// Coverage of the reported 95 % intervals against the mock's truth (docs/accuracy.md, "Coverage
// of the 95 % intervals"): seeded sweeps of the four tubes through the product's path, every
// accepted step's interval checked against the truth at its capture.
//
// Statistics: kSweeps sweeps per tube give 56 (thin) to 80 steps per tube, about 300 pooled. At a
// true coverage of 95 % the binomial sd of a tube's share is at most sqrt(0.95 0.05 / 56) = 2.9 %,
// of the pooled share 1.3 %. The steps of one sweep share its rest frame, gap and calibration
// scale, so they are not independent: the design effect measured on 10 sweeps a tube (variance of
// the per-sweep counts of covered deformations over the binomial one) is 1.5..2.4, i.e. sd <= 4.5 %
// a tube and about 1.7 % pooled. Pooled 90..99 % is 95 % - 2.9 / + 2.4 pooled sd; a tube's floor
// of 85 % is 95 % - 2.2 of its sd. The force errors are dominated by the calibration's
// per-pressure systematic, the same in every sweep, so their coverage is decided by a few tens
// of (pressure, deflection) cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mock_accuracy.hpp"

namespace spg::accuracy {
namespace {

constexpr unsigned kSweeps = 8;
constexpr unsigned kFirstSeed = 3001;  // not the bench's seeds
constexpr double kZ = 1.959963984540054;

struct Tally {
  int steps = 0, force = 0, deformation = 0, stiffness = 0, resolved = 0;
  double force_z2 = 0.0, resolved_z2 = 0.0;  // sums of (error / reported sigma)^2
  void add(const StepError& e) {
    ++steps;
    force += std::fabs(e.force_n - e.force_true_n) <= e.force_ci95_n;
    deformation += std::fabs(e.deformation_mm - e.deformation_true_mm) <= e.deformation_ci95_mm;
    stiffness += std::fabs(e.stiffness_n_per_mm - e.stiffness_true_n_per_mm) <= e.stiffness_ci95;
    const double kr = e.stiffness_n_per_mm - e.stiffness_resolved_true_n_per_mm;
    resolved += std::fabs(kr) <= e.stiffness_ci95;
    const double z = (e.force_n - e.force_true_n) / (e.force_ci95_n / kZ);
    force_z2 += z * z;
    resolved_z2 += std::pow(kr / (e.stiffness_ci95 / kZ), 2);
  }
  double share(int n) const { return static_cast<double>(n) / steps; }
};

TEST(Coverage, IntervalsCoverTheMockTruth) {
  Tally pooled;
  for (const Tube& tube : study_tubes()) {
    Tally t;
    for (unsigned s = kFirstSeed; s < kFirstSeed + kSweeps; ++s) {
      const SweepRun run = sense_once(tube, s);
      for (const StepError& e : run.steps) {
        ASSERT_TRUE(std::isfinite(e.force_ci95_n) && std::isfinite(e.deformation_ci95_mm) &&
                    std::isfinite(e.stiffness_ci95));
        t.add(e);
        pooled.add(e);
      }
    }
    std::printf(
        "%-6s %3d steps: force %5.1f %%, deformation %5.1f %%, stiffness %5.1f %% (resolved "
        "%5.1f %%)\n",
        tube.name.c_str(), t.steps, 100 * t.share(t.force), 100 * t.share(t.deformation),
        100 * t.share(t.stiffness), 100 * t.share(t.resolved));
    EXPECT_GE(t.share(t.deformation), 0.85) << tube.name;
    EXPECT_GE(t.share(t.force), 0.85) << tube.name;
    EXPECT_GE(t.share(t.resolved), 0.85) << tube.name;
  }
  const double force_z = std::sqrt(pooled.force_z2 / pooled.steps);
  const double resolved_z = std::sqrt(pooled.resolved_z2 / pooled.steps);
  std::printf(
      "pooled %3d steps: force %5.1f %% (rms error / sigma %.2f), deformation %5.1f %%, "
      "stiffness %5.1f %%, resolved %5.1f %% (rms error / sigma %.2f)\n",
      pooled.steps, 100 * pooled.share(pooled.force), force_z,
      100 * pooled.share(pooled.deformation), 100 * pooled.share(pooled.stiffness),
      100 * pooled.share(pooled.resolved), resolved_z);
  EXPECT_GE(pooled.share(pooled.deformation), 0.90);
  EXPECT_LE(pooled.share(pooled.deformation), 0.99);
  // Force and the stiffness against its static value at the method's resolution (+-1 mm): at
  // least 90 %, and not more than twice too wide (rms of error over the reported sigma at least
  // 0.5; 1 for an exact budget). Both cover more than 99 % on the mock (docs/accuracy.md).
  EXPECT_GE(pooled.share(pooled.force), 0.90);
  EXPECT_GE(force_z, 0.5);
  EXPECT_GE(pooled.share(pooled.resolved), 0.90);
  EXPECT_GE(resolved_z, 0.5);
  // Stiffness against the point derivative of the tube's (smooth) static curve: 91-92 % pooled in
  // these runs and the bench's, not 95 %; the medium tube's first two steps miss it (the curve
  // stiffens within the window there, docs/accuracy.md), so no floor per tube. 85 % is about
  // 2.5 pooled sd below what it covers.
  EXPECT_GE(pooled.share(pooled.stiffness), 0.85);
}

}  // namespace
}  // namespace spg::accuracy
