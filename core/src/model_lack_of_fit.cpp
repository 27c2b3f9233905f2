// The SPA model's errors beyond its per-line prediction interval (model_lack_of_fit.hpp).
#include "spg/core/model_lack_of_fit.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "spg/core/stats.hpp"

namespace spg {
namespace {

/// The deflections a line was calibrated on: 0..span (its points evenly cover it).
double span_mm(const SpaModel& m, const SpaLine& l) {
  return l.mean_deflection_mm > 0.0
             ? std::min(2.0 * l.mean_deflection_mm, m.calibrated_deflection_mm())
             : m.calibrated_deflection_mm();
}

/// Student's t 97.5 % quantile for the small integer dof of a line fit (computed once).
double t975(int dof) {
  static const std::vector<double> table = [] {
    std::vector<double> t(201, 0.0);
    for (int k = 1; k <= 200; ++k) {
      t[static_cast<std::size_t>(k)] = student_t_quantile(0.975, k);
    }
    return t;
  }();
  return dof >= 1 && dof <= 200 ? table[static_cast<std::size_t>(dof)] : 1.959963984540054;
}

/// Variance of the mean line's force at d (its band over the t quantile).
double band_variance(const SpaLine& l, double d) {
  const double xbar = l.mean_deflection_mm;
  const double dx = d - xbar;
  const double v = l.intercept_ci95_n * l.intercept_ci95_n +
                   l.slope_ci95_n_per_mm * l.slope_ci95_n_per_mm * (dx * dx - xbar * xbar);
  const double t = t975(l.points_used - 2);
  return std::max(v, 0.0) / (t * t);
}

double line_extrapolation_sigma(const SpaModel& m, const SpaLine& l, double d) {
  const double span = span_mm(m, l);
  const double e = d - span;
  if (!(e > 0.0) || !(l.rmse_n > 0.0) || !(span > 0.0)) {
    return 0.0;
  }
  const double c = 6.0 * std::sqrt(5.0) * l.rmse_n / (span * span);
  return c * (span * e + e * e);
}

}  // namespace

double between_pressure_sigma_n(const SpaModel& model, double d) {
  std::vector<const SpaLine*> usable;
  double widest = 0.0;
  for (const SpaLine& l : model.lines()) {
    widest = std::max(widest, span_mm(model, l));
  }
  const double reach = std::min(d, widest);
  for (const SpaLine& l : model.lines()) {
    if (span_mm(model, l) >= reach) {
      usable.push_back(&l);
    }
  }
  if (usable.size() < 3) {
    return 0.0;
  }
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 1; i + 1 < usable.size(); ++i) {
    const SpaLine& a = *usable[i - 1];
    const SpaLine& b = *usable[i];
    const SpaLine& c = *usable[i + 1];
    const double width = c.pressure_kpa - a.pressure_kpa;
    const double wa = (c.pressure_kpa - b.pressure_kpa) / width;
    const double wc = (b.pressure_kpa - a.pressure_kpa) / width;
    const auto f = [d](const SpaLine& l) { return l.slope_n_per_mm * d + l.intercept_n; };
    const double e = wa * f(a) + wc * f(c) - f(b);  // 0 for a dependence linear in pressure
    const double norm = 1.0 / (wa * wa + wc * wc + 1.0);
    // The pseudo-residual's variance from the lines' own bands, already in their intervals.
    const double own =
        wa * wa * band_variance(a, d) + wc * wc * band_variance(c, d) + band_variance(b, d);
    sum += norm * (e * e - own);
    ++n;
  }
  return std::sqrt(std::max(0.0, sum / n));
}

double extrapolation_sigma_n(const SpaModel& model, double d, double p) {
  const auto& lines = model.lines();
  if (lines.empty()) {
    return 0.0;
  }
  if (p <= lines.front().pressure_kpa) {
    return line_extrapolation_sigma(model, lines.front(), d);
  }
  if (p >= lines.back().pressure_kpa) {
    return line_extrapolation_sigma(model, lines.back(), d);
  }
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (p <= lines[i].pressure_kpa) {
      const double t =
          (p - lines[i - 1].pressure_kpa) / (lines[i].pressure_kpa - lines[i - 1].pressure_kpa);
      return (1.0 - t) * line_extrapolation_sigma(model, lines[i - 1], d) +
             t * line_extrapolation_sigma(model, lines[i], d);
    }
  }
  return 0.0;
}

}  // namespace spg
