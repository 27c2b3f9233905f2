#pragma once
// The stiffness-sensing sweep (docs/method.md, "Sensing stiffness by squeezing": the sweep, the
// rest frame and the per-step measurement). Runs inside a Motion: the motion vents on completion,
// on Stop, on cancel and on every error. Failures are exceptions from spg/core/error.hpp with
// stable reasons:
//   InvalidArgument    "INVALID_PLAN", "PRESSURE_OUT_OF_LIMITS" (a planned pressure beyond limits),
//                      "PRESSURE_NOT_RECORDED" (replay: names the recorded pressures)
//   FailedPrecondition "NOT_ACTIVE", "NO_CAMERA", "NO_RIG", "REST_FRAME_INVALID", "GAP_UNKNOWN"
//   Unavailable        "SETTLE_TIMEOUT", "PRESSURE_SENSOR_STUCK", "PRESSURE_SAG", "RIG_STALLED",
//                      "CAMERA_LOST" or any other driver reason (the message names the pressure)
//   Aborted            "STOPPED" (Stop interrupted the motion)
//   Cancelled          "CANCELLED"
// A frame the vision pipeline rejects is not an error: its step is marked invalid with the reason.
#include <functional>
#include <string>
#include <vector>

#include "spg/core/sensing.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/drivers/driver.hpp"
#include "spg/procedures/motion.hpp"
#include "spg/procedures/settle.hpp"
#include "spg/vision/deflection.hpp"
#include "spg/vision/pipeline.hpp"

namespace spg::procedures {

using drivers::kNaN;

struct SweepPlan {
  std::vector<double> pressures_kpa = {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100};
  SettleRule settle;
  bool release_between_steps = true;  ///< vent and settle at 0 kPa after each step (the study)
  int rest_frames = 4;                ///< frames averaged (pixels) into the 0 kPa rest frame
  int frames_per_step = 1;            ///< frames averaged (pixels) at each step
  /// Known object width; NaN: the driver's hint, else the object edges of the rest frame.
  double object_width_mm = kNaN;
};

struct SweepFrame;

struct SweepProgress {
  int step = 0;  ///< 0-based; -1 for the rest frame
  int steps = 0;
  double pressure_kpa = 0.0;
  std::string phase;  ///< "rest", "settle", "capture", "measured", "release", "done"
  const SweepFrame* frame = nullptr;  ///< "measured": the step's frame, during the call
};

/// One step as measured.
struct SweepFrame {
  double pressure_kpa = 0.0;            ///< commanded
  double measured_pressure_kpa = kNaN;  ///< mean of the settled reads
  double settle_time_s = kNaN;          ///< driver time from command to settled
  int64_t stamp_ns = 0;                 ///< of the (last) frame
  bool valid = false;
  std::string reason;  ///< vision's rejection reason when !valid
  std::string detail;
  vision::FrameMeasurement measurement;
  vision::SideDeflection deflection;
  int frames = 0;  ///< frames captured for this step (a ramp point: the frames of its bin)
};

struct SweepResult {
  SensingInput input;              ///< ready for spg::sense_stiffness
  vision::FrameMeasurement rest;   ///< the (averaged) 0 kPa frame
  vision::GapEstimate gaps;        ///< from the rest frame's edges (NaN without edges)
  std::string gap_source;          ///< "edges", "plan_width", "driver_width"
  std::vector<SweepFrame> frames;  ///< one per planned pressure, in plan order (ramp: per point)
  double duration_s = 0.0;         ///< driver time
  int captured_frames = 0;         ///< every frame captured after the rest frame
  int unsettled_frames = 0;        ///< ramp: frames the deflection settle test refused
};

/// Runs the sensing sweep. The driver must be active and have a camera.
SweepResult run_sweep(Motion& motion, const vision::StereoPipeline& pipeline, const SweepPlan& plan,
                      const std::function<void(const SweepProgress&)>& progress = {});

}  // namespace spg::procedures
