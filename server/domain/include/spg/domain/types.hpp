#pragma once
// The domain's commands and results: plain structs, units in the names, no protobuf. The gRPC
// layer (server/api) converts wire messages to these and back; absent optional fields mean "the
// configured default".
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "spg/core/planner.hpp"
#include "spg/core/sensing.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/domain/records.hpp"
#include "spg/procedures/grasp_loop.hpp"

namespace spg::domain {

/// One step of a running operation as it happens (the *Stream RPCs, progress.proto).
struct Progress {
  std::string operation_id;
  std::string operation;   ///< "SenseStiffness", "Grasp", "FitSPAModel"
  std::string phase;       ///< sweep phases, "measured", "rig_point" (progress.proto)
  std::uint32_t step = 0;  ///< 1-based; 0 before the first step
  std::uint32_t steps = 0;
  double pressure_kpa = drivers::kNaN;
  double deflection_mm = drivers::kNaN;
  double force_n = drivers::kNaN;
};

/// What a call brings besides its command.
struct CallContext {
  std::function<bool()> cancelled;        ///< client cancel or deadline; empty: never
  std::function<bool()> deadline_passed;  ///< empty: no deadline
  std::string peer;
  /// Sees each step of a motion, on the motion's thread, while it runs; empty: nobody follows.
  /// Must not throw and should return quickly (the motion waits for it).
  std::function<void(const Progress&)> progress;
  bool is_cancelled() const { return cancelled && cancelled(); }
  bool is_past_deadline() const { return deadline_passed && deadline_passed(); }
  void report(const Progress& p) const noexcept {
    if (!progress) return;
    try {
      progress(p);
    } catch (...) {  // a follower's failure is not the motion's
    }
  }
};

// ---- FitSPAModel ----

/// Imposed-deflection x pressure grid for the rig; empty vectors: the study's grid.
struct RigGrid {
  std::vector<double> deflections_mm;
  std::vector<double> pressures_kpa;
};

struct FitCommand {
  /// A calibration table, or the rig.
  std::variant<std::vector<CalibrationPoint>, RigGrid> source;
  std::string name;  ///< empty: "fit <operation id>"
  bool activate = false;
  std::optional<double> outlier_t;
  /// The finger the model is for (activate makes it that finger's active model). A rig fit must
  /// be for the side the rig blocks, or kBoth: FailedPrecondition RIG_SIDE_UNREACHABLE.
  FingerSide side = FingerSide::kBoth;
};

struct FitOutcome {
  StoredModel model;
  std::string operation_id;
};

// ---- SenseStiffness ----

enum class SenseMode { kSteps, kRamp };

struct SenseCommand {
  std::vector<double> pressures_kpa;  ///< empty: 0, 10, ..., 100 kPa
  std::optional<std::uint32_t> settle_consecutive_reads;
  std::optional<double> settle_tolerance_kpa;
  std::optional<std::uint32_t> settle_timeout_ms;
  std::optional<std::uint32_t> frames_per_step;
  bool hold_between_steps = false;
  DeflectionSource deflection_source = DeflectionSource::kSymmetric;
  std::string name;
  /// kSteps: the study's settled steps; kRamp: a continuous ramp from 0 kPa to the largest
  /// pressure (docs/sensing.md, "Continuous-ramp sensing").
  SenseMode mode = SenseMode::kSteps;
  std::optional<double> ramp_rate_kpa_per_s;  ///< kRamp; empty: 10 kPa/s
};

struct SenseOutcome {
  StoredProfile profile;
  std::string operation_id;
};

// ---- Grasp ----

struct ForceTarget {
  double force_n = 0.0;
};
struct DeformationTarget {
  double deformation_mm = 0.0;
};
struct PressureTarget {
  double pressure_kpa = 0.0;
};
using GraspTarget = std::variant<ForceTarget, DeformationTarget, PressureTarget>;

struct GraspCommand {
  GraspTarget target;
  std::string profile_id;  ///< empty: the latest
  bool dry_run = false;
  bool closed_loop = false;
  std::optional<std::uint32_t> max_iterations;
  std::optional<double> tolerance_n;
  std::optional<double> tolerance_mm;
};

using procedures::GraspIteration;
using procedures::GraspOutcome;

struct GraspResult {
  GraspPrediction plan;
  GraspOutcome outcome = GraspOutcome::kPlanned;
  double measured_deformation_mm = drivers::kNaN;
  double measured_force_n = drivers::kNaN;
  double measured_deflection_mm = drivers::kNaN;
  double applied_pressure_kpa = drivers::kNaN;
  std::vector<GraspIteration> iterations;
  std::string profile_id;
  std::string operation_id;
  /// The revision of the profile stored from this closed-loop grasp's measurements (docs/
  /// planning.md, "Online estimate"); empty when none was made.
  std::string revised_profile_id;
};

// ---- Release / Stop ----

struct ReleaseResult {
  double pressure_kpa = drivers::kNaN;  ///< measured after venting
};

struct StopResult {
  std::string interrupted_operation;  ///< empty if none was running
  double pressure_kpa = drivers::kNaN;
};

// ---- State / Info ----

enum class StateKind { kIdle, kBusy, kHolding, kFault };

/// Ground truth of the mock driver (tests and demos).
struct MockTruthView {
  double true_pressure_kpa = 0.0;
  double left_deflection_mm = 0.0, right_deflection_mm = 0.0;
  double left_force_n = 0.0, right_force_n = 0.0;
  double left_deformation_mm = 0.0, right_deformation_mm = 0.0;
  bool left_touching = false, right_touching = false;
  double object_width_mm = drivers::kNaN;
  double left_gap_mm = drivers::kNaN, right_gap_mm = drivers::kNaN;
};

struct GripperStatus {
  std::string gripper_id;
  StateKind kind = StateKind::kIdle;
  std::string operation;
  std::string operation_id;
  double pressure_kpa = drivers::kNaN;
  double commanded_pressure_kpa = 0.0;
  std::string left_active_model_id;  ///< the wire's active_model_id is this one
  std::string right_active_model_id;
  std::string latest_profile_id;
  std::string driver_state;
  std::string last_error;
  std::uint32_t step_index = 0;
  std::uint32_t step_count = 0;
  std::int64_t time_unix_ms = 0;
  std::optional<MockTruthView> mock_truth;
  std::string telemetry_conflict;  ///< set_telemetry_conflict(); "" if none
};

struct DaemonInfo {
  std::string gripper_id;
  std::string daemon_version;
  std::string driver_kind;
  std::string driver_description;
  bool has_rig = false;
  bool has_camera = false;
  bool closed_loop = false;
  double min_pressure_kpa = 0.0;
  double max_pressure_kpa = 0.0;
  double max_deflection_mm = 0.0;
  std::uint32_t closed_loop_max_iterations = 0;
  std::uint32_t max_sweep_steps = 0;
  std::int64_t start_unix_ms = 0;
};

}  // namespace spg::domain
