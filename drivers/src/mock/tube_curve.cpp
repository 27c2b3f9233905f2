// The smooth backbone of a mock tube (physics.hpp, TubeCurve; docs/drivers.md, "Object"): the
// study's compression table smoothed by a local quadratic at each of its 0.1 mm knots, then a
// monotone cubic Hermite between the knots.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mock/physics.hpp"

namespace spg::drivers::mock {

namespace {

/// Value and slope at x0 of the tricube-weighted least-squares quadratic through the points with
/// lo <= x <= hi.
std::pair<double, double> local_quadratic(const std::vector<double>& x,
                                          const std::vector<double>& y, double x0, double lo,
                                          double hi) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  // The weight reaches 0 just beyond the farthest point, so every point in the window counts.
  const double reach = std::max(x0 - lo, hi - x0) * 1.25;
  for (size_t i = 0; i < x.size(); ++i) {
    if (x[i] < lo - 1e-9 || x[i] > hi + 1e-9) continue;
    const double u = x[i] - x0;
    const double r = std::fabs(u) / reach;
    const double w = std::pow(1.0 - r * r * r, 3);
    const Eigen::Vector3d v(1.0, u, u * u);
    a += w * v * v.transpose();
    b += w * y[i] * v;
  }
  const Eigen::Vector3d c = a.ldlt().solve(b);
  return {c[0], c[1]};
}

}  // namespace

TubeCurve TubeCurve::smoothed(const std::vector<double>& d, const std::vector<double>& f,
                              double half_window_mm) {
  const size_t n = d.size();
  if (n < 12 || f.size() != n || !(half_window_mm > 0.0)) {
    throw std::invalid_argument("a tube curve needs at least 12 points and a window > 0");
  }
  TubeCurve c;
  // The tail beyond the table: linear with the slope of its last 1 mm (10 intervals), as before.
  c.tail_slope_ = (f[n - 1] - f[n - 11]) / (d[n - 1] - d[n - 11]);
  // The points smoothed: the table, and the tail's line for one window beyond its end so that
  // the last knots are fitted on both sides and meet the tail.
  std::vector<double> x = d, y = f;
  const double step = d[n - 1] - d[n - 2];
  for (double t = step; t <= half_window_mm + 1e-9; t += step) {
    x.push_back(d[n - 1] + t);
    y.push_back(f[n - 1] + c.tail_slope_ * t);
  }
  // Knots: the table's deformations. The window spans 2 * half_window_mm; near 0 it is shifted
  // to [0, 2 * half_window_mm] rather than shrunk.
  c.x_ = d;
  for (double x0 : c.x_) {
    const double lo = std::max(0.0, x0 - half_window_mm);
    const auto [value, slope] = local_quadratic(x, y, x0, lo, lo + 2.0 * half_window_mm);
    c.f_.push_back(std::max(0.0, value));
    c.s_.push_back(std::max(0.0, slope));
  }
  c.f_.front() = 0.0;
  c.s_.back() = c.tail_slope_;  // C1 into the tail
  for (size_t i = 1; i < c.f_.size(); ++i) c.f_[i] = std::max(c.f_[i], c.f_[i - 1]);
  // Monotone Hermite (Fritsch-Carlson): flat where the knots are, slopes limited so that no
  // interval overshoots.
  for (size_t i = 0; i + 1 < c.x_.size(); ++i) {
    const double secant = (c.f_[i + 1] - c.f_[i]) / (c.x_[i + 1] - c.x_[i]);
    if (secant <= 0.0) {
      c.s_[i] = c.s_[i + 1] = 0.0;
      continue;
    }
    const double a = c.s_[i] / secant, b = c.s_[i + 1] / secant;
    const double h = std::hypot(a, b);
    if (h > 3.0) {
      c.s_[i] = 3.0 / h * a * secant;
      c.s_[i + 1] = 3.0 / h * b * secant;
    }
  }
  c.tail_slope_ = c.s_.back();  // the limit may have lowered it; the tail stays C1
  return c;
}

double TubeCurve::force_n(double x) const {
  if (!(x > 0.0)) return 0.0;
  if (x >= x_.back()) return f_.back() + tail_slope_ * (x - x_.back());
  const size_t i = static_cast<size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1;
  const double h = x_[i + 1] - x_[i], t = (x - x_[i]) / h;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * f_[i] + (t3 - 2 * t2 + t) * h * s_[i] +
         (-2 * t3 + 3 * t2) * f_[i + 1] + (t3 - t2) * h * s_[i + 1];
}

double TubeCurve::slope_n_per_mm(double x) const {
  if (x < 0.0) return 0.0;
  if (x >= x_.back()) return tail_slope_;
  const size_t i = static_cast<size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1;
  const double h = x_[i + 1] - x_[i], t = (x - x_[i]) / h;
  const double t2 = t * t;
  return (6 * t2 - 6 * t) / h * f_[i] + (3 * t2 - 4 * t + 1) * s_[i] +
         (-6 * t2 + 6 * t) / h * f_[i + 1] + (3 * t2 - 2 * t) * s_[i + 1];
}

}  // namespace spg::drivers::mock
