// spg-accuracy-bench [seeds]: the honest accuracy of the product on the mock (docs/accuracy.md).
// Per tube: median and 95th percentile of |sensed - true| force, deformation and stiffness over
// every accepted step of `seeds` seeded sweeps, the coverage of the 95 % intervals, and the
// closed-loop grasp's |reached - target| (mock truth) for force and deformation targets.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "mock_accuracy.hpp"

using namespace spg::accuracy;

namespace {

void row(const char* what, const Spread& s, double covered, const char* unit,
         double mean_half_width = -1.0) {
  std::printf("  %-12s median %8.4f  p95 %8.4f %-5s (n=%3zu)  95%% interval covers %5.1f %%", what,
              s.median, s.p95, unit, s.n, 100.0 * covered);
  if (mean_half_width >= 0.0) {
    std::printf(", mean half width %.4f", mean_half_width);
  }
  std::printf("\n");
}

double coverage(const std::vector<double>& err, const std::vector<double>& ci) {
  std::size_t in = 0;
  for (std::size_t i = 0; i < err.size(); ++i) {
    in += std::fabs(err[i]) <= ci[i];
  }
  return err.empty() ? 0.0 : static_cast<double>(in) / static_cast<double>(err.size());
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) {
    s += x;
  }
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) {
    s += x * x;
  }
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace

int main(int argc, char** argv) {
  const unsigned seeds = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 20;
  std::printf(
      "spg accuracy on the mock: %u seeded sweeps per tube (surface finger truth, creep "
      "and hysteresis, 0.3 px, perturbed calibration)\n",
      seeds);
  const std::vector<spg::StiffnessTemplate> templates = mock_templates();
  for (const Tube& tube : study_tubes()) {
    std::vector<double> ef, cf, ed, cd, ek, ck, ekr, rel, edefl, egap;
    unsigned first = 0;
    for (unsigned s = 1; s <= seeds; ++s) {
      const SweepRun run = sense_once(tube, 1000 + s);
      first += spg::classify(run.profile, templates).label == tube.name;
      egap.push_back(run.gap_mm - run.gap_true_mm);
      for (const StepError& e : run.steps) {
        edefl.push_back(e.deflection_mm - e.deflection_true_mm);
        ef.push_back(e.force_n - e.force_true_n);
        cf.push_back(e.force_ci95_n);
        ed.push_back(e.deformation_mm - e.deformation_true_mm);
        cd.push_back(e.deformation_ci95_mm);
        ek.push_back(e.stiffness_n_per_mm - e.stiffness_true_n_per_mm);
        ck.push_back(e.stiffness_ci95);
        ekr.push_back(e.stiffness_n_per_mm - e.stiffness_resolved_true_n_per_mm);
        if (e.force_true_n > 0.05) {
          rel.push_back((e.force_n - e.force_true_n) / e.force_true_n);
        }
      }
    }
    std::printf("%s: classified as %s (templates from the mock's compression tests) in %u of %u\n",
                tube.name.c_str(), tube.name.c_str(), first, seeds);
    std::printf(
        "  vision: deflection error RMS %.4f mm (mean %+.4f), gap error RMS %.4f mm (mean "
        "%+.4f)\n",
        rms(edefl), mean(edefl), rms(egap), mean(egap));
    row("force", spread_of(ef), coverage(ef, cf), "N", mean(cf));
    row("force (rel)", spread_of(rel), 0.0, "");
    row("deformation", spread_of(ed), coverage(ed, cd), "mm", mean(cd));
    row("stiffness", spread_of(ek), coverage(ek, ck), "N/mm", mean(ck));
    row("k resolved", spread_of(ekr), coverage(ekr, ck), "N/mm", mean(ck));
    for (bool force : {true, false}) {
      std::vector<double> err;
      int converged = 0;
      for (unsigned s = 1; s <= seeds; ++s) {
        for (double fraction : {0.3, 0.7}) {
          const GraspRun g = grasp_once(tube, 2000 + s, force, fraction);
          err.push_back(g.reached_true - g.target);
          converged += g.converged;
        }
      }
      const Spread sp = spread_of(err);
      std::printf(
          "  closed loop %-11s |true - target| median %7.4f p95 %7.4f %s, %d/%zu "
          "converged\n",
          force ? "force" : "deformation", sp.median, sp.p95, force ? "N" : "mm", converged,
          err.size());
    }
  }
  return 0;
}
