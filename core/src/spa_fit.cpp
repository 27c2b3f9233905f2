// Per-pressure QR least-squares fit of the SPA lines with outlier rejection (docs/model.md).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>
#include <utility>
#include <vector>

#include "spg/core/error.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/core/stats.hpp"
#include "text_util.hpp"

namespace spg {
namespace {

// Limits of the table text (docs/model.md): as many rows as a fit takes points, 4 MiB of text.
constexpr std::size_t kMaxCalibrationRows = kMaxCalibrationPoints;
constexpr std::size_t kMaxCalibrationTextBytes = 4u << 20;

std::string num(double v) { return detail::format_brief(v); }

struct LineFit {
  double a = 0.0, b = 0.0, sse = 0.0;
  Eigen::Matrix2d xtx_inv;  // (X^T X)^-1, X = [d 1]
  Eigen::VectorXd residual;
};

LineFit fit_line(const std::vector<CalibrationPoint>& pts) {
  const Eigen::Index n = static_cast<Eigen::Index>(pts.size());
  Eigen::MatrixXd x(n, 2);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    x(i, 0) = pts[static_cast<std::size_t>(i)].deflection_mm;
    x(i, 1) = 1.0;
    y(i) = pts[static_cast<std::size_t>(i)].force_n;
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(x);
  LineFit f;
  const Eigen::Vector2d coef = qr.solve(y);
  f.a = coef(0);
  f.b = coef(1);
  f.residual = y - x * coef;
  f.sse = f.residual.squaredNorm();
  // X = QR, so (X^T X)^-1 = R^-1 R^-T.
  const Eigen::Matrix2d r = qr.matrixQR().topRows(2).triangularView<Eigen::Upper>();
  const Eigen::Matrix2d r_inv = r.triangularView<Eigen::Upper>().solve(Eigen::Matrix2d::Identity());
  f.xtx_inv = r_inv * r_inv.transpose();
  return f;
}

/// Leverage of a point at deflection d: h = x^T (X^T X)^-1 x, x = [d 1].
double leverage(const LineFit& f, double d) {
  const Eigen::Vector2d xi(d, 1.0);
  return xi.dot(f.xtx_inv * xi);
}

/// Externally studentized residual of point i; false if its leverage is 1 (not computable).
bool studentized(const LineFit& f, double d, double e, double n, double& t) {
  const double h = leverage(f, d);
  if (h >= 1.0 - 1e-12) {
    return false;
  }
  const double s2 = (f.sse - e * e / (1.0 - h)) / (n - 3.0);
  t = 0.0;
  if (s2 > 1e-24) {
    t = std::fabs(e) / std::sqrt(s2 * (1.0 - h));
  } else if (std::fabs(e) > 1e-12) {
    t = std::numeric_limits<double>::infinity();  // all others on one line exactly
  }
  return true;
}

/// Largest externally studentized residual, first index of the largest; (0, 0) if none is
/// computable. The definition: every point evaluated, in order.
std::pair<std::size_t, double> max_studentized_exact(const std::vector<CalibrationPoint>& pts,
                                                     const LineFit& f) {
  const double n = static_cast<double>(pts.size());
  std::pair<std::size_t, double> best{0, 0.0};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double t = 0.0;
    if (studentized(f, pts[i].deflection_mm, f.residual(static_cast<Eigen::Index>(i)), n, t) &&
        t > best.second) {
      best = {i, t};
    }
  }
  return best;
}

/// The same result as max_studentized_exact with one division and square root per candidate
/// instead of per point (issue 15). With s^2_(i) = (SSE - r_i) / (n - 3), r_i = e_i^2 / (1 - h_i),
/// t_i^2 = (n - 3) r_i / (SSE - r_i) rises with r_i, so only the points whose r_i is within a
/// relative 1e-8 of the largest (found by cross-multiplying, no division) can hold the largest
/// t; those are evaluated exactly, in order. The margin is far above the rounding of either
/// computation as long as no point carries nearly all of the SSE (1e-4 of it is left), every
/// leverage is below 0.5, (X^T X)^-1 is not huge and the variance is not near 0; otherwise (small
/// or degenerate tables) every point is evaluated.
std::pair<std::size_t, double> max_studentized(const std::vector<CalibrationPoint>& pts,
                                               const LineFit& f) {
  // Leverage as a quadratic in d for the screening (the exact evaluation uses leverage()); its
  // rounding is bounded by the size of the terms, checked below.
  const double qa = f.xtx_inv(0, 0), qb = f.xtx_inv(0, 1) + f.xtx_inv(1, 0), qc = f.xtx_inv(1, 1);
  const double dmax = SpaModel::kMaxDeflectionMm;
  if (!(std::fabs(qa) * dmax * dmax + std::fabs(qb) * dmax + std::fabs(qc) < 1e4)) {
    return max_studentized_exact(pts, f);
  }
  const auto q_of = [&](double d) { return 1.0 - ((qa * d + qb) * d + qc); };
  const double* e = f.residual.data();
  double best_num = 0.0;  // the largest r = num / den so far
  double best_den = 1.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double q = q_of(pts[i].deflection_mm);
    if (!(q > 0.5)) {
      return max_studentized_exact(pts, f);
    }
    const double num = e[i] * e[i];
    if (num * best_den > best_num * q) {
      best_num = num;
      best_den = q;
    }
  }
  const double n = static_cast<double>(pts.size());
  const double r_max = best_num / best_den;
  if (!(r_max > 0.0) || !(f.sse - r_max > 1e-4 * f.sse) || !((f.sse - r_max) / (n - 3.0) > 1e-20)) {
    return max_studentized_exact(pts, f);
  }
  const double floor_num = (1.0 - 1e-8) * best_num;
  std::pair<std::size_t, double> best{0, 0.0};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double t = 0.0;
    if (e[i] * e[i] * best_den >= floor_num * q_of(pts[i].deflection_mm) &&
        studentized(f, pts[i].deflection_mm, e[i], n, t) && t > best.second) {
      best = {i, t};
    }
  }
  return best;
}

/// Whether the points other than `skip` have at least two distinct deflections.
bool distinct_without(const std::vector<CalibrationPoint>& v, std::size_t skip) {
  const std::size_t first = skip == 0 ? 1 : 0;
  for (std::size_t i = first + 1; i < v.size(); ++i) {
    if (i != skip && v[i].deflection_mm != v[first].deflection_mm) {
      return true;
    }
  }
  return false;
}

SpaLine fit_pressure(double pressure, std::vector<CalibrationPoint> pts, const FitOptions& opt,
                     std::vector<RejectedPoint>& rejected, std::size_t& outliers) {
  const auto too_few = [&](const std::string& why) {
    return InvalidArgument("TOO_FEW_POINTS", "pressure " + num(pressure) + " kPa: " + why +
                                                 " (need at least " +
                                                 std::to_string(opt.min_points_per_pressure) +
                                                 " points in the linear regime)");
  };
  if (static_cast<int>(pts.size()) < opt.min_points_per_pressure) {
    throw too_few(std::to_string(pts.size()) + " point(s) with non-zero force");
  }
  const auto distinct = [](const std::vector<CalibrationPoint>& v) {
    return std::any_of(v.begin(), v.end(), [&](const CalibrationPoint& p) {
      return p.deflection_mm != v.front().deflection_mm;
    });
  };
  if (!distinct(pts)) {
    throw too_few("all points share one deflection");
  }
  LineFit f = fit_line(pts);
  while (static_cast<int>(pts.size()) > opt.min_points_per_pressure && pts.size() >= 4) {
    if (opt.cancelled && opt.cancelled()) {
      throw Cancelled("CANCELLED", "the fit was cancelled at " + num(pressure) + " kPa");
    }
    const auto [idx, t] = max_studentized(pts, f);
    if (!(t > opt.outlier_t)) {
      break;
    }
    if (outliers >= kMaxOutliers) {
      throw InvalidArgument("TOO_MANY_OUTLIERS",
                            "more than " + std::to_string(kMaxOutliers) +
                                " outliers by outlier_t " + num(opt.outlier_t) + " (at " +
                                num(pressure) +
                                " kPa): the table is not linear there or outlier_t is too small");
    }
    ++outliers;
    if (!distinct_without(pts, idx)) {
      break;
    }
    RejectedPoint r{pts[idx], "OUTLIER",
                    "externally studentized residual " + num(std::round(t * 100) / 100) + " > " +
                        num(opt.outlier_t) + " (residual " +
                        num(std::round(f.residual(static_cast<Eigen::Index>(idx)) * 1e4) / 1e4) +
                        " N from the line through the other points)"};
    rejected.push_back(std::move(r));
    pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(idx));
    f = fit_line(pts);
  }
  const double n = static_cast<double>(pts.size());
  const double s2 = f.sse / (n - 2.0);
  const double tq = student_t_quantile(0.975, n - 2.0);
  SpaLine line;
  line.pressure_kpa = pressure;
  line.slope_n_per_mm = f.a;
  line.intercept_n = f.b;
  line.slope_ci95_n_per_mm = tq * std::sqrt(std::max(0.0, s2 * f.xtx_inv(0, 0)));
  line.intercept_ci95_n = tq * std::sqrt(std::max(0.0, s2 * f.xtx_inv(1, 1)));
  line.rmse_n = std::sqrt(f.sse / n);
  line.points_used = static_cast<int>(pts.size());
  double sum = 0.0;
  for (const auto& p : pts) {
    sum += p.deflection_mm;
  }
  line.mean_deflection_mm = sum / n;
  return line;
}

}  // namespace

FitResult fit_spa_model(const std::vector<CalibrationPoint>& points, const FitOptions& options) {
  if (!(options.outlier_t >= kMinOutlierT) || options.min_points_per_pressure < 3) {
    throw InvalidArgument("INVALID_OPTIONS", "fit options need outlier_t >= " + num(kMinOutlierT) +
                                                 " and min_points_per_pressure >= 3");
  }
  if (points.empty()) {
    throw InvalidArgument("EMPTY_TABLE", "the calibration table is empty");
  }
  if (points.size() > kMaxCalibrationPoints) {
    throw InvalidArgument("TOO_LARGE", "the calibration table has " +
                                           std::to_string(points.size()) + " points; at most " +
                                           std::to_string(kMaxCalibrationPoints));
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    // Formatted only for the point that is reported.
    const auto where = [&] {
      return "calibration point " + std::to_string(i + 1) + " (" + num(p.deflection_mm) + " mm, " +
             num(p.pressure_kpa) + " kPa, " + num(p.force_n) + " N)";
    };
    if (!std::isfinite(p.deflection_mm) || !std::isfinite(p.pressure_kpa) ||
        !std::isfinite(p.force_n)) {
      throw InvalidArgument("NON_FINITE", where() + " has a non-finite value");
    }
    if (p.pressure_kpa < 0.0) {
      throw InvalidArgument("NEGATIVE_PRESSURE", where() + ": pressure < 0");
    }
    if (p.force_n < 0.0) {
      throw InvalidArgument("NEGATIVE_FORCE", where() + ": force < 0");
    }
    if (p.deflection_mm < 0.0 || p.deflection_mm > SpaModel::kMaxDeflectionMm) {
      throw InvalidArgument("DEFLECTION_OUT_OF_RANGE", where() + ": deflection outside 0..10 mm");
    }
  }
  // Canonical order, so that the result does not depend on the input order.
  std::vector<CalibrationPoint> sorted = points;
  std::sort(sorted.begin(), sorted.end(), [](const CalibrationPoint& a, const CalibrationPoint& b) {
    if (a.pressure_kpa != b.pressure_kpa) {
      return a.pressure_kpa < b.pressure_kpa;
    }
    if (a.deflection_mm != b.deflection_mm) {
      return a.deflection_mm < b.deflection_mm;
    }
    return a.force_n < b.force_n;
  });
  FitResult result;
  // The groups of equal pressure are contiguous in the canonical order; one group per distinct
  // pressure (also one whose rows are all duplicates or without contact: it fails as too few).
  std::vector<std::pair<double, std::vector<CalibrationPoint>>> by_pressure;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const auto& p = sorted[i];
    if (i > 0 && p.pressure_kpa == sorted[i - 1].pressure_kpa &&
        p.deflection_mm == sorted[i - 1].deflection_mm && p.force_n == sorted[i - 1].force_n) {
      result.rejected.push_back({p, "DUPLICATE", "identical to the previous row; used once"});
      continue;
    }
    if (by_pressure.empty() || by_pressure.back().first != p.pressure_kpa) {
      by_pressure.emplace_back(p.pressure_kpa, std::vector<CalibrationPoint>{});
    }
    auto& group = by_pressure.back().second;
    if (p.force_n == 0.0) {
      result.rejected.push_back({p, "NO_CONTACT",
                                 "force 0: the actuator does not reach the load cell (outside the "
                                 "linear regime)"});
      continue;
    }
    group.push_back(p);
  }
  if (by_pressure.size() > kMaxCalibrationPressures) {
    throw InvalidArgument("TOO_MANY_PRESSURES", "the table has " +
                                                    std::to_string(by_pressure.size()) +
                                                    " distinct pressures; at most " +
                                                    std::to_string(kMaxCalibrationPressures));
  }
  std::vector<SpaLine> lines;
  lines.reserve(by_pressure.size());
  std::size_t outliers = 0;
  for (auto& [pressure, group] : by_pressure) {
    lines.push_back(fit_pressure(pressure, std::move(group), options, result.rejected, outliers));
  }
  result.model = SpaModel(std::move(lines));
  // The calibrated deflection range: the largest deflection at which the finger pressed on the
  // load cell (docs/model.md, "Calibrated range").
  double reach = 0.0;
  for (const auto& p : sorted) {
    if (p.force_n > 0.0) reach = std::max(reach, p.deflection_mm);
  }
  if (reach > 0.0) result.model.set_calibrated_deflection_mm(reach);
  return result;
}

std::vector<CalibrationPoint> parse_calibration_csv(const std::string& text) {
  // Views into `text`: no string per line or field (issue 15); the checks and their order are
  // those of the other text formats (content lines first, then the row count, then each row).
  const auto lines =
      detail::content_line_views(text, "the calibration table", kMaxCalibrationTextBytes);
  if (lines.empty()) {
    throw InvalidArgument("EMPTY_TABLE", "the calibration text has no header");
  }
  detail::check_count(lines.size() - 1, kMaxCalibrationRows, "the calibration table", "rows");
  std::vector<std::string_view> header;
  detail::split_field_views(lines[0].text, header);
  int col_d = -1, col_p = -1, col_f = -1;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "delta_s_mm") {
      col_d = static_cast<int>(i);
    }
    if (header[i] == "pressure_kpa") {
      col_p = static_cast<int>(i);
    }
    if (header[i] == "force_n") {
      col_f = static_cast<int>(i);
    }
  }
  if (col_d < 0 || col_p < 0 || col_f < 0) {
    throw InvalidArgument("BAD_HEADER", "line " + std::to_string(lines[0].number) +
                                            ": header must name delta_s_mm, pressure_kpa, force_n");
  }
  std::vector<CalibrationPoint> out;
  out.reserve(lines.size() - 1);
  std::vector<std::string_view> f;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    detail::split_field_views(lines[i].text, f);
    if (f.size() != header.size()) {
      throw InvalidArgument("PARSE_ERROR", "line " + std::to_string(lines[i].number) +
                                               ": expected " + std::to_string(header.size()) +
                                               " fields, got " + std::to_string(f.size()));
    }
    const int n = lines[i].number;
    out.push_back({detail::parse_number(f[static_cast<std::size_t>(col_d)], n, "delta_s_mm"),
                   detail::parse_number(f[static_cast<std::size_t>(col_p)], n, "pressure_kpa"),
                   detail::parse_number(f[static_cast<std::size_t>(col_f)], n, "force_n")});
  }
  if (out.empty()) {
    throw InvalidArgument("EMPTY_TABLE", "the calibration table has no rows");
  }
  return out;
}

}  // namespace spg
