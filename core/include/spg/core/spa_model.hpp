#pragma once
// SPA (soft pneumatic actuator) model: per calibrated pressure a line F = a * deflection + b,
// fitted by QR least squares on the linear regime, with 95 % bounds and outlier reports.
// Between calibrated pressures a and b are interpolated linearly in pressure (documented in
// docs/model.md). Pure: no I/O; (de)serialisation works on strings.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace spg {

/// One blocked-force calibration reading.
struct CalibrationPoint {
  double deflection_mm = 0.0;  ///< imposed tip deflection toward the object
  double pressure_kpa = 0.0;   ///< input pressure
  double force_n = 0.0;        ///< steady tip force on the load cell
};

/// A calibration point left out of the fit, with a stable reason
/// ("NO_CONTACT" for a zero force, "OUTLIER" for a residual outlier, "NON_FINITE", "DUPLICATE").
struct RejectedPoint {
  CalibrationPoint point;
  std::string reason;
  std::string detail;  ///< human text with the numbers (e.g. studentized residual)
};

/// The fitted line at one calibrated pressure.
struct SpaLine {
  double pressure_kpa = 0.0;
  double slope_n_per_mm = 0.0;       ///< a
  double intercept_n = 0.0;          ///< b
  double slope_ci95_n_per_mm = 0.0;  ///< half width of the 95 % confidence interval of a
  double intercept_ci95_n = 0.0;     ///< half width of the 95 % confidence interval of b
  double rmse_n = 0.0;               ///< root mean square residual of the points used
  int points_used = 0;
  /// Mean deflection of the points used (the fit's centroid). With it force_ci95_n is the exact
  /// t band of the mean line; 0 (e.g. a line typed in from a paper) treats a and b as independent.
  double mean_deflection_mm = 0.0;
};

struct FitOptions {
  /// Outlier rule: a point whose externally studentized residual exceeds this is rejected,
  /// one at a time (largest first), refitting after each rejection. At least kMinOutlierT.
  double outlier_t = 4.0;
  int min_points_per_pressure = 3;
  /// Polled between refits; true: the fit throws Cancelled("CANCELLED"). Empty: never.
  std::function<bool()> cancelled;
};

/// Bounds of one fit (docs/model.md, "Limits"): the work is at most O(kMaxOutliers x points).
inline constexpr std::size_t kMaxCalibrationPoints = 65536;
inline constexpr std::size_t kMaxCalibrationPressures = 1000;
inline constexpr std::size_t kMaxOutliers = 200;
inline constexpr double kMinOutlierT = 2.0;

class SpaModel {
 public:
  SpaModel() = default;
  /// Lines must have distinct finite pressures; they are sorted by pressure. Throws
  /// InvalidArgument.
  explicit SpaModel(std::vector<SpaLine> lines, std::string name = {});

  const std::vector<SpaLine>& lines() const noexcept { return lines_; }
  const std::string& name() const noexcept { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }
  bool empty() const noexcept { return lines_.empty(); }
  double min_pressure_kpa() const;
  double max_pressure_kpa() const;
  static constexpr double kMaxDeflectionMm = 10.0;
  /// Largest deflection the calibration measured (the fit sets it from the points used; a model
  /// without it takes kMaxDeflectionMm). Beyond it, up to kMaxDeflectionMm, an evaluation is an
  /// extrapolation of the lines (docs/model.md, "Calibrated range").
  double calibrated_deflection_mm() const noexcept { return calibrated_deflection_mm_; }
  /// Throws InvalidArgument ("NON_FINITE") unless 0 < value <= kMaxDeflectionMm.
  void set_calibrated_deflection_mm(double value);
  /// True beyond the calibrated deflection range (an extrapolation of the lines).
  bool extrapolates(double deflection_mm) const noexcept {
    return deflection_mm > calibrated_deflection_mm_;
  }

  /// Line (a, b and bounds) at any pressure in range, interpolated between calibrated pressures.
  /// Throws OutOfRange ("PRESSURE_OUT_OF_RANGE") outside [min, max] pressure.
  SpaLine line_at(double pressure_kpa) const;
  /// Tip force at (deflection, pressure). Throws OutOfRange ("DEFLECTION_OUT_OF_RANGE" outside
  /// 0..10 mm, "PRESSURE_OUT_OF_RANGE"), InvalidArgument on NaN.
  double force_n(double deflection_mm, double pressure_kpa) const;
  /// The line at this pressure evaluated at any finite deflection >= 0, also beyond 10 mm (an
  /// extrapolation: callers flag it). Throws as line_at, InvalidArgument on NaN or d < 0.
  double extrapolated_force_n(double deflection_mm, double pressure_kpa) const;
  /// Half width of the 95 % band of the force at (deflection, pressure), from the line's bounds.
  double force_ci95_n(double deflection_mm, double pressure_kpa) const;
  /// Half width of the 95 % prediction interval of one finger's force at (deflection, pressure):
  /// the mean line's band and the scatter about the line (its lack of fit included),
  /// t * s * sqrt(1 + 1/n + (d - mean)^2 / Sxx). A line without RMSE or with n < 3: the band.
  double force_pi95_n(double deflection_mm, double pressure_kpa) const;
  /// Deflection at which the tip force equals force_n at this pressure (0..10 mm or OutOfRange).
  double deflection_mm(double force_n, double pressure_kpa) const;
  /// Pressure at which the tip delivers force_n at deflection_mm (in range or OutOfRange).
  double pressure_kpa(double deflection_mm, double force_n) const;
  /// Free-tip deflection (force 0) at this pressure, clamped to 0..10 mm.
  double free_deflection_mm(double pressure_kpa) const;

  /// Documented text format (see docs/model.md). Round-trips exactly to 9 significant digits.
  std::string to_text() const;
  static SpaModel from_text(const std::string& text);  ///< Throws InvalidArgument with line number.

 private:
  std::vector<SpaLine> lines_;
  std::string name_;
  double calibrated_deflection_mm_ = kMaxDeflectionMm;
};

/// Left and right actuator models (identical for a symmetric gripper).
struct GripperModel {
  SpaModel left;
  SpaModel right;
};

/// One model for both fingers, the mean of the two (the grasp planner and loop, which drive one
/// pressure for both, use it): at each pressure of either model inside the range both cover, the
/// line whose slope, intercept, bounds, RMSE and centroid are the means of the two lines there
/// (line_at); points_used the smaller count. The calibrated deflection is the smaller one. Two
/// equal models give that model. Throws FailedPrecondition ("NO_MODEL") for an empty model,
/// InvalidArgument ("NO_COMMON_PRESSURE") when their pressure ranges do not overlap.
SpaModel mean_model(const SpaModel& a, const SpaModel& b);

struct FitResult {
  SpaModel model;
  std::vector<RejectedPoint> rejected;
};

/// Fits one line per distinct pressure. Throws InvalidArgument ("EMPTY_TABLE", "NON_FINITE",
/// "NEGATIVE_PRESSURE", "TOO_FEW_POINTS" naming the pressure, ...). Input order does not matter.
FitResult fit_spa_model(const std::vector<CalibrationPoint>& points,
                        const FitOptions& options = {});

/// Parses a calibration table `delta_s_mm,pressure_kpa,force_n` ('#' comments, header required).
std::vector<CalibrationPoint> parse_calibration_csv(const std::string& text);

/// The shipped default: SRT M3064 fitted from the study's Table 4 (embedded, see docs/model.md).
const SpaModel& default_srt_m3064_model();

}  // namespace spg
