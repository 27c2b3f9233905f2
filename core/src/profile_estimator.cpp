// Online estimate of a sensed profile from closed-loop measurements (profile_estimator.hpp).
#include "spg/core/profile_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "spg/core/error.hpp"

namespace spg {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

double sigma_or(double ci95, double fallback) { return positive(ci95) ? ci95 / 1.96 : fallback; }

/// Prior covariance: independent parts plus a part common to all knots.
std::vector<double> prior(const std::vector<double>& sigma, double shared) {
  const std::size_t n = sigma.size();
  std::vector<double> p(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      p[i * n + j] =
          shared * sigma[i] * sigma[j] + (i == j ? (1.0 - shared) * sigma[i] * sigma[i] : 0.0);
    }
  }
  return p;
}

}  // namespace

double ProfileEstimator::Filter::update(const std::vector<double>& h, double z, double r) {
  const std::size_t n = x.size();
  std::vector<double> ph(n, 0.0);  // P h^T
  double hx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    hx += h[i] * x[i];
    for (std::size_t j = 0; j < n; ++j) {
      ph[i] += p[i * n + j] * h[j];
    }
  }
  const double s = std::inner_product(h.begin(), h.end(), ph.begin(), 0.0) + r;
  const double innovation = z - hx;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] += ph[i] / s * innovation;
  }
  for (std::size_t i = 0; i < n; ++i) {  // P - K (H P), with H P = (P h^T)^T (P symmetric)
    for (std::size_t j = 0; j < n; ++j) {
      p[i * n + j] -= ph[i] * ph[j] / s;
    }
  }
  return innovation;
}

ProfileEstimator::ProfileEstimator(StiffnessProfile profile, SpaModel model,
                                   const ProfileEstimatorOptions& options)
    : profile_(std::move(profile)), model_(std::move(model)), options_(options) {
  if (!positive(options.deflection_sigma_mm) || !positive(options.pressure_sigma_kpa) ||
      !positive(options.default_force_sigma_n) || !positive(options.default_deformation_sigma_mm) ||
      !(options.shared_fraction >= 0.0 && options.shared_fraction < 1.0)) {
    throw InvalidArgument("INVALID_OPTIONS", "estimator sigmas must be positive, shared in [0, 1)");
  }
  if (!std::isfinite(profile_.gap_mm) || model_.empty()) {
    throw FailedPrecondition("PROFILE_UNUSABLE",
                             "the estimator needs the profile's gap and a model");
  }
  std::vector<double> sd, sf;
  for (std::size_t i = 0; i < profile_.steps.size(); ++i) {
    const ProfileStep& s = profile_.steps[i];
    if (!s.accepted || !std::isfinite(s.pressure_kpa) || !std::isfinite(s.deformation_mm) ||
        !std::isfinite(s.force_n)) {
      continue;
    }
    step_index_.push_back(i);
    pressures_.push_back(s.pressure_kpa);
    deformation_.x.push_back(s.deformation_mm);
    force_.x.push_back(s.force_n);
    sd.push_back(sigma_or(s.deformation_ci95_mm, options.default_deformation_sigma_mm));
    // The force's prior without the model's prediction error: that error is common to the
    // sweep and the closed loop (both evaluate this model) and cancels in every innovation.
    const double f_sigma =
        std::sqrt(force_noise_variance(s.pressure_kpa, s.deflection_mm, sd.back()));
    sf.push_back(positive(f_sigma) ? f_sigma : options.default_force_sigma_n);
  }
  if (pressures_.empty()) {
    throw FailedPrecondition("PROFILE_UNUSABLE", "the profile has no accepted step");
  }
  deformation_.p = prior(sd, options.shared_fraction);
  force_.p = prior(sf, options.shared_fraction);
}

std::vector<double> ProfileEstimator::weights(double pressure_kpa) const {
  const std::size_t n = pressures_.size();
  std::vector<double> h(n, 0.0);
  if (pressure_kpa > pressures_.back() || pressure_kpa < 0.0) {
    return {};
  }
  if (pressure_kpa <= pressures_.front()) {  // between the rest point (0 kPa, fixed) and knot 0
    if (pressures_.front() <= 0.0) {
      h[0] = 1.0;
    } else {
      h[0] = pressure_kpa / pressures_.front();
    }
    return h;
  }
  const auto hi = static_cast<std::size_t>(
      std::lower_bound(pressures_.begin(), pressures_.end(), pressure_kpa) - pressures_.begin());
  const double t = (pressure_kpa - pressures_[hi - 1]) / (pressures_[hi] - pressures_[hi - 1]);
  h[hi - 1] = 1.0 - t;
  h[hi] = t;
  return h;
}

double ProfileEstimator::force_noise_variance(double pressure_kpa, double deflection_mm,
                                              double deflection_sigma_mm) const {
  // The deflection through the line's slope, the pressure through dF/dP (a central difference
  // inside the model's pressures). NaN when the model cannot answer.
  if (!std::isfinite(pressure_kpa) || !std::isfinite(deflection_mm) || deflection_mm < 0.0 ||
      pressure_kpa < model_.min_pressure_kpa() || pressure_kpa > model_.max_pressure_kpa()) {
    return kNaN;
  }
  const double a = model_.line_at(pressure_kpa).slope_n_per_mm;
  const double lo = std::max(model_.min_pressure_kpa(), pressure_kpa - 1.0);
  const double hi = std::min(model_.max_pressure_kpa(), pressure_kpa + 1.0);
  const double dfdp = hi > lo ? (model_.extrapolated_force_n(deflection_mm, hi) -
                                 model_.extrapolated_force_n(deflection_mm, lo)) /
                                    (hi - lo)
                              : 0.0;
  const double sp = options_.pressure_sigma_kpa;
  return a * a * deflection_sigma_mm * deflection_sigma_mm + dfdp * dfdp * sp * sp;
}

EstimatorUpdate ProfileEstimator::update(double pressure_kpa, double deflection_mm) {
  if (!std::isfinite(pressure_kpa) || !std::isfinite(deflection_mm)) {
    throw InvalidArgument("NON_FINITE", "estimator input must be finite");
  }
  EstimatorUpdate out;
  out.pressure_kpa = pressure_kpa;
  const std::vector<double> h = weights(pressure_kpa);
  if (h.empty() || !(deflection_mm > profile_.gap_mm) || pressure_kpa < model_.min_pressure_kpa() ||
      pressure_kpa > model_.max_pressure_kpa()) {
    return out;
  }
  out.deformation_mm = deflection_mm - profile_.gap_mm;
  out.force_n = model_.extrapolated_force_n(deflection_mm, pressure_kpa);
  const double sd = options_.deflection_sigma_mm;
  const double rf = force_noise_variance(pressure_kpa, deflection_mm, sd);
  out.deformation_innovation_mm = deformation_.update(h, out.deformation_mm, sd * sd);
  out.force_innovation_n = force_.update(h, out.force_n, std::max(rf, 1e-8));
  out.used = true;
  ++updates_;
  return out;
}

StiffnessProfile ProfileEstimator::revised() const {
  StiffnessProfile p = profile_;
  const std::size_t n = pressures_.size();
  for (std::size_t k = 0; k < n; ++k) {
    ProfileStep& s = p.steps[step_index_[k]];
    s.deformation_mm = std::max(0.0, deformation_.x[k]);
    s.force_n = std::max(0.0, force_.x[k]);
    s.deflection_mm = p.gap_mm + s.deformation_mm;
    s.deformation_ci95_mm = 1.96 * std::sqrt(std::max(0.0, deformation_.p[k * n + k]));
    s.force_ci95_n = 1.96 * std::sqrt(std::max(0.0, force_.p[k * n + k]));
    s.smoothed_stiffness_n_per_mm = kNaN;
    s.stiffness_sigma_n_per_mm = kNaN;
  }
  // The curve: the contact point and the accepted steps, by deformation (docs/sensing.md).
  std::vector<std::size_t> order = step_index_;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return p.steps[a].deformation_mm < p.steps[b].deformation_mm;
  });
  p.curve.clear();
  p.curve.push_back({kNaN, 0.0, 0.0, kNaN, kNaN, kNaN});
  for (std::size_t i : order) {
    ProfileStep& s = p.steps[i];
    const CurvePoint& prev = p.curve.back();
    const double dx = s.deformation_mm - prev.deformation_mm;
    s.stiffness_n_per_mm = dx > 0.0 ? (s.force_n - prev.force_n) / dx : kNaN;
    p.curve.push_back(
        {s.pressure_kpa, s.deformation_mm, s.force_n, kNaN, kNaN, s.stiffness_n_per_mm});
  }
  if (p.curve.size() > 1) {
    p.curve.front().local_stiffness_n_per_mm = p.curve[1].local_stiffness_n_per_mm;
  }
  return p;
}

}  // namespace spg
