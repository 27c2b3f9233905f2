// The uncertainty budget of sensing (docs/sensing.md, "Uncertainty"): Monte Carlo over the terms
// the steps share (rest tips, object edges, calibration scale) and the per-step ones (tip
// positions, the model's prediction error), so that the correlation through the rest frame is
// carried into every interval and no term is counted twice.
#include <algorithm>
#include <cmath>
#include <cstdint>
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
    if (!std::isfinite(v)) {
      return;
    }
    sum += v;
    sum2 += v * v;
    ++n;
  }
  double sd() const {
    if (n < 2) {
      return kNaN;
    }
    const double m = sum / n;
    return std::sqrt(std::max(0.0, (sum2 - n * m * m) / (n - 1)));
  }
};

/// The smoothed stiffness is the slope of a fit over a window; the truth is the slope at one
/// deformation. Adds, per curve point, (1) the spread of the local (finite-difference) stiffness
/// inside the window about the fitted slope beyond its own noise, i.e. how much the stiffness
/// varies where the fit averages it (the smoothing's bias and the object's detail finer than the
/// window: a prediction interval for the slope rather than the mean slope's band), and (2) the
/// object's relaxation still to come after the capture, rectangular of half width
/// relaxation_share x |k|. local_var: per step, the Monte Carlo variance of its local stiffness
/// (empty: none known).
void add_stiffness_resolution(StiffnessProfile& prof, const std::vector<double>& local_var,
                              const SensingOptions& options) {
  std::vector<CurvePoint>& curve = prof.curve;
  std::vector<std::size_t> step_of(curve.size(), SIZE_MAX);
  for (std::size_t c = 0; c < curve.size(); ++c) {
    for (std::size_t i = 0; i < prof.steps.size(); ++i) {
      const ProfileStep& st = prof.steps[i];
      if (st.accepted && st.pressure_kpa == curve[c].pressure_kpa &&
          st.deformation_mm == curve[c].deformation_mm) {
        step_of[c] = i;
      }
    }
  }
  const auto var_of = [&](std::size_t c) {
    // The contact point takes the first segment's slope, and so its noise.
    const std::size_t i = c == 0 && curve.size() > 1 ? step_of[1] : step_of[c];
    return i < local_var.size() && std::isfinite(local_var[i]) ? local_var[i] : 0.0;
  };
  std::vector<double> sigma(curve.size(), kNaN);
  for (std::size_t c = 0; c < curve.size(); ++c) {
    const double x0 = curve[c].deformation_mm;
    const double k = curve[c].stiffness_n_per_mm;
    std::vector<std::size_t> idx(curve.size());
    for (std::size_t q = 0; q < idx.size(); ++q) {
      idx[q] = q;
    }
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
      return std::fabs(curve[a].deformation_mm - x0) < std::fabs(curve[b].deformation_mm - x0);
    });
    double spread = 0.0;
    int n = 0;
    for (std::size_t q = 0; q < idx.size(); ++q) {
      if (q >= 3 &&
          std::fabs(curve[idx[q]].deformation_mm - x0) > options.smoothing_half_width_mm) {
        break;
      }
      const double d = curve[idx[q]].local_stiffness_n_per_mm - k;
      spread += d * d - var_of(idx[q]);
      ++n;
    }
    const double within = n > 0 ? std::max(0.0, spread / n) : 0.0;
    const double relax = options.relaxation_share * std::fabs(k) / std::sqrt(3.0);
    const double s0 =
        std::isfinite(curve[c].stiffness_sigma_n_per_mm) ? curve[c].stiffness_sigma_n_per_mm : 0.0;
    sigma[c] = std::sqrt(s0 * s0 + within + relax * relax);
  }
  for (std::size_t c = 0; c < curve.size(); ++c) {
    curve[c].stiffness_sigma_n_per_mm = sigma[c];
    if (step_of[c] != SIZE_MAX) {
      prof.steps[step_of[c]].stiffness_sigma_n_per_mm = sigma[c];
    }
  }
}

}  // namespace

void monte_carlo_intervals(StiffnessProfile& prof, const std::vector<SweepSample>& samples,
                           const GripperModel& model, const SensingOptions& options) {
  if (options.replicas <= 0) {
    add_stiffness_resolution(prof, {}, options);
    return;
  }
  const VisionSigmas& v = options.vision;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> z(0.0, 1.0);
  const std::size_t n = samples.size();
  std::vector<Moments> force(n), deformation(n), stiffness(n), local(n);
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
      if (!p.steps[i].accepted || !prof.steps[i].accepted) {
        continue;
      }
      force[i].add(p.steps[i].force_n);
      deformation[i].add(p.steps[i].deformation_mm);
      stiffness[i].add(p.steps[i].smoothed_stiffness_n_per_mm);
      local[i].add(p.steps[i].stiffness_n_per_mm);
    }
  }
  const int enough = std::max(10, options.replicas / 4);
  for (std::size_t i = 0; i < n; ++i) {
    ProfileStep& st = prof.steps[i];
    if (!st.accepted || force[i].n < enough) {
      continue;
    }
    st.force_ci95_n = kZ95 * force[i].sd();
    st.deformation_ci95_mm = kZ95 * deformation[i].sd();
    st.stiffness_sigma_n_per_mm = stiffness[i].sd();
  }
  std::vector<double> local_var(n, kNaN);
  for (CurvePoint& c : prof.curve) {
    for (std::size_t i = 0; i < n; ++i) {
      const ProfileStep& st = prof.steps[i];
      if (st.accepted && st.pressure_kpa == c.pressure_kpa &&
          st.deformation_mm == c.deformation_mm) {
        c.stiffness_sigma_n_per_mm = st.stiffness_sigma_n_per_mm;
        const double sd = local[i].sd();
        local_var[i] = sd * sd;
      }
    }
  }
  add_stiffness_resolution(prof, local_var, options);
}

}  // namespace spg::detail
