#include "format.hpp"

#include <cstdio>

#include "json.hpp"

namespace spg::telemetry_cli {

const char* state_name(spg_dds_GripperStateKind k) {
  switch (k) {
    case spg_dds_STATE_IDLE:
      return "STATE_IDLE";
    case spg_dds_STATE_SENSING:
      return "STATE_SENSING";
    case spg_dds_STATE_GRASPING:
      return "STATE_GRASPING";
    case spg_dds_STATE_HOLDING:
      return "STATE_HOLDING";
    case spg_dds_STATE_VENTING:
      return "STATE_VENTING";
    case spg_dds_STATE_FAULT:
      return "STATE_FAULT";
  }
  return "UNKNOWN";
}

const char* event_name(spg_dds_OperationEventKind k) {
  switch (k) {
    case spg_dds_EVENT_STARTED:
      return "EVENT_STARTED";
    case spg_dds_EVENT_PROGRESS:
      return "EVENT_PROGRESS";
    case spg_dds_EVENT_COMPLETED:
      return "EVENT_COMPLETED";
    case spg_dds_EVENT_FAILED:
      return "EVENT_FAILED";
    case spg_dds_EVENT_CANCELLED:
      return "EVENT_CANCELLED";
  }
  return "UNKNOWN";
}

namespace {

const char* source_name(spg_dds_DeflectionSource s) {
  return s == spg_dds_SOURCE_PER_SIDE ? "SOURCE_PER_SIDE" : "SOURCE_SYMMETRIC";
}

std::string steps_json(const dds_sequence_spg_dds_ProfileStep& seq) {
  std::string out = "[";
  for (uint32_t i = 0; i < seq._length; ++i) {
    const spg_dds_ProfileStep& s = seq._buffer[i];
    out += i == 0 ? "" : ",";
    out += JsonObject()
               .num("pressure_kpa", s.pressure_kpa)
               .num("deflection_mm", s.deflection_mm)
               .num("symmetric_deflection_mm", s.symmetric_deflection_mm)
               .num("left_deflection_mm", s.left_deflection_mm)
               .num("right_deflection_mm", s.right_deflection_mm)
               .num("deformation_mm", s.deformation_mm)
               .num("force_n", s.force_n)
               .num("force_ci95_n", s.force_ci95_n)
               .num("left_force_n", s.left_force_n)
               .num("right_force_n", s.right_force_n)
               .num("force_mismatch_n", s.force_mismatch_n)
               .num("stiffness_n_per_mm", s.stiffness_n_per_mm)
               .num("smoothed_stiffness_n_per_mm", s.smoothed_stiffness_n_per_mm)
               .num("stiffness_sigma_n_per_mm", s.stiffness_sigma_n_per_mm)
               .boolean("accepted", s.accepted)
               .str("reason", s.reason)
               .done();
  }
  return out + "]";
}

std::string curve_json(const dds_sequence_spg_dds_CurvePoint& seq) {
  std::string out = "[";
  for (uint32_t i = 0; i < seq._length; ++i) {
    const spg_dds_CurvePoint& c = seq._buffer[i];
    out += i == 0 ? "" : ",";
    out += JsonObject()
               .num("pressure_kpa", c.pressure_kpa)
               .num("deformation_mm", c.deformation_mm)
               .num("force_n", c.force_n)
               .num("stiffness_n_per_mm", c.stiffness_n_per_mm)
               .num("stiffness_sigma_n_per_mm", c.stiffness_sigma_n_per_mm)
               .done();
  }
  return out + "]";
}

}  // namespace

namespace {

/// " lease=HOLDER for 8.2 s", " lease=none", " lease=expired"; "" when leases are disabled.
std::string lease_text(const spg_dds_GripperState2& s) {
  if (!s.lease_enabled) {
    return "";
  }
  if (!s.lease_held) {
    return s.lease_expired ? " lease=expired" : " lease=none";
  }
  char buf[320];
  std::snprintf(buf, sizeof buf, " lease=%s for %.1f s", s.lease_holder,
                static_cast<double>(s.lease_expire_time_ns - s.timestamp_ns) / 1e9);
  return buf;
}

}  // namespace

std::string format_state(const spg_dds_GripperState2& s, bool json) {
  if (json) {
    return JsonObject()
        .str("topic", "state")
        .str("gripper_id", s.gripper_id)
        .integer("timestamp_ns", s.timestamp_ns)
        .str("clock", s.clock)
        .uinteger("sequence_number", s.sequence_number)
        .str("state", state_name(s.state))
        .str("operation_id", s.operation_id)
        .num("commanded_pressure_kpa", s.commanded_pressure_kpa)
        .num("measured_pressure_kpa", s.measured_pressure_kpa)
        .num("left_deflection_mm", s.left_deflection_mm)
        .boolean("left_deflection_valid", s.left_deflection_valid)
        .num("right_deflection_mm", s.right_deflection_mm)
        .boolean("right_deflection_valid", s.right_deflection_valid)
        .num("estimated_force_n", s.estimated_force_n)
        .integer("fault_code", s.fault_code)
        .str("fault_text", s.fault_text)
        .boolean("lease_enabled", s.lease_enabled)
        .boolean("lease_held", s.lease_held)
        .str("lease_holder", s.lease_holder)
        .integer("lease_expire_time_ns", s.lease_expire_time_ns)
        .boolean("lease_expired", s.lease_expired)
        .done();
  }
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "state %s #%llu %s op=%s P=%.2f/%.2f kPa defl L=%s%.3f R=%s%.3f mm F=%.3f N "
      "fault=%d%s%s",
      s.gripper_id, static_cast<unsigned long long>(s.sequence_number), state_name(s.state) + 6,
      s.operation_id[0] != '\0' ? s.operation_id : "-", s.commanded_pressure_kpa,
      s.measured_pressure_kpa, s.left_deflection_valid ? "" : "(invalid)", s.left_deflection_mm,
      s.right_deflection_valid ? "" : "(invalid)", s.right_deflection_mm, s.estimated_force_n,
      s.fault_code, s.fault_text[0] != '\0' ? " " : "", s.fault_text);
  return buf + lease_text(s);
}

std::string format_event(const spg_dds_OperationEvent& e, bool json) {
  if (json) {
    return JsonObject()
        .str("topic", "event")
        .str("gripper_id", e.gripper_id)
        .integer("timestamp_ns", e.timestamp_ns)
        .str("clock", e.clock)
        .uinteger("sequence_number", e.sequence_number)
        .str("kind", event_name(e.kind))
        .str("operation_id", e.operation_id)
        .str("operation_kind", e.operation_kind)
        .str("client", e.client)
        .uinteger("step", e.step)
        .uinteger("step_count", e.step_count)
        .str("reason", e.reason)
        .done();
  }
  char buf[640];
  std::snprintf(buf, sizeof buf, "event %s #%llu %s %s %s client=%s step %u/%u%s%s", e.gripper_id,
                static_cast<unsigned long long>(e.sequence_number), event_name(e.kind) + 6,
                e.operation_kind, e.operation_id, e.client, e.step, e.step_count,
                e.reason[0] != '\0' ? " reason=" : "", e.reason);
  return buf;
}

std::string format_profile(const spg_dds_StiffnessProfile& p, bool json) {
  if (json) {
    return JsonObject()
        .str("topic", "profile")
        .str("gripper_id", p.gripper_id)
        .integer("timestamp_ns", p.timestamp_ns)
        .str("clock", p.clock)
        .uinteger("sequence_number", p.sequence_number)
        .str("profile_id", p.profile_id)
        .str("classification", p.classification)
        .num("gap_mm", p.gap_mm)
        .num("left_gap_mm", p.left_gap_mm)
        .num("right_gap_mm", p.right_gap_mm)
        .num("object_width_mm", p.object_width_mm)
        .num("max_force_mismatch_n", p.max_force_mismatch_n)
        .str("source", source_name(p.source))
        .raw("steps", steps_json(p.steps))
        .raw("curve", curve_json(p.curve))
        .done();
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "profile %s #%llu %s class=%s steps=%u curve=%u gap=%.3f mm width=%.3f mm",
                p.gripper_id, static_cast<unsigned long long>(p.sequence_number), p.profile_id,
                p.classification[0] != '\0' ? p.classification : "-", p.steps._length,
                p.curve._length, p.gap_mm, p.object_width_mm);
  return buf;
}

}  // namespace spg::telemetry_cli
