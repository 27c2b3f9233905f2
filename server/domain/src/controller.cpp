// The domain service's construction, state, info, Stop, Release, and the stored-item operations.
#include "spg/domain/controller.hpp"

#include <algorithm>

#include "oplog.hpp"
#include "spg/domain/validate.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/vision/calibration.hpp"

#ifndef SPG_VERSION
#define SPG_VERSION "0.0.0"
#endif

namespace spg::domain {

Controller::Controller(Settings settings, storage::Storage& storage, drivers::Driver& driver,
                       EventSink* sink)
    : settings_(std::move(settings)),
      storage_(storage),
      driver_(driver),
      owner_(driver),
      sink_(sink),
      start_time_(std::chrono::system_clock::now()) {
  // The active stored calibration (CalibrateCamera) wins over the driver's file.
  try {
    if (auto stored = storage_.active_calibration()) {
      pipeline_ = std::make_shared<const vision::StereoPipeline>(
          vision::calibration_from_string(stored->calibration_yaml));
      spdlog::info("stereo calibration: {} ({}) from the storage", stored->id, stored->name);
    }
  } catch (const std::exception& e) {
    spdlog::error("the stored stereo calibration is unusable: {}", e.what());
  }
  if (auto cal = driver_.calibration(); cal && !pipeline_) {
    try {
      pipeline_ = std::make_shared<const vision::StereoPipeline>(*cal);
    } catch (const std::exception& e) {
      spdlog::error("the driver's stereo calibration is unusable: {}", e.what());
    }
  }
}

std::shared_ptr<const vision::StereoPipeline> Controller::pipeline() const {
  std::lock_guard<std::mutex> lock(pipeline_mutex_);
  return pipeline_;
}

std::optional<vision::StereoCalibration> Controller::active_calibration() const {
  const auto p = pipeline();
  if (!p) return std::nullopt;
  return p->calibration();
}

void Controller::set_pipeline(std::shared_ptr<const vision::StereoPipeline> pipeline) {
  std::lock_guard<std::mutex> lock(pipeline_mutex_);
  pipeline_ = std::move(pipeline);
}

Controller::~Controller() = default;

void Controller::set_last_error(const std::string& message) {
  std::lock_guard<std::mutex> lock(error_mutex_);
  last_error_ = bounded_text(message, kMaxErrorMessageBytes);
}

void Controller::set_telemetry_conflict(const std::string& text) {
  std::lock_guard<std::mutex> lock(error_mutex_);
  telemetry_conflict_ = bounded_text(text, kMaxErrorMessageBytes);
}

void Controller::check_caller(const CallContext& ctx, const char* what) {
  if (ctx.is_cancelled())
    throw Cancelled("CANCELLED", std::string("the caller is gone: ") + what + " not stored");
}

void Controller::vent_now() noexcept {
  try {
    owner_.stop();
  } catch (const std::exception& e) {
    spdlog::error("vent failed: {}", e.what());
  }
  measurement_.clear();
}

double Controller::min_pressure_kpa() const {
  return std::max(settings_.safety.min_pressure_kpa, driver_.limits().min_kpa);
}

double Controller::max_pressure_kpa() const {
  return std::min(settings_.safety.max_pressure_kpa, driver_.limits().max_kpa);
}

StopResult Controller::stop(const CallContext& ctx) {
  return logged("Stop", ctx, [&](Op&) {
    StopResult r;
    r.interrupted_operation = owner_.stop();
    measurement_.clear();
    const auto p = driver_.read_pressure_kpa();
    r.pressure_kpa = p.ok() ? p.value : drivers::kNaN;
    return r;
  });
}

ReleaseResult Controller::release(const CallContext& ctx) {
  return logged("Release", ctx, [&](Op& op) {
    return owner_.perform("Release", op.id, ctx.cancelled, [&](procedures::Motion& motion) {
      motion.vent();
      measurement_.clear();
      // Report the pressure once it has fallen: wait for 0 kPa with the normal settle rule.
      procedures::wait_steady(motion, 0.0, configured_settle_rule());
      ReleaseResult r;
      const auto p = driver_.read_pressure_kpa();
      r.pressure_kpa = p.ok() ? p.value : drivers::kNaN;
      return r;
    });
  });
}

procedures::SettleRule Controller::configured_settle_rule() const {
  procedures::SettleRule rule;
  rule.tolerance_kpa = settings_.sensing.settle_tolerance_kpa;
  rule.consecutive_reads = static_cast<int>(settings_.sensing.settle_consecutive_reads);
  rule.timeout_s = settings_.sensing.settle_timeout_ms / 1000.0;
  return rule;
}

namespace {

MockTruthView mock_truth_of(const drivers::MockDriver& mock) {
  const drivers::MockTruth t = mock.truth();
  MockTruthView m;
  m.true_pressure_kpa = t.true_pressure_kpa;
  m.left_deflection_mm = t.left.deflection_mm;
  m.right_deflection_mm = t.right.deflection_mm;
  m.left_force_n = t.left.force_n;
  m.right_force_n = t.right.force_n;
  m.left_deformation_mm = t.left.deformation_mm;
  m.right_deformation_mm = t.right.deformation_mm;
  m.left_touching = t.left.touching;
  m.right_touching = t.right.touching;
  m.object_width_mm = t.object_width_mm;
  m.left_gap_mm = t.left.gap_mm;
  m.right_gap_mm = t.right.gap_mm;
  return m;
}

}  // namespace

GripperStatus Controller::brief_state() const {
  const procedures::ActuationSnapshot snap = owner_.snapshot();
  GripperStatus s;
  const auto driver_state = driver_.state();
  if (driver_state == drivers::DriverState::kError)
    s.kind = StateKind::kFault;
  else if (!snap.operation.empty())
    s.kind = StateKind::kBusy;
  else if (snap.holding)
    s.kind = StateKind::kHolding;
  else
    s.kind = StateKind::kIdle;
  s.operation = snap.operation;
  s.operation_id = snap.operation_id;
  const auto p = driver_.read_pressure_kpa();
  s.pressure_kpa = p.ok() ? p.value : drivers::kNaN;
  s.commanded_pressure_kpa = snap.commanded_pressure_kpa;
  s.driver_state = drivers::to_string(driver_state);
  if (driver_state == drivers::DriverState::kError)
    s.last_error = bounded_text("[" + driver_.error_reason() + "] " + driver_.error_detail(),
                                kMaxErrorMessageBytes);
  s.step_index = snap.step_index;
  s.step_count = snap.step_count;
  return s;
}

GripperStatus Controller::state() const {
  GripperStatus s = brief_state();
  s.gripper_id = settings_.gripper_id;
  s.left_active_model_id = storage_.active_model_id(FingerSide::kLeft).value_or("");
  s.right_active_model_id = storage_.active_model_id(FingerSide::kRight).value_or("");
  s.latest_profile_id = storage_.latest_profile_id().value_or("");
  {
    std::lock_guard<std::mutex> lock(error_mutex_);
    if (s.kind != StateKind::kFault) s.last_error = last_error_;
    s.telemetry_conflict = telemetry_conflict_;
  }
  if (const auto* mock = dynamic_cast<const drivers::MockDriver*>(&driver_))
    s.mock_truth = mock_truth_of(*mock);
  s.time_unix_ms = storage::now_unix_ms();
  return s;
}

DaemonInfo Controller::info() const {
  DaemonInfo r;
  r.gripper_id = settings_.gripper_id;
  r.daemon_version = SPG_VERSION;
  r.driver_kind = driver_.kind();
  const drivers::Capabilities caps = driver_.capabilities();
  r.driver_description = caps.description;
  r.has_rig = caps.has_rig;
  r.has_camera = caps.has_camera && pipeline() != nullptr;
  r.closed_loop = r.has_camera;
  r.min_pressure_kpa = min_pressure_kpa();
  r.max_pressure_kpa = max_pressure_kpa();
  r.max_deflection_mm = SpaModel::kMaxDeflectionMm;
  r.closed_loop_max_iterations = settings_.safety.closed_loop_max_iterations;
  r.max_sweep_steps = settings_.safety.max_sweep_steps;
  using namespace std::chrono;
  r.start_unix_ms = duration_cast<milliseconds>(start_time_.time_since_epoch()).count();
  return r;
}

std::vector<StoredTemplate> Controller::import_templates(
    const std::vector<StiffnessTemplate>& templates, bool replace, const CallContext& ctx) {
  return logged("ImportTemplate", ctx, [&](Op&) {
    std::vector<StoredTemplate> stored;
    stored.reserve(templates.size());
    for (const auto& t : templates) stored.push_back({t, "import", 0});
    check_caller(ctx, "templates");
    return storage_.put_templates(std::move(stored), replace);
  });
}

StoredModel Controller::set_active_model(const std::string& id, FingerSide side,
                                         const CallContext& ctx) {
  return logged("SetActiveModel", ctx, [&](Op& op) {
    if (id.empty()) throw InvalidField("id", "MISSING_ID", "id is required");
    op.result_id = id;
    return storage_.set_active_model(id, side);
  });
}

void Controller::delete_model(const std::string& id, const CallContext& ctx) {
  logged("DeleteModel", ctx, [&](Op& op) {
    if (id.empty()) throw InvalidField("id", "MISSING_ID", "id is required");
    op.result_id = id;
    storage_.delete_model(id);
    return 0;
  });
}

void Controller::delete_profile(const std::string& id, const CallContext& ctx) {
  logged("DeleteProfile", ctx, [&](Op& op) {
    if (id.empty()) throw InvalidField("id", "MISSING_ID", "id is required");
    op.result_id = id;
    storage_.delete_profile(id);
    return 0;
  });
}

void Controller::delete_template(const std::string& label, const CallContext& ctx) {
  logged("DeleteTemplate", ctx, [&](Op& op) {
    if (label.empty()) throw InvalidField("label", "MISSING_LABEL", "label is required");
    op.result_id = label;
    storage_.delete_template(label);
    return 0;
  });
}

StoredModel Controller::get_model(const std::string& id) const {
  return id.empty() ? storage_.active_model() : storage_.get_model(id);
}

Page<StoredModel> Controller::list_models(const PageRequest& page) const {
  return storage_.list_models(page);
}

StoredProfile Controller::get_profile(const std::string& id) const {
  return id.empty() ? storage_.latest_profile() : storage_.get_profile(id);
}

Page<StoredProfile> Controller::list_profiles(const PageRequest& page) const {
  return storage_.list_profiles(page);
}

StoredTemplate Controller::get_template(const std::string& label) const {
  return storage_.get_template(label);
}

Page<StoredTemplate> Controller::list_templates(const PageRequest& page) const {
  return storage_.list_templates(page);
}

Page<OperationRecord> Controller::list_operations(const PageRequest& page) const {
  return storage_.list_operations(page);
}

}  // namespace spg::domain
