#pragma once
// The mock's finger truth, independent of the per-pressure lines that sensing inverts: one smooth
// surface F(deflection, pressure) fitted by least squares to every contact point of the raw
// calibration table (docs/drivers.md, "Finger truth").
#include <vector>

#include "spg/core/spa_model.hpp"

namespace spg::drivers::mock {

/// F = sum c_ij u^i q^j (u = d / 8 mm, q = P / 100 kPa; i <= 2, j <= 3, i + j <= 4): curvature in
/// deflection and a smooth pressure dependence. Inside the fitted box it is the polynomial;
/// outside it is continued physically:
/// - below the lowest fitted pressure P0 it blends linearly toward the 0 kPa finger, a pure
///   restoring spring F = k0 d (k0 = dF/dd at 0 mm, P0): F(d, 0) = k0 d, so F(0, 0) = 0;
/// - beyond the fitted deflections and above the highest pressure it continues linearly (C1).
class FingerSurface {
 public:
  /// Fits the surface to the points with a force > 0 (a zero force means no contact), dropping
  /// up to 5 outliers one at a time (externally studentized residual > 4). Throws InvalidArgument
  /// ("TOO_FEW_POINTS") with fewer points than terms.
  static FingerSurface fit(const std::vector<CalibrationPoint>& points);
  /// The surface fitted to the study's Table 4 (embedded, spg/core/study_tables.hpp).
  static const FingerSurface& study();

  double force_n(double deflection_mm, double pressure_kpa) const;

  double rmse_n() const noexcept { return rmse_n_; }
  int points_used() const noexcept { return points_used_; }
  const std::vector<CalibrationPoint>& outliers() const noexcept { return outliers_; }
  double min_pressure_kpa() const noexcept { return p0_; }
  double max_pressure_kpa() const noexcept { return p1_; }
  double max_deflection_mm() const noexcept { return d1_; }

 private:
  double poly(double d, double p) const;    ///< the polynomial itself
  double inside(double d, double p) const;  ///< continued beyond [0, d1] in deflection
  double dpoly_dd(double d, double p) const;
  double dpoly_dp(double d, double p) const;
  std::vector<double> c_;
  double p0_ = 10.0, p1_ = 100.0, d1_ = 8.0;
  double rmse_n_ = 0.0;
  int points_used_ = 0;
  std::vector<CalibrationPoint> outliers_;
};

}  // namespace spg::drivers::mock
