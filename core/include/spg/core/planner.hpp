#pragma once
// Stiffness-aware grasp planning (docs/method.md, Grasp planning): predictions over pressure from
// a sensed profile, their inversion for a target, and a closed-loop correction step.
#include <limits>
#include <vector>

#include "spg/core/sensing.hpp"

namespace spg {

struct GraspPrediction {
  double pressure_kpa = 0.0;
  double deformation_mm = 0.0;
  double force_n = 0.0;
  double deflection_mm = kNaN;  ///< gap + deformation (NaN: the profile has no gap)
  /// The predicted deflection lies beyond the SPA model's calibrated deflection range.
  bool extrapolated = false;
  /// 95 % half widths of the prediction: the sensed steps' intervals interpolated linearly over
  /// pressure (0 at the rest point; NaN where the profile has none).
  double force_ci95_n = kNaN;
  double deformation_ci95_mm = kNaN;
};

/// What the SPA model that sensing and the closed loop use can evaluate: a plan outside its
/// pressure range could not be executed (docs/planning.md, "Model range"). Defaults: no limit.
struct PlanLimits {
  double min_pressure_kpa = 0.0;
  double max_pressure_kpa = std::numeric_limits<double>::infinity();
  double calibrated_deflection_mm = std::numeric_limits<double>::infinity();
};

/// The limits of a model: its calibrated pressures and deflections.
PlanLimits plan_limits(const SpaModel& model);

/// Monotone (Fritsch-Carlson) interpolation over pressure of deformation and force from the
/// profile's points (0 kPa at rest plus accepted steps).
class GraspPlanner {
 public:
  /// Throws FailedPrecondition ("PROFILE_UNUSABLE") with fewer than two usable points.
  explicit GraspPlanner(const StiffnessProfile& profile, const PlanLimits& limits = {});

  double min_pressure_kpa() const;  ///< of the swept profile (0: the rest point)
  double max_pressure_kpa() const;
  /// The pressures a plan may use: the swept range within the limits' pressure range.
  double plannable_min_pressure_kpa() const;
  double plannable_max_pressure_kpa() const;
  double max_force_n() const;
  double max_deformation_mm() const;

  /// Throws OutOfRange ("PRESSURE_OUT_OF_RANGE") outside the swept range.
  GraspPrediction predict(double pressure_kpa) const;
  /// Smallest pressure reaching the target. Throws OutOfRange ("TARGET_UNREACHABLE", lo, hi)
  /// beyond the profile's reach, OutOfRange ("TARGET_BELOW_MODEL_RANGE", lo, hi) when the
  /// pressure lies below the limits' lowest (lo, hi: the plannable targets), and InvalidArgument
  /// on NaN / negative targets.
  GraspPrediction for_force(double force_n) const;
  GraspPrediction for_deformation(double deformation_mm) const;
  /// The profile's inverse without the limits: the smallest swept pressure whose prediction
  /// reaches the value, which is clamped to the profile's reach (for corrections, not plans).
  double inverse_force_kpa(double force_n) const;
  double inverse_deformation_kpa(double deformation_mm) const;

  /// Number of knot values raised by the running maximum that makes measured data monotone
  /// (0 when the profile already increased with pressure; docs/planning.md).
  int monotone_adjustments() const noexcept { return adjustments_; }
  /// The knots (pressure, deformation, force) after the monotone fix, for display.
  std::vector<GraspPrediction> knots() const;

 private:
  GraspPrediction checked(double pressure_kpa, double target, const char* what,
                          const char* unit) const;
  PlanLimits limits_;
  double gap_mm_ = kNaN;
  std::vector<double> p_, d_, f_;
  std::vector<double> fci_, dci_;  ///< the knots' 95 % half widths
  std::vector<double> md_, mf_;    ///< Fritsch-Carlson tangents (per kPa)
  int adjustments_ = 0;
};

enum class TargetKind { kForce, kDeformation };

struct ClosedLoopOptions {
  double max_step_kpa = 10.0;  ///< bound on |next - applied|
  double tolerance_n = 0.02;   ///< force tolerance for "converged"
  double tolerance_mm = 0.05;  ///< deformation tolerance for "converged"
};

struct ClosedLoopStep {
  double next_pressure_kpa = 0.0;
  double measured_force_n = 0.0;  ///< from the model at the measured deflection
  double measured_deformation_mm = 0.0;
  double error = 0.0;  ///< target - measured, in the target's unit
  bool converged = false;
  /// The measured deflection lies beyond the model's calibrated range (force extrapolated).
  bool extrapolated = false;
};

/// From the deflection measured at the applied pressure, the next pressure toward the target,
/// within the planner's plannable pressures.
ClosedLoopStep closed_loop_step(TargetKind kind, double target, double applied_pressure_kpa,
                                double measured_deflection_mm, double gap_mm, const SpaModel& model,
                                const GraspPlanner& planner, const ClosedLoopOptions& options = {});

}  // namespace spg
