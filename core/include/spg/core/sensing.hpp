#pragma once
// Stiffness sensing through pincer grasping (docs/method.md, Stiffness sensing procedure): from a
// pressure sweep of tip deflections, the gap and the SPA model, the object's force-deformation
// curve and stiffness.
#include <limits>
#include <string>
#include <vector>

#include "spg/core/spa_model.hpp"

namespace spg {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One step of a sweep as measured (by vision or replay). Deflections are toward the object.
struct SweepSample {
  double pressure_kpa = 0.0;
  bool valid = true;                 ///< false: the frame was rejected upstream
  std::string reason;                ///< why it was rejected (stable UPPER_SNAKE)
  double left_deflection_mm = kNaN;  ///< per-side value, NaN if not measured
  double right_deflection_mm = kNaN;
  double symmetric_deflection_mm = kNaN;  ///< the study's (rest distance - distance) / 2
  double deflection_sigma_mm = kNaN;  ///< 1-sigma of this step's deflection; NaN: options default
};

/// Which deflection drives sensing.
enum class DeflectionSource { kSymmetric, kPerSide };

struct SensingInput {
  std::vector<SweepSample> samples;  ///< any order; sorted by pressure inside
  double left_gap_mm = kNaN;         ///< G per side
  double right_gap_mm = kNaN;
  double object_width_mm = kNaN;  ///< informative, carried to the profile
};

/// The vision's error terms, 1-sigma per tip (docs/sensing.md, "Uncertainty"). A tip's
/// deflection is its position minus its rest position, the gap the edge's position minus the
/// rest position: the rest term is shared by every step and the gap (their errors correlate),
/// the deformation (position minus edge) does not see it.
struct VisionSigmas {
  double rest_mm = 0.02;      ///< rest tip position, along the closing axis
  double edge_mm = 0.02;      ///< object edge position (the gap only)
  double scale = 0.0085;      ///< relative error of every length (the stereo calibration)
  double pressure_kpa = 0.2;  ///< applied pressure against the step's nominal one (per step)
};

struct SensingOptions {
  DeflectionSource source = DeflectionSource::kSymmetric;
  /// Per-step 1-sigma of a deflection (independent between steps) when a sample has none.
  double default_deflection_sigma_mm = 0.055;
  VisionSigmas vision;
  /// Monte Carlo replicas of the shared and per-step terms and the model's prediction error
  /// behind every interval (0: first-order intervals without the shared terms). Seeded: the
  /// result is deterministic.
  int replicas = 400;
  unsigned seed = 1;
  /// Smoothed stiffness: local quadratic least-squares fit of F over delta_O in a window of this
  /// half width (mm), evaluated at each point (documented in docs/sensing.md).
  double smoothing_half_width_mm = 1.0;
  /// Share of the object's force that may still relax after the capture (its creep during the
  /// dwell): the sensed slope may exceed the static one by up to this share of it. Enters the
  /// stiffness interval as a rectangular term (docs/sensing.md, "Uncertainty"); 0: elastic.
  double relaxation_share = 0.1;
};

/// One input step after the method's rules.
struct ProfileStep {
  double pressure_kpa = 0.0;
  double deflection_mm = kNaN;  ///< the value sensing used
  double symmetric_deflection_mm = kNaN;
  double left_deflection_mm = kNaN;
  double right_deflection_mm = kNaN;
  double deformation_mm = kNaN;       ///< delta_O = delta_S - G (mean of sides)
  double force_n = kNaN;              ///< F_O = F_S from the model (mean of sides)
  double force_ci95_n = kNaN;         ///< 95 % half width (docs/sensing.md, "Uncertainty")
  double deformation_ci95_mm = kNaN;  ///< 95 % half width of the deformation
  double left_force_n = kNaN;
  double right_force_n = kNaN;
  double force_mismatch_n = kNaN;    ///< |left - right| where both sides are known
  double stiffness_n_per_mm = kNaN;  ///< local k_O (finite difference on the curve)
  double smoothed_stiffness_n_per_mm = kNaN;
  double stiffness_sigma_n_per_mm = kNaN;  ///< 1-sigma of the smoothed stiffness (the 95 %
                                           ///< half width is 1.96 of it)
  bool accepted = false;
  std::string reason;  ///< empty if accepted: "NO_CONTACT", "OUT_OF_MODEL", ...
};

/// A point of the continuous force-deformation curve (contact point plus accepted steps).
struct CurvePoint {
  double pressure_kpa = kNaN;  ///< NaN for the contact point when its pressure is unknown
  double deformation_mm = 0.0;
  double force_n = 0.0;
  double stiffness_n_per_mm = kNaN;        ///< smoothed k_O (docs/sensing.md)
  double stiffness_sigma_n_per_mm = kNaN;  ///< 1-sigma of the smoothed k_O
  /// Local k_O: backward finite difference to the previous curve point (the contact point takes
  /// the first segment's slope). This is the study's k_O = dF_O / d delta_O.
  double local_stiffness_n_per_mm = kNaN;
};

struct StiffnessProfile {
  std::vector<ProfileStep> steps;  ///< every input step, sorted by pressure
  std::vector<CurvePoint> curve;   ///< sorted by deformation, starts at the contact point
  double gap_mm = kNaN;            ///< mean of the sides
  double left_gap_mm = kNaN;
  double right_gap_mm = kNaN;
  double object_width_mm = kNaN;
  double max_force_mismatch_n = kNaN;
  DeflectionSource source = DeflectionSource::kSymmetric;
};

/// Applies the method. Throws InvalidArgument (NaN gap, NaN pressure, duplicate pressure, ...)
/// and FailedPrecondition ("NO_CONTACT": no step touched the object).
StiffnessProfile sense_stiffness(const SensingInput& input, const GripperModel& model,
                                 const SensingOptions& options = {});

}  // namespace spg
