// spg-accuracy-dump [seeds] [first_seed] [pressure_jitter_kpa]: every accepted step of seeded mock
// sweeps as CSV (the sensed value, its 95 % half width and the mock's truth), for the analyses of
// docs/accuracy.md; with a jitter, each sweep's step pressures move by up to that many kPa.
#include <cstdio>
#include <cstdlib>

#include "mock_accuracy.hpp"

using namespace spg::accuracy;

int main(int argc, char** argv) {
  const unsigned seeds = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 5;
  const unsigned first = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 1001;
  const double jitter_kpa = argc > 3 ? std::atof(argv[3]) : 0.0;
  std::printf(
      "tube,seed,pressure_kpa,deflection_mm,deflection_true_mm,force_n,force_true_n,force_ci95_n,"
      "deformation_mm,deformation_true_mm,deformation_ci95_mm,stiffness,stiffness_true,"
      "stiffness_ci95,gap_mm,gap_true_mm,stiffness_resolved\n");
  for (const Tube& tube : study_tubes()) {
    for (unsigned s = first; s < first + seeds; ++s) {
      const SweepRun run = sense_once(tube, s, jitter_kpa);
      for (const StepError& e : run.steps) {
        std::printf(
            "%s,%u,%g,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n",
            tube.name.c_str(), s, e.pressure_kpa, e.deflection_mm, e.deflection_true_mm, e.force_n,
            e.force_true_n, e.force_ci95_n, e.deformation_mm, e.deformation_true_mm,
            e.deformation_ci95_mm, e.stiffness_n_per_mm, e.stiffness_true_n_per_mm,
            e.stiffness_ci95, run.gap_mm, run.gap_true_mm, e.stiffness_resolved_true_n_per_mm);
      }
    }
  }
  return 0;
}
