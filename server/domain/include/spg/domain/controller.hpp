#pragma once
// The gripper's domain service: every RPC's work in the domain's own types (types.hpp), free of
// protobuf and gRPC (server/api adapts to it). Uses the core (model, sensing, planner,
// classification), the procedures through the one actuation owner, the vision pipeline and the
// storage; reports operations and profiles through an EventSink.
//
// Every operation that changes something is logged (storage's operation log, spdlog, the sink).
// A failed operation changes nothing that was stored; a result is never stored after the caller
// cancelled or its deadline passed.
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "spg/domain/camera.hpp"
#include "spg/domain/events.hpp"
#include "spg/domain/measurement.hpp"
#include "spg/domain/settings.hpp"
#include "spg/domain/types.hpp"
#include "spg/drivers/driver.hpp"
#include "spg/procedures/motion.hpp"
#include "spg/procedures/settle.hpp"
#include "spg/storage/storage.hpp"
#include "spg/vision/pipeline.hpp"

namespace spg::procedures {
struct SweepFrame;
}

namespace spg::domain {

enum class RecoveryOutcome { kNotNeeded, kBusy, kRecovered, kFailed };
struct RecoveryResult {
  RecoveryOutcome outcome = RecoveryOutcome::kNotNeeded;
  std::string reason;  ///< kFailed: the driver's reason
  std::string detail;
};

class Controller {
 public:
  /// The driver must be configured and active. sink may be null.
  Controller(Settings settings, storage::Storage& storage, drivers::Driver& driver,
             EventSink* sink);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // Motions and model changes (logged).
  FitOutcome fit_model(const FitCommand& command, const CallContext& ctx);
  SenseOutcome sense(const SenseCommand& command, const CallContext& ctx);
  GraspResult grasp(const GraspCommand& command, const CallContext& ctx);
  ReleaseResult release(const CallContext& ctx);
  StopResult stop(const CallContext& ctx);
  /// Makes the model the active one of `side` (kBoth: of both fingers).
  StoredModel set_active_model(const std::string& id, FingerSide side, const CallContext& ctx);
  std::vector<StoredTemplate> import_templates(const std::vector<StiffnessTemplate>& templates,
                                               bool replace, const CallContext& ctx);
  void delete_model(const std::string& id, const CallContext& ctx);
  void delete_profile(const std::string& id, const CallContext& ctx);
  void delete_template(const std::string& label, const CallContext& ctx);
  /// Calibrates the stereo camera from chessboard views (image files or captured frames), stores
  /// the calibration (and its file under settings.calibration_dir) and makes it the active one of
  /// the vision pipeline. Refusals (TOO_FEW_VIEWS, BOARD_NOT_FOUND, RMS_TOO_HIGH, ...) store
  /// nothing. camera.hpp.
  CalibrateCameraOutcome calibrate_camera(const CalibrateCameraCommand& command,
                                          const CallContext& ctx);

  // Reads (never wait for a motion).
  GripperStatus state() const;
  /// What the telemetry's state sample needs (kind, operation, pressures, steps, driver state,
  /// the driver's fault text): no storage, no mock truth, so no lock the RPC path's storage or
  /// the operation log holds; cheap at 1 kHz. The other fields are left empty.
  GripperStatus brief_state() const;
  DaemonInfo info() const;
  StoredModel get_model(const std::string& id) const;  ///< empty id: the active model
  Page<StoredModel> list_models(const PageRequest& page) const;
  StoredProfile get_profile(const std::string& id) const;  ///< empty id: the latest
  Page<StoredProfile> list_profiles(const PageRequest& page) const;
  StoredTemplate get_template(const std::string& label) const;
  Page<StoredTemplate> list_templates(const PageRequest& page) const;
  Page<OperationRecord> list_operations(const PageRequest& page) const;

  /// The stereo calibration the vision pipeline uses now (nullopt: no camera calibration).
  std::optional<vision::StereoCalibration> active_calibration() const;
  /// The latest tip deflections and force estimate (cleared by a vent); thread-safe.
  TipMeasurement latest_measurement() const noexcept { return measurement_.get(); }
  const procedures::ActuationOwner& actuation() const noexcept { return owner_; }
  /// Vents (shutdown, start-up); never throws.
  void vent_now() noexcept;
  /// A telemetry conflict (duplicate gripper_id on DDS) for GetState; thread-safe.
  void set_telemetry_conflict(const std::string& text);
  /// One recovery attempt of a driver in its error state (or left inactive by a failed attempt):
  /// configure() + activate(), which vent. Not while a motion runs (kBusy); a held grasp the
  /// failure ended is released first. Never throws. The daemon's supervisor calls it.
  RecoveryResult recover_driver() noexcept;

 private:
  struct Op;
  template <typename Body>
  auto logged(const std::string& name, const CallContext& ctx, Body&& body) {
    return logged(name, ctx, false, std::forward<Body>(body));
  }
  /// record_at_end: an operation that stores nothing (oplog.hpp).
  template <typename Body>
  auto logged(const std::string& name, const CallContext& ctx, bool record_at_end, Body&& body);

  /// The profile revised by the online estimate from a closed-loop grasp's iterations, not yet
  /// stored; nullopt when no iteration could be used.
  std::optional<StoredProfile> revise_profile(const StoredProfile& stored, const SpaModel& model,
                                              const std::vector<GraspIteration>& iterations,
                                              const std::string& op_id) const;
  /// The mean of the two fingers' active models (one pressure drives both: the grasp planner
  /// and loop). FailedPrecondition NO_COMMON_PRESSURE when their pressure ranges do not overlap.
  SpaModel fingers_mean_model() const;
  StiffnessProfile run_sensing(const SenseCommand& command, const CallContext& ctx, const Op& op,
                               const GripperModel& model);
  /// Records a sweep frame's deflections and the model force in measurement_.
  void note_frame(const procedures::SweepFrame& frame, const SpaModel& spa) noexcept;
  /// The configured settle rule (sensing.settle_*), used by every motion that waits for pressure.
  procedures::SettleRule configured_settle_rule() const;
  /// The pressure range a motion may command: safety limits within the driver's.
  double min_pressure_kpa() const;
  double max_pressure_kpa() const;
  /// Throws FailedPrecondition RIG_SIDE_UNREACHABLE when the driver's rig does not block `side`
  /// (kBoth: the rig's side serves both, as before per-finger models). Without a rig: nothing.
  void require_rig_reaches(FingerSide side) const;
  std::vector<CalibrationPoint> rig_points(const RigGrid& grid, const CallContext& ctx,
                                           const Op& op);
  std::vector<vision::StereoImages> capture_views(const CameraCaptureViews& capture,
                                                  const CallContext& ctx, const Op& op);
  /// The vision pipeline of the active calibration (null: none); a motion keeps the one it took.
  std::shared_ptr<const vision::StereoPipeline> pipeline() const;
  void set_pipeline(std::shared_ptr<const vision::StereoPipeline> pipeline);
  void set_last_error(const std::string& message);
  /// Throws Cancelled when the caller is gone: nothing may be stored after that.
  static void check_caller(const CallContext& ctx, const char* what);

  Settings settings_;
  storage::Storage& storage_;
  drivers::Driver& driver_;
  procedures::ActuationOwner owner_;
  EventSink* sink_;
  mutable std::mutex pipeline_mutex_;
  std::shared_ptr<const vision::StereoPipeline> pipeline_;  ///< under pipeline_mutex_
  std::chrono::system_clock::time_point start_time_;
  mutable std::mutex error_mutex_;
  std::string last_error_;
  std::string telemetry_conflict_;  // guarded by error_mutex_
  MeasurementSnapshot measurement_;
};

}  // namespace spg::domain
