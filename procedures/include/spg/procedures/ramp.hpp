#pragma once
// Continuous-ramp sensing (docs/sensing.md, "Continuous-ramp sensing"): instead of the study's
// settled steps, the pressure set-point rises continuously while the camera captures at its rate.
// Each frame carries the pressure read back at its capture (the regulator lags the set-point),
// frames pass a deflection-based settle test, and the frames whose read-back pressure falls into
// one bin are averaged (pixels) into one point of the curve. Returns the same SweepResult as the
// sweep, ready for spg::sense_stiffness. Runs inside a Motion (it vents on every exit).
// Failures, as the sweep's (sweep.hpp), with these reasons:
//   InvalidArgument    "INVALID_PLAN" (rate <= 0, NaN or above kMaxRampRateKpaPerS, bad period,
//                      bin, window or too many points), "PRESSURE_OUT_OF_LIMITS"
//   FailedPrecondition "NOT_ACTIVE", "NO_CAMERA", "REST_FRAME_INVALID", "GAP_UNKNOWN"
//   Unavailable        "SETTLE_TIMEOUT" (the pressure did not reach the end, or the deflection
//                      did not settle, within the rule's timeout), "PRESSURE_SENSOR_STUCK",
//                      "CAMERA_LOST" or any other driver reason
//   Aborted            "STOPPED"; Cancelled "CANCELLED"
#include <functional>

#include "spg/procedures/sweep.hpp"

namespace spg::procedures {

/// Fastest set-point ramp a plan may ask for (kPa/s). At 50 kPa/s and 30 frames/s a 1 kPa bin
/// gets under one frame and the regulator (the mock's time constant: 0.3 s) lags by 15 kPa.
inline constexpr double kMaxRampRateKpaPerS = 50.0;
/// Most points a ramp may produce (the telemetry profile carries 128 steps).
inline constexpr int kMaxRampPoints = 120;

struct RampPlan {
  double end_kpa = 100.0;              ///< the ramp runs from 0 kPa (the rest frame) to this
  double rate_kpa_per_s = 10.0;        ///< set-point slope, (0, kMaxRampRateKpaPerS]
  double frame_period_s = 1.0 / 30.0;  ///< the camera's rate; the loop paces on the driver clock
  /// Frames whose read-back pressure rounds to the same multiple of bin_kpa are averaged into one
  /// point (its pressure: the mean read-back).
  double bin_kpa = 1.0;
  /// Deflection-based settle test: the symmetric deflection's slope over the last
  /// `rate_window_frames` frames (least squares against the frames' stamps). Above this the
  /// frame is refused (not quasi-static: the object's creep lags a fast tip) and the set-point
  /// holds until the tips slow down. Infinity: every frame is accepted. docs/sensing.md gives
  /// the figures behind the default.
  double max_deflection_rate_mm_per_s = 2.0;
  int rate_window_frames = 9;
  /// The rest frame settles by this rule; its tolerance and timeout also bound the ramp's end
  /// (read-back within tolerance of end_kpa) and a set-point held by the settle test.
  SettleRule settle;
  int rest_frames = 4;
  double object_width_mm = drivers::kNaN;  ///< as SweepPlan::object_width_mm
};

/// Throws InvalidArgument("INVALID_PLAN") for an unusable plan.
void check_ramp_plan(const RampPlan& plan);

/// Runs the ramp. Progress: "rest", then per point "measured" (step = point index, steps = the
/// planned bins, frame = the point), then "done".
SweepResult run_ramp_sweep(Motion& motion, const vision::StereoPipeline& pipeline,
                           const RampPlan& plan,
                           const std::function<void(const SweepProgress&)>& progress = {});

}  // namespace spg::procedures
