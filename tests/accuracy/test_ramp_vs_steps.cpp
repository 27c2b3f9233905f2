// Continuous-ramp sensing against the study's step sweep on the mock's four tubes (thin, slim,
// medium, thick; docs/sensing.md, "Continuous-ramp sensing"): the same seeded tube sensed both
// ways through the product's path, each profile's stiffness compared with the tube's true static
// stiffness over the deformation range both cover. Durations are the mock's simulated (driver)
// clock, not wall-clock time.
#include <gtest/gtest.h>

#include <cstdio>

#include "ramp_compare.hpp"

using namespace spg;
using namespace spg::accuracy;

TEST(RampVsSteps, SameOrBetterStiffnessInAThirdOfTheDriverTimeWithMorePoints) {
  constexpr unsigned kSeeds = 3;
  const procedures::RampPlan plan;  // defaults: 10 kPa/s, 1 kPa bins, 30 frames/s, 2 mm/s
  for (const Tube& tube : study_tubes()) {
    double step_err = 0.0, ramp_err = 0.0;
    for (unsigned seed = 1; seed <= kSeeds; ++seed) {
      const ModeRun step = sense_mode(tube, seed, nullptr);
      const ModeRun ramp = sense_mode(tube, seed, &plan);
      const Range range = common_range(step.profile, ramp.profile);
      // The thick tube deforms least: about 1 mm between the first and last accepted steps.
      ASSERT_GT(range.hi_mm - range.lo_mm, 0.5) << tube.name << ": a useful common range";
      const StiffnessError es = stiffness_error(tube, step.profile, range);
      const StiffnessError er = stiffness_error(tube, ramp.profile, range);
      std::printf(
          "%-7s seed %u, %.2f-%.2f mm: step %.2f s, %d points (%d accepted), k RMS %.4f N/mm (%.2f "
          "%%); "
          "ramp %.2f s, %d points (%d accepted), k RMS %.4f N/mm (%.2f %%)\n",
          tube.name.c_str(), seed, range.lo_mm, range.hi_mm, step.duration_s, step.points,
          step.accepted, es.rms_n_per_mm, 100 * es.rms_relative, ramp.duration_s, ramp.points,
          ramp.accepted, er.rms_n_per_mm, 100 * er.rms_relative);
      EXPECT_LE(ramp.duration_s, step.duration_s / 3.0) << tube.name << " seed " << seed;
      EXPECT_GT(ramp.points, 11) << tube.name;
      EXPECT_GT(ramp.accepted, step.accepted) << tube.name << ": a denser curve";
      step_err += es.rms_n_per_mm / kSeeds;
      ramp_err += er.rms_n_per_mm / kSeeds;
    }
    // The same or better accuracy: the mean RMS error over the seeds.
    EXPECT_LE(ramp_err, step_err) << tube.name;
  }
}
