// spg-ramp-bench [seeds] [rate_kpa_per_s] [max_deflection_rate_mm_per_s]: the study's step sweep
// against the continuous ramp on the mock's four tubes (docs/performance.md, "Continuous-ramp
// sensing"). Per tube and mode: driver-clock duration, points handed to sensing, points accepted,
// frames captured, the stiffness error against the tube's true static stiffness over the
// deformation range both modes cover (ramp_compare.hpp), mean over the seeds, and the wall time
// of sense_stiffness (400 Monte Carlo replicas) on the run's points.
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "ramp_compare.hpp"

using namespace spg::accuracy;

int main(int argc, char** argv) {
  const unsigned seeds = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 5;
  spg::procedures::RampPlan plan;
  if (argc > 2) plan.rate_kpa_per_s = std::atof(argv[2]);
  if (argc > 3) plan.max_deflection_rate_mm_per_s = std::atof(argv[3]);
  std::printf(
      "step sweep (study, 11 steps) against ramp (%g kPa/s, %g kPa bins, %g frames/s, "
      "settle test %g mm/s): %u seeds per tube, mock clock\n",
      plan.rate_kpa_per_s, plan.bin_kpa, 1.0 / plan.frame_period_s,
      plan.max_deflection_rate_mm_per_s, seeds);
  std::printf("%-7s %-5s %9s %7s %9s %7s %11s %9s %9s %9s\n", "tube", "mode", "driver s", "points",
              "accepted", "frames", "k RMS N/mm", "k RMS %", "k bias %", "sense ms");
  for (const Tube& tube : study_tubes()) {
    double dur[2] = {0, 0}, rms[2] = {0, 0}, rel[2] = {0, 0}, bias[2] = {0, 0};
    double pts[2] = {0, 0}, acc[2] = {0, 0}, frames[2] = {0, 0}, ms[2] = {0, 0};
    for (unsigned seed = 1; seed <= seeds; ++seed) {
      const ModeRun step = sense_mode(tube, seed, nullptr);
      const ModeRun ramp = sense_mode(tube, seed, &plan);
      const Range range = common_range(step.profile, ramp.profile);
      const ModeRun* runs[2] = {&step, &ramp};
      for (int m = 0; m < 2; ++m) {
        const StiffnessError e = stiffness_error(tube, runs[m]->profile, range);
        dur[m] += runs[m]->duration_s / seeds;
        pts[m] += static_cast<double>(runs[m]->points) / seeds;
        acc[m] += static_cast<double>(runs[m]->accepted) / seeds;
        frames[m] += static_cast<double>(runs[m]->frames) / seeds;
        ms[m] += runs[m]->sense_wall_ms / seeds;
        rms[m] += e.rms_n_per_mm / seeds;
        rel[m] += e.rms_relative / seeds;
        bias[m] += e.mean_relative / seeds;
      }
    }
    for (int m = 0; m < 2; ++m) {
      std::printf("%-7s %-5s %9.2f %7.1f %9.1f %7.1f %11.4f %9.2f %9.2f %9.1f\n", tube.name.c_str(),
                  m == 0 ? "step" : "ramp", dur[m], pts[m], acc[m], frames[m], rms[m],
                  100.0 * rel[m], 100.0 * bias[m], ms[m]);
    }
    std::printf("%-7s ramp/step: time %.3f, k RMS error %.3f\n", tube.name.c_str(), dur[1] / dur[0],
                rms[1] / rms[0]);
  }
  return 0;
}
