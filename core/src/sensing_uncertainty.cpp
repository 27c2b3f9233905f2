// The uncertainty budget of sensing (docs/sensing.md, "Uncertainty"): Monte Carlo over the terms
// the steps share (rest tips, object edges, calibration scale) and the per-step ones (tip
// positions, the model's prediction error), so that the correlation through the rest frame is
// carried into every interval and no term is counted twice.
#include <cmath>
#include <random>

#include "sensing_detail.hpp"
#include "spg/core/error.hpp"

namespace spg::detail {
namespace {

constexpr double kZ95 = 1.959963984540054;

struct Moments {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  void add(double v) {
    if (!std::isfinite(v)) return;
    sum += v;
    sum2 += v * v;
    ++n;
  }
  double sd() const {
    if (n < 2) return kNaN;
    const double m = sum / n;
    return std::sqrt(std::max(0.0, (sum2 - n * m * m) / (n - 1)));
  }
};

}  // namespace

void monte_carlo_intervals(StiffnessProfile& prof, const std::vector<SweepSample>& samples,
                           const GripperModel& model, const SensingOptions& options) {
  if (options.replicas <= 0) return;
  const VisionSigmas& v = options.vision;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> z(0.0, 1.0);
  const std::size_t n = samples.size();
  std::vector<Moments> force(n), deformation(n), stiffness(n);
  std::vector<SweepSample> replica(n);
  std::vector<double> model_z(n);
  for (int k = 0; k < options.replicas; ++k) {
    // Shared by the whole sweep: each rest tip, each edge, the scale of every length.
    const double rl = v.rest_mm * z(rng), rr = v.rest_mm * z(rng);
    const double wl = v.edge_mm * z(rng), wr = v.edge_mm * z(rng);
    const double scale = 1.0 + v.scale * z(rng);
    for (std::size_t i = 0; i < n; ++i) {
      const SweepSample& s = samples[i];
      const double sigma = std::isfinite(s.deflection_sigma_mm)
                               ? s.deflection_sigma_mm
                               : options.default_deflection_sigma_mm;
      // A deflection is a tip position minus its rest position.
      const double sl = sigma * z(rng) - rl, sr = sigma * z(rng) - rr;
      SweepSample& q = replica[i];
      q = s;
      q.left_deflection_mm = (s.left_deflection_mm + sl) * scale;
      q.right_deflection_mm = (s.right_deflection_mm + sr) * scale;
      q.symmetric_deflection_mm = (s.symmetric_deflection_mm + 0.5 * (sl + sr)) * scale;
      model_z[i] = z(rng);
    }
    // A gap is an edge position minus the rest tip position.
    const double gl = (prof.left_gap_mm + wl - rl) * scale;
    const double gr = (prof.right_gap_mm + wr - rr) * scale;
    StiffnessProfile p;
    try {
      p = sense_sorted(replica, std::max(gl, 0.0), std::max(gr, 0.0), model, options, &model_z);
    } catch (const FailedPrecondition&) {
      continue;  // no contact in this replica: it says nothing about the steps
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!p.steps[i].accepted || !prof.steps[i].accepted) continue;
      force[i].add(p.steps[i].force_n);
      deformation[i].add(p.steps[i].deformation_mm);
      stiffness[i].add(p.steps[i].smoothed_stiffness_n_per_mm);
    }
  }
  const int enough = std::max(10, options.replicas / 4);
  for (std::size_t i = 0; i < n; ++i) {
    ProfileStep& st = prof.steps[i];
    if (!st.accepted || force[i].n < enough) continue;
    st.force_ci95_n = kZ95 * force[i].sd();
    st.deformation_ci95_mm = kZ95 * deformation[i].sd();
    st.stiffness_sigma_n_per_mm = stiffness[i].sd();
  }
  for (CurvePoint& c : prof.curve) {
    for (const ProfileStep& st : prof.steps) {
      if (st.accepted && st.pressure_kpa == c.pressure_kpa && st.deformation_mm == c.deformation_mm)
        c.stiffness_sigma_n_per_mm = st.stiffness_sigma_n_per_mm;
    }
  }
}

}  // namespace spg::detail
