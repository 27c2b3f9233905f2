#include "telemetry_sink.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

namespace spg::server {

void TelemetrySink::operation(domain::OpEvent kind, const std::string& operation_id,
                              const std::string& name, const std::string& peer, std::uint32_t step,
                              std::uint32_t step_count, const std::string& reason) noexcept {
  try {
    telemetry::OperationEvent e;
    switch (kind) {
      case domain::OpEvent::kStarted:
        e.kind = telemetry::EventKind::kStarted;
        break;
      case domain::OpEvent::kProgress:
        e.kind = telemetry::EventKind::kProgress;
        break;
      case domain::OpEvent::kCompleted:
        e.kind = telemetry::EventKind::kCompleted;
        break;
      case domain::OpEvent::kFailed:
        e.kind = telemetry::EventKind::kFailed;
        break;
      case domain::OpEvent::kCancelled:
        e.kind = telemetry::EventKind::kCancelled;
        break;
    }
    e.operation_id = operation_id;
    e.operation_kind = name;
    e.client = peer;
    e.step = step;
    e.step_count = step_count;
    e.reason = reason;
    if (!pub_.publish_event(e)) {
      spdlog::warn("telemetry: event not published: {}", pub_.stats().last_error);
    }
  } catch (const std::exception& ex) {
    spdlog::warn("telemetry: event failed: {}", ex.what());
  } catch (...) {
  }
}

void TelemetrySink::profile(const StiffnessProfile& profile, const std::string& profile_id,
                            const std::string& label) noexcept {
  try {
    if (!pub_.publish_profile(profile, profile_id, label)) {
      spdlog::warn("telemetry: profile {} not published: {}", profile_id, pub_.stats().last_error);
    }
  } catch (const std::exception& ex) {
    spdlog::warn("telemetry: profile failed: {}", ex.what());
  } catch (...) {
  }
}

namespace {

telemetry::LeaseSample lease_sample(const access::LeaseManager* leases) {
  telemetry::LeaseSample l;
  l.enabled = leases != nullptr;
  if (leases == nullptr) {
    return l;
  }
  const access::LeaseStatus st = leases->snapshot();
  l.expired = st.held && st.expired;
  l.held = st.held && !st.expired;
  if (l.held) {
    l.holder = st.holder;
    // As GetState's expire_time: the system clock now plus what remains.
    const auto at = std::chrono::system_clock::now() + st.remaining;
    l.expire_time_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(at.time_since_epoch()).count();
  }
  return l;
}

}  // namespace

telemetry::StateSample state_sample(const domain::Controller& controller,
                                    const access::LeaseManager* leases) noexcept {
  telemetry::StateSample s;
  try {
    s.lease = lease_sample(leases);
    const domain::GripperStatus st = controller.brief_state();
    switch (st.kind) {
      case domain::StateKind::kBusy:
        s.state = st.operation == "Grasp" ? telemetry::GripperStateKind::kGrasping
                                          : telemetry::GripperStateKind::kSensing;
        break;
      case domain::StateKind::kHolding:
        s.state = telemetry::GripperStateKind::kHolding;
        break;
      case domain::StateKind::kFault:
        s.state = telemetry::GripperStateKind::kFault;
        break;
      default:
        s.state = telemetry::GripperStateKind::kIdle;
        break;
    }
    s.operation_id = st.operation_id;
    s.commanded_pressure_kpa = st.commanded_pressure_kpa;
    s.measured_pressure_kpa = st.pressure_kpa;
    const domain::TipMeasurement m = controller.latest_measurement();
    s.left_deflection_mm = m.left_deflection_mm;
    s.left_deflection_valid = m.left_valid;
    s.right_deflection_mm = m.right_deflection_mm;
    s.right_deflection_valid = m.right_valid;
    s.estimated_force_n = m.force_n;
    if (st.kind == domain::StateKind::kFault) {
      s.fault_code = 1;
      s.fault_text = st.last_error;
    }
  } catch (...) {
    s.state = telemetry::GripperStateKind::kFault;
    s.fault_code = 1;
    s.fault_text = "state unavailable";
  }
  return s;
}

}  // namespace spg::server
