#include <grpcpp/grpcpp.h>

#include "controller_impl.hpp"
#include "spg/core/classify.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/server/convert.hpp"
#include "validate.hpp"

#ifndef SPG_VERSION
#define SPG_VERSION "0.0.0"
#endif

namespace spg::server {

Controller::Controller(DaemonConfig config, Storage& storage, drivers::Driver& driver,
                       EventSink* sink)
    : config_(std::move(config)),
      storage_(storage),
      driver_(driver),
      owner_(driver),
      sink_(sink),
      start_time_(std::chrono::system_clock::now()) {
  if (auto cal = driver_.calibration()) {
    try {
      pipeline_.emplace(*cal);
    } catch (const std::exception& e) {
      spdlog::error("the driver's stereo calibration is unusable: {}", e.what());
    }
  }
}

Controller::~Controller() = default;

void Controller::vent_now() noexcept {
  try {
    owner_.stop();
  } catch (const std::exception& e) {
    spdlog::error("vent failed: {}", e.what());
  }
  measurement_.clear();
}

v1::StopResponse Controller::stop(const CallContext& ctx) {
  return logged("Stop", ctx, [&](Op&) {
    v1::StopResponse r;
    r.set_interrupted_operation(owner_.stop());
    measurement_.clear();
    const auto p = driver_.read_pressure_kpa();
    r.set_pressure_kpa(p.ok() ? p.value : drivers::kNaN);
    return r;
  });
}

v1::ReleaseResponse Controller::release(const CallContext& ctx) {
  return logged("Release", ctx, [&](Op& op) {
    auto motion = owner_.begin("Release", op.id);
    motion.vent();
    measurement_.clear();
    // Report the pressure once it has fallen: wait for 0 kPa with the normal settle rule.
    drivers::settle_at(driver_, 0.0, configured_settle_rule(),
                       [&] { return ctx.cancelled() || motion.stopped(); });
    v1::ReleaseResponse r;
    const auto p = driver_.read_pressure_kpa();
    r.set_pressure_kpa(p.ok() ? p.value : drivers::kNaN);
    return r;
  });
}

drivers::SettleRule Controller::configured_settle_rule() const {
  drivers::SettleRule rule;
  rule.tolerance_kpa = config_.sensing.settle_tolerance_kpa;
  rule.consecutive_reads = static_cast<int>(config_.sensing.settle_consecutive_reads);
  rule.timeout_s = config_.sensing.settle_timeout_ms / 1000.0;
  return rule;
}

v1::GripperState Controller::state() const {
  const ActuationSnapshot snap = owner_.snapshot();
  v1::GripperState s;
  s.set_gripper_id(config_.gripper_id);
  const auto driver_state = driver_.state();
  if (driver_state == drivers::DriverState::kError)
    s.set_kind(v1::GRIPPER_STATE_KIND_FAULT);
  else if (!snap.operation.empty())
    s.set_kind(v1::GRIPPER_STATE_KIND_BUSY);
  else if (snap.holding)
    s.set_kind(v1::GRIPPER_STATE_KIND_HOLDING);
  else
    s.set_kind(v1::GRIPPER_STATE_KIND_IDLE);
  s.set_operation(snap.operation);
  s.set_operation_id(snap.operation_id);
  const auto p = driver_.read_pressure_kpa();
  s.set_pressure_kpa(p.ok() ? p.value : drivers::kNaN);
  s.set_commanded_pressure_kpa(snap.commanded_pressure_kpa);
  try {
    s.set_active_model_id(storage_.active_model().id());
  } catch (const FailedPrecondition&) {
  }
  s.set_latest_profile_id(storage_.latest_profile_id().value_or(""));
  s.set_driver_state(drivers::to_string(driver_state));
  {
    std::lock_guard<std::mutex> lock(error_mutex_);
    s.set_last_error(last_error_);
  }
  if (driver_state == drivers::DriverState::kError)
    s.set_last_error("[" + driver_.error_reason() + "] " + driver_.error_detail());
  if (const auto* mock = dynamic_cast<const drivers::MockDriver*>(&driver_)) {
    const drivers::MockTruth t = mock->truth();
    auto* m = s.mutable_mock_truth();
    m->set_true_pressure_kpa(t.true_pressure_kpa);
    m->set_left_deflection_mm(t.left.deflection_mm);
    m->set_right_deflection_mm(t.right.deflection_mm);
    m->set_left_force_n(t.left.force_n);
    m->set_right_force_n(t.right.force_n);
    m->set_left_deformation_mm(t.left.deformation_mm);
    m->set_right_deformation_mm(t.right.deformation_mm);
    m->set_left_touching(t.left.touching);
    m->set_right_touching(t.right.touching);
    m->set_object_width_mm(t.object_width_mm);
    m->set_left_gap_mm(t.left.gap_mm);
    m->set_right_gap_mm(t.right.gap_mm);
  }
  s.set_step_index(snap.step_index);
  s.set_step_count(snap.step_count);
  set_time(s.mutable_time(), now_unix_ms());
  return s;
}

v1::GetInfoResponse Controller::info() const {
  v1::GetInfoResponse r;
  r.set_gripper_id(config_.gripper_id);
  r.set_daemon_version(SPG_VERSION);
  r.set_api_version("spg.v1");
  r.set_driver_kind(driver_.kind());
  const drivers::Capabilities caps = driver_.capabilities();
  r.set_driver_description(caps.description);
  r.mutable_capabilities()->set_calibration_rig(caps.has_rig);
  r.mutable_capabilities()->set_camera(caps.has_camera && pipeline_.has_value());
  r.mutable_capabilities()->set_pressure_sensor(true);
  r.mutable_capabilities()->set_closed_loop(caps.has_camera && pipeline_.has_value());
  const drivers::PressureLimits lim = driver_.limits();
  auto* l = r.mutable_limits();
  l->set_min_pressure_kpa(std::max(lim.min_kpa, config_.safety.min_pressure_kpa));
  l->set_max_pressure_kpa(std::min(lim.max_kpa, config_.safety.max_pressure_kpa));
  l->set_max_deflection_mm(SpaModel::kMaxDeflectionMm);
  l->set_closed_loop_max_iterations(config_.safety.closed_loop_max_iterations);
  l->set_max_sweep_steps(config_.safety.max_sweep_steps);
  r.set_grpc_version(grpc::Version());
  r.set_protobuf_version(google::protobuf::internal::VersionString(GOOGLE_PROTOBUF_VERSION));
  using namespace std::chrono;
  set_time(r.mutable_start_time(),
           duration_cast<milliseconds>(start_time_.time_since_epoch()).count());
  return r;
}

v1::ImportTemplateResponse Controller::import_templates(const v1::ImportTemplateRequest& request,
                                                        const CallContext& ctx) {
  return logged("ImportTemplate", ctx, [&](Op&) {
    if (request.table_csv().empty())
      throw InvalidField("table_csv", "EMPTY_TABLE", "table_csv is empty");
    const auto parsed = with_field("table_csv", [&] { return parse_compression_csv(request.table_csv()); });
    std::vector<v1::StiffnessTemplate> templates;
    for (const auto& t : parsed) {
      auto p = to_proto(t);
      p.set_source("import");
      templates.push_back(std::move(p));
    }
    v1::ImportTemplateResponse r;
    for (auto& t : storage_.put_templates(std::move(templates), request.replace()))
      *r.add_templates() = std::move(t);
    return r;
  });
}

v1::SpaModel Controller::set_active_model(const std::string& id, const CallContext& ctx) {
  return logged("SetActiveModel", ctx, [&](Op& op) {
    if (id.empty()) throw InvalidField("id", "MISSING_ID", "id is required");
    op.result_id = id;
    return storage_.set_active_model(id);
  });
}

}  // namespace spg::server
