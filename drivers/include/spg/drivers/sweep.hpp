#pragma once
// The procedures that drive the hardware: the stiffness-sensing sweep (method.md section 4, step
// 1-3) and the SPA calibration on the rig (section 3). Used by the daemon and the tests.
//
// Both vent on completion, on cancel and on every error. Failures are exceptions from
// spg/core/error.hpp with stable reasons:
//   InvalidArgument    "INVALID_PLAN", "PRESSURE_OUT_OF_LIMITS" (a planned pressure beyond limits),
//                      "PRESSURE_NOT_RECORDED" (replay: names the recorded pressures)
//   FailedPrecondition "NOT_ACTIVE", "NO_CAMERA", "NO_RIG", "REST_FRAME_INVALID", "GAP_UNKNOWN"
//   Unavailable        "SETTLE_TIMEOUT", "PRESSURE_SENSOR_STUCK", "PRESSURE_SAG", "RIG_STALLED",
//                      "CAMERA_LOST" or any other driver reason (the message names the pressure)
//   Cancelled          "CANCELLED"
// A frame the vision pipeline rejects is not an error: its step is marked invalid with the reason.
#include <functional>
#include <string>
#include <vector>

#include "spg/core/sensing.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/drivers/driver.hpp"
#include "spg/vision/deflection.hpp"
#include "spg/vision/pipeline.hpp"

namespace spg::drivers {

/// When is the pressure "at steady state". Times are in the driver's clock (Driver::now_ns).
struct SettleRule {
  double tolerance_kpa = 0.5;  ///< |read - command| within this ...
  int consecutive_reads = 5;   ///< ... for this many reads in a row
  double poll_interval_s = 0.02;
  double timeout_s = 5.0;  ///< else SETTLE_TIMEOUT
  /// After the command moved by more than 2 tolerances, this many reads identical to the first
  /// one: PRESSURE_SENSOR_STUCK.
  int stuck_reads = 25;
  /// Once settled, reads below command - 2 tolerances for consecutive_reads reads, or after the
  /// hold check: PRESSURE_SAG.
  /// Once settled, wait this long before going on (the regulator's last approach inside the band
  /// and the SPA's mechanical settling; without it the capture sees the band's edge).
  double dwell_s = 0.5;
  double hold_check_s = 0.5;  ///< after the capture, the pressure is read again after this
};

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
};

struct SweepResult {
  SensingInput input;              ///< ready for spg::sense_stiffness
  vision::FrameMeasurement rest;   ///< the (averaged) 0 kPa frame
  vision::GapEstimate gaps;        ///< from the rest frame's edges (NaN without edges)
  std::string gap_source;          ///< "edges", "plan_width", "driver_width"
  std::vector<SweepFrame> frames;  ///< one per planned pressure, in plan order
  double duration_s = 0.0;         ///< driver time
};

using CancelFn = std::function<bool()>;

/// Runs the sensing sweep. The driver must be active and have a camera.
SweepResult run_sweep(Driver& driver, const vision::StereoPipeline& pipeline, const SweepPlan& plan,
                      const CancelFn& cancelled,
                      const std::function<void(const SweepProgress&)>& progress = {});

/// Commands a pressure and waits until the rule says it is steady. Returns the mean settled read.
/// Throws as above ("SETTLE_TIMEOUT", "PRESSURE_SENSOR_STUCK", "PRESSURE_SAG", "CANCELLED").
/// Does not vent on failure (the procedures do).
double settle_at(Driver& driver, double pressure_kpa, const SettleRule& rule,
                 const CancelFn& cancelled, double* settle_time_s = nullptr);

struct RigCalibrationPlan {
  std::vector<double> pressures_kpa = {10, 20, 30, 40, 50, 60, 70, 80, 90, 100};
  std::vector<double> deflections_mm;  ///< empty: 0..8 mm in 0.2 mm steps (the study's grid)
  SettleRule settle;
  double dwell_s = 0.2;     ///< after each stage move, before reading
  int reads_per_point = 1;  ///< load-cell reads averaged per point
};

struct RigProgress {
  int point = 0;
  int points = 0;
  double pressure_kpa = 0.0;
  double deflection_mm = 0.0;
};

/// Imposes every deflection at every pressure and reads the load cell: the table for
/// spg::fit_spa_model. The driver must be active and have a rig.
std::vector<CalibrationPoint> run_rig_calibration(
    Driver& driver, const RigCalibrationPlan& plan, const CancelFn& cancelled,
    const std::function<void(const RigProgress&)>& progress = {});

}  // namespace spg::drivers
