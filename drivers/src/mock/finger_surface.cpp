// The mock's finger surface (finger_surface.hpp).
#include "mock/finger_surface.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "spg/core/error.hpp"
#include "spg/core/study_tables.hpp"

namespace spg::drivers::mock {
namespace {

constexpr double kU = 8.0;    // mm: deflection scale
constexpr double kQ = 100.0;  // kPa: pressure scale
struct Term {
  int i, j;
};
// Powers of u (deflection) and q (pressure).
constexpr Term kTerms[] = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {1, 0}, {1, 1},
                           {1, 2}, {1, 3}, {2, 0}, {2, 1}, {2, 2}};
constexpr int kN = static_cast<int>(sizeof(kTerms) / sizeof(kTerms[0]));

Eigen::RowVectorXd basis(double d, double p) {
  Eigen::RowVectorXd r(kN);
  const double u = d / kU, q = p / kQ;
  for (int k = 0; k < kN; ++k) r(k) = std::pow(u, kTerms[k].i) * std::pow(q, kTerms[k].j);
  return r;
}

}  // namespace

FingerSurface FingerSurface::fit(const std::vector<CalibrationPoint>& points) {
  std::vector<CalibrationPoint> pts;
  for (const auto& p : points)
    if (p.force_n > 0.0) pts.push_back(p);
  FingerSurface s;
  for (int round = 0;; ++round) {
    const Eigen::Index n = static_cast<Eigen::Index>(pts.size());
    if (n <= kN + 1)
      throw InvalidArgument("TOO_FEW_POINTS", "the finger surface needs more contact points");
    Eigen::MatrixXd x(n, kN);
    Eigen::VectorXd y(n);
    for (Eigen::Index r = 0; r < n; ++r) {
      const auto& p = pts[static_cast<std::size_t>(r)];
      x.row(r) = basis(p.deflection_mm, p.pressure_kpa);
      y(r) = p.force_n;
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
    const Eigen::VectorXd c = qr.solve(y);
    const Eigen::VectorXd e = y - x * c;
    const double sse = e.squaredNorm();
    // Hat values for the studentized residuals: h = diag(X (X'X)^-1 X').
    const Eigen::MatrixXd xtx_inv = (x.transpose() * x).inverse();
    Eigen::Index worst = -1;
    double worst_t = 4.0;
    for (Eigen::Index r = 0; r < n && round < 5; ++r) {
      const double h = x.row(r) * xtx_inv * x.row(r).transpose();
      const double s2 = (sse - e(r) * e(r) / (1.0 - h)) / static_cast<double>(n - kN - 1);
      const double t = std::fabs(e(r)) / std::sqrt(std::max(s2 * (1.0 - h), 1e-300));
      if (t > worst_t) {
        worst_t = t;
        worst = r;
      }
    }
    if (worst >= 0) {
      s.outliers_.push_back(pts[static_cast<std::size_t>(worst)]);
      pts.erase(pts.begin() + worst);
      continue;
    }
    s.c_.assign(c.data(), c.data() + kN);
    s.rmse_n_ = std::sqrt(sse / static_cast<double>(n));
    s.points_used_ = static_cast<int>(n);
    break;
  }
  const auto [pmin, pmax] = std::minmax_element(
      pts.begin(), pts.end(), [](const CalibrationPoint& a, const CalibrationPoint& b) {
        return a.pressure_kpa < b.pressure_kpa;
      });
  s.p0_ = pmin->pressure_kpa;
  s.p1_ = pmax->pressure_kpa;
  s.d1_ = std::max_element(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
            return a.deflection_mm < b.deflection_mm;
          })->deflection_mm;
  return s;
}

const FingerSurface& FingerSurface::study() {
  static const FingerSurface s = fit(parse_calibration_csv(study_calibration_csv()));
  return s;
}

double FingerSurface::poly(double d, double p) const {
  const Eigen::RowVectorXd b = basis(d, p);
  double f = 0.0;
  for (int k = 0; k < kN; ++k) f += b(k) * c_[static_cast<std::size_t>(k)];
  return f;
}

double FingerSurface::dpoly_dd(double d, double p) const {
  const double u = d / kU, q = p / kQ;
  double g = 0.0;
  for (int k = 0; k < kN; ++k) {
    const Term t = kTerms[k];
    if (t.i > 0)
      g += c_[static_cast<std::size_t>(k)] * t.i * std::pow(u, t.i - 1) * std::pow(q, t.j);
  }
  return g / kU;
}

double FingerSurface::dpoly_dp(double d, double p) const {
  const double u = d / kU, q = p / kQ;
  double g = 0.0;
  for (int k = 0; k < kN; ++k) {
    const Term t = kTerms[k];
    if (t.j > 0)
      g += c_[static_cast<std::size_t>(k)] * t.j * std::pow(u, t.i) * std::pow(q, t.j - 1);
  }
  return g / kQ;
}

double FingerSurface::inside(double d, double p) const {
  if (d < 0.0) return poly(0.0, p) + dpoly_dd(0.0, p) * d;
  if (d > d1_) return poly(d1_, p) + dpoly_dd(d1_, p) * (d - d1_);
  return poly(d, p);
}

double FingerSurface::force_n(double d, double p) const {
  if (p > p1_) {
    const double dd = std::clamp(d, 0.0, d1_);
    return inside(d, p1_) + dpoly_dp(dd, p1_) * (p - p1_);
  }
  if (p >= p0_) return inside(d, p);
  const double w = std::max(p, 0.0) / p0_;
  const double k0 = dpoly_dd(0.0, p0_);
  return w * inside(d, p0_) + (1.0 - w) * k0 * d;
}

}  // namespace spg::drivers::mock
