#pragma once
// The grasp loop (docs/planning.md): apply a planned pressure and hold it (open loop, as in the
// study), or correct it from the measured tip deflection until the target force or deformation is
// reached (closed loop). Runs inside a Motion: on success it hands the held grasp over
// (Motion::hold), on every failure the motion vents.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "spg/core/planner.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/procedures/motion.hpp"
#include "spg/procedures/settle.hpp"
#include "spg/vision/pipeline.hpp"

namespace spg::procedures {

enum class GraspOutcome { kPlanned, kApplied, kConverged, kNotConverged, kNoContact };

/// A closed-loop target; absent for an open-loop grasp.
struct LoopTarget {
  TargetKind kind = TargetKind::kForce;
  double value = 0.0;  ///< N or mm
  ClosedLoopOptions options;
  std::uint32_t max_iterations = 10;
};

struct GraspLoopPlan {
  double pressure_kpa = 0.0;  ///< planned (clamped into [min, max] before it is applied)
  double min_pressure_kpa = 0.0;
  double max_pressure_kpa = 100.0;
  std::optional<LoopTarget> closed_loop;
  SettleRule settle;
  int frames = 1;                 ///< frames tried per measurement (the first valid one is used)
  int rest_frames = 4;            ///< frames tried for the 0 kPa rest reference
  double gap_mm = drivers::kNaN;  ///< from the profile; NaN: unknown
  bool per_side = false;          ///< deflection as the mean of the sides (else the symmetric rule)
};

/// Tips as measured at one pressure.
struct TipReading {
  bool valid = false;
  std::string reason;                    ///< why not valid
  double deflection_mm = drivers::kNaN;  ///< the value the loop uses
  double left_mm = drivers::kNaN;
  double right_mm = drivers::kNaN;
  double force_n = drivers::kNaN;  ///< model force (0 without contact, NaN: unknown)
  bool extrapolated = false;       ///< deflection beyond the model's calibrated range
};

struct GraspIteration {
  double applied_pressure_kpa = 0.0;
  double measured_deflection_mm = 0.0;
  double measured_deformation_mm = 0.0;
  double measured_force_n = 0.0;
  double error = 0.0;         ///< target - measured, in the target's unit
  bool extrapolated = false;  ///< the deflection lay beyond the model's calibrated range
};

struct GraspExecution {
  GraspOutcome outcome = GraspOutcome::kApplied;
  double applied_pressure_kpa = drivers::kNaN;
  TipReading last;  ///< the final measurement (invalid without a camera)
  double measured_deformation_mm = drivers::kNaN;
  std::vector<GraspIteration> iterations;  ///< closed loop only
};

/// Applies the plan. `pipeline` may be null (no camera: open loop only, nothing measured);
/// `planner` is needed for the closed loop. `on_reading` sees every measurement (telemetry).
/// Throws FailedPrecondition("NO_CAMERA") for a closed loop without a camera,
/// Unavailable("REST_FRAME_INVALID") when the closed loop has no rest reference, and the
/// settle/driver errors of settle.hpp.
GraspExecution run_grasp(Motion& motion, const GraspLoopPlan& plan, const SpaModel& model,
                         const vision::StereoPipeline* pipeline, const GraspPlanner* planner,
                         const std::function<void(const TipReading&)>& on_reading = {});

}  // namespace spg::procedures
