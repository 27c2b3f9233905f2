#pragma once
// The gripper's domain service: every RPC's work, free of gRPC (the service adapts to it). Uses the
// core (model, sensing, planner, classification), the driver through the actuation owner, the
// vision pipeline and the storage; reports operations and profiles through an EventSink.
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "spg/core/sensing.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/drivers/driver.hpp"
#include "spg/drivers/sweep.hpp"
#include "spg/server/actuation.hpp"
#include "spg/server/config.hpp"
#include "spg/server/measurement.hpp"
#include "spg/server/storage.hpp"
#include "spg/v1/gripper.pb.h"
#include "spg/vision/pipeline.hpp"

namespace spg::server {

/// What a call brings besides its request.
struct CallContext {
  std::function<bool()> cancelled = [] { return false; };  ///< client cancel or deadline
  std::function<bool()> deadline_passed = [] { return false; };
  std::string peer;
};

enum class OpEvent { kStarted, kProgress, kCompleted, kFailed, kCancelled };

/// Telemetry seam: the daemon forwards these to the DDS publisher. Must not throw.
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void operation(OpEvent kind, const std::string& operation_id, const std::string& name,
                         const std::string& peer, std::uint32_t step, std::uint32_t step_count,
                         const std::string& reason) noexcept = 0;
  virtual void profile(const StiffnessProfile& profile, const std::string& profile_id,
                       const std::string& label) noexcept = 0;
};

class Controller {
 public:
  /// The driver must be configured and active. sink may be null.
  Controller(DaemonConfig config, Storage& storage, drivers::Driver& driver, EventSink* sink);
  ~Controller();

  v1::FitSPAModelResponse fit_model(const v1::FitSPAModelRequest& request, const CallContext& ctx);
  v1::SenseStiffnessResponse sense(const v1::SenseStiffnessRequest& request,
                                   const CallContext& ctx);
  v1::GraspResponse grasp(const v1::GraspRequest& request, const CallContext& ctx);
  v1::ReleaseResponse release(const CallContext& ctx);
  v1::StopResponse stop(const CallContext& ctx);

  v1::GripperState state() const;
  v1::GetInfoResponse info() const;
  v1::ImportTemplateResponse import_templates(const v1::ImportTemplateRequest& request,
                                              const CallContext& ctx);
  v1::SpaModel set_active_model(const std::string& id, const CallContext& ctx);

  Storage& storage() noexcept { return storage_; }
  const ActuationOwner& actuation() const noexcept { return owner_; }
  /// The latest tip deflections and force estimate (cleared by a vent); thread-safe.
  TipMeasurement latest_measurement() const noexcept { return measurement_.get(); }
  /// Vents (shutdown); never throws.
  void vent_now() noexcept;

 private:
  struct Op;
  template <typename Body>
  auto logged(const std::string& name, const CallContext& ctx, Body&& body);

  StiffnessProfile run_sensing(const v1::SenseStiffnessRequest& request, const CallContext& ctx,
                               ActuationOwner::Motion& motion, const GripperModel& model);
  /// Records a sweep frame's deflections and the model force in measurement_.
  void note_frame(const drivers::SweepFrame& frame, const SpaModel& spa) noexcept;
  /// The configured settle rule (sensing.settle_*), used by every motion that waits for pressure.
  drivers::SettleRule configured_settle_rule() const;
  std::vector<CalibrationPoint> rig_points(const v1::RigGrid& grid, const CallContext& ctx,
                                           const Op& op);

  DaemonConfig config_;
  Storage& storage_;
  drivers::Driver& driver_;
  ActuationOwner owner_;
  EventSink* sink_;
  std::optional<vision::StereoPipeline> pipeline_;
  std::chrono::system_clock::time_point start_time_;
  mutable std::mutex error_mutex_;
  std::string last_error_;
  MeasurementSnapshot measurement_;
};

/// The built-in compression-test templates (the study's four tubes), embedded at build time from
/// deploy/templates/compression_tests.csv.
const std::string& builtin_templates_csv();

}  // namespace spg::server
