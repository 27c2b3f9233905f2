#include "fastdds_json.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace spg::interop {

namespace {

namespace RosState = spg_msgs::msg::dds_::GripperState_Constants;
namespace RosEvent = spg_msgs::msg::dds_::OperationEvent_Constants;
namespace RosProfile = spg_msgs::msg::dds_::StiffnessProfile_Constants;

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string number(double v) {
  if (std::isnan(v)) {
    return "\"NaN\"";
  }
  if (std::isinf(v)) {
    return v > 0 ? "\"Infinity\"" : "\"-Infinity\"";
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
  }
  return buf;
}

class Obj {
 public:
  Obj& str(const char* k, const std::string& v) { return put(k, quote(v)); }
  template <size_t N>
  Obj& str(const char* k, const eprosima::fastrtps::fixed_string<N>& v) {
    return put(k, quote(v.to_string()));
  }
  Obj& num(const char* k, double v) { return put(k, number(v)); }
  Obj& i64(const char* k, int64_t v) { return put(k, std::to_string(v)); }
  Obj& u64(const char* k, uint64_t v) { return put(k, std::to_string(v)); }
  Obj& boolean(const char* k, bool v) { return put(k, v ? "true" : "false"); }
  Obj& put(const char* k, const std::string& json) {
    out_ += (out_.size() > 1 ? ",\"" : "\"") + std::string(k) + "\":" + json;
    return *this;
  }
  std::string done() const { return out_ + "}"; }

 private:
  std::string out_ = "{";
};

const char* state_name(spg::dds::GripperStateKind k) {
  switch (k) {
    case spg::dds::STATE_IDLE:
      return "STATE_IDLE";
    case spg::dds::STATE_SENSING:
      return "STATE_SENSING";
    case spg::dds::STATE_GRASPING:
      return "STATE_GRASPING";
    case spg::dds::STATE_HOLDING:
      return "STATE_HOLDING";
    case spg::dds::STATE_VENTING:
      return "STATE_VENTING";
    case spg::dds::STATE_FAULT:
      return "STATE_FAULT";
  }
  return "UNKNOWN";
}

const char* state_name(uint8_t k) {
  switch (k) {
    case RosState::STATE_IDLE:
      return "STATE_IDLE";
    case RosState::STATE_SENSING:
      return "STATE_SENSING";
    case RosState::STATE_GRASPING:
      return "STATE_GRASPING";
    case RosState::STATE_HOLDING:
      return "STATE_HOLDING";
    case RosState::STATE_VENTING:
      return "STATE_VENTING";
    case RosState::STATE_FAULT:
      return "STATE_FAULT";
    default:
      return "UNKNOWN";
  }
}

const char* event_name(spg::dds::OperationEventKind k) {
  switch (k) {
    case spg::dds::EVENT_STARTED:
      return "EVENT_STARTED";
    case spg::dds::EVENT_PROGRESS:
      return "EVENT_PROGRESS";
    case spg::dds::EVENT_COMPLETED:
      return "EVENT_COMPLETED";
    case spg::dds::EVENT_FAILED:
      return "EVENT_FAILED";
    case spg::dds::EVENT_CANCELLED:
      return "EVENT_CANCELLED";
  }
  return "UNKNOWN";
}

const char* event_name(uint8_t k) {
  switch (k) {
    case RosEvent::EVENT_STARTED:
      return "EVENT_STARTED";
    case RosEvent::EVENT_PROGRESS:
      return "EVENT_PROGRESS";
    case RosEvent::EVENT_COMPLETED:
      return "EVENT_COMPLETED";
    case RosEvent::EVENT_FAILED:
      return "EVENT_FAILED";
    case RosEvent::EVENT_CANCELLED:
      return "EVENT_CANCELLED";
    default:
      return "UNKNOWN";
  }
}

const char* source_name(spg::dds::DeflectionSource s) {
  return s == spg::dds::SOURCE_PER_SIDE ? "SOURCE_PER_SIDE" : "SOURCE_SYMMETRIC";
}
const char* source_name(uint8_t s) {
  return s == RosProfile::SOURCE_PER_SIDE    ? "SOURCE_PER_SIDE"
         : s == RosProfile::SOURCE_SYMMETRIC ? "SOURCE_SYMMETRIC"
                                             : "UNKNOWN";
}

// Native types carry timestamp_ns, the ROS ones a builtin_interfaces Time.
template <class M>
auto stamp_ns(const M& m) -> decltype(m.timestamp_ns(), int64_t()) {
  return m.timestamp_ns();
}
template <class M>
auto stamp_ns(const M& m) -> decltype(m.stamp(), int64_t()) {
  return static_cast<int64_t>(m.stamp().sec()) * 1000000000LL + m.stamp().nanosec();
}

// The lease's expiry: ns in the native type, a builtin_interfaces Time in the ROS one.
template <class M>
auto lease_expire_ns(const M& m) -> decltype(m.lease_expire_time_ns(), int64_t()) {
  return m.lease_expire_time_ns();
}
template <class M>
auto lease_expire_ns(const M& m) -> decltype(m.lease_expire_time().sec(), int64_t()) {
  return static_cast<int64_t>(m.lease_expire_time().sec()) * 1000000000LL +
         m.lease_expire_time().nanosec();
}

template <class M>
Obj state_obj(const M& s, const char* topic) {
  return Obj()
      .str("topic", topic)
      .str("gripper_id", s.gripper_id())
      .i64("timestamp_ns", stamp_ns(s))
      .str("clock", s.clock())
      .u64("sequence_number", s.sequence_number())
      .str("state", state_name(s.state()))
      .str("operation_id", s.operation_id())
      .num("commanded_pressure_kpa", s.commanded_pressure_kpa())
      .num("measured_pressure_kpa", s.measured_pressure_kpa())
      .num("left_deflection_mm", s.left_deflection_mm())
      .boolean("left_deflection_valid", s.left_deflection_valid())
      .num("right_deflection_mm", s.right_deflection_mm())
      .boolean("right_deflection_valid", s.right_deflection_valid())
      .num("estimated_force_n", s.estimated_force_n())
      .i64("fault_code", s.fault_code())
      .str("fault_text", s.fault_text());
}

/// GripperState (v1) as "state_v1"; GripperState2 as "state" with the lease, as spg-telemetry.
template <class M>
std::string state_json(const M& s) {
  return state_obj(s, "state_v1").done();
}
template <class M>
std::string state2_json(const M& s) {
  return state_obj(s, "state")
      .boolean("lease_enabled", s.lease_enabled())
      .boolean("lease_held", s.lease_held())
      .str("lease_holder", s.lease_holder())
      .i64("lease_expire_time_ns", lease_expire_ns(s))
      .boolean("lease_expired", s.lease_expired())
      .done();
}

template <class M>
std::string event_json(const M& e) {
  return Obj()
      .str("topic", "event")
      .str("gripper_id", e.gripper_id())
      .i64("timestamp_ns", stamp_ns(e))
      .str("clock", e.clock())
      .u64("sequence_number", e.sequence_number())
      .str("kind", event_name(e.kind()))
      .str("operation_id", e.operation_id())
      .str("operation_kind", e.operation_kind())
      .str("client", e.client())
      .u64("step", e.step())
      .u64("step_count", e.step_count())
      .str("reason", e.reason())
      .done();
}

template <class M>
std::string profile_json(const M& p) {
  std::string steps = "[", curve = "[";
  for (const auto& s : p.steps()) {
    steps += (steps.size() > 1 ? "," : "") +
             Obj()
                 .num("pressure_kpa", s.pressure_kpa())
                 .num("deflection_mm", s.deflection_mm())
                 .num("symmetric_deflection_mm", s.symmetric_deflection_mm())
                 .num("left_deflection_mm", s.left_deflection_mm())
                 .num("right_deflection_mm", s.right_deflection_mm())
                 .num("deformation_mm", s.deformation_mm())
                 .num("force_n", s.force_n())
                 .num("force_ci95_n", s.force_ci95_n())
                 .num("left_force_n", s.left_force_n())
                 .num("right_force_n", s.right_force_n())
                 .num("force_mismatch_n", s.force_mismatch_n())
                 .num("stiffness_n_per_mm", s.stiffness_n_per_mm())
                 .num("smoothed_stiffness_n_per_mm", s.smoothed_stiffness_n_per_mm())
                 .num("stiffness_sigma_n_per_mm", s.stiffness_sigma_n_per_mm())
                 .boolean("accepted", s.accepted())
                 .str("reason", s.reason())
                 .done();
  }
  for (const auto& c : p.curve()) {
    curve += (curve.size() > 1 ? "," : "") +
             Obj()
                 .num("pressure_kpa", c.pressure_kpa())
                 .num("deformation_mm", c.deformation_mm())
                 .num("force_n", c.force_n())
                 .num("stiffness_n_per_mm", c.stiffness_n_per_mm())
                 .num("stiffness_sigma_n_per_mm", c.stiffness_sigma_n_per_mm())
                 .done();
  }
  return Obj()
      .str("topic", "profile")
      .str("gripper_id", p.gripper_id())
      .i64("timestamp_ns", stamp_ns(p))
      .str("clock", p.clock())
      .u64("sequence_number", p.sequence_number())
      .str("profile_id", p.profile_id())
      .str("classification", p.classification())
      .num("gap_mm", p.gap_mm())
      .num("left_gap_mm", p.left_gap_mm())
      .num("right_gap_mm", p.right_gap_mm())
      .num("object_width_mm", p.object_width_mm())
      .num("max_force_mismatch_n", p.max_force_mismatch_n())
      .str("source", source_name(p.source()))
      .put("steps", steps + "]")
      .put("curve", curve + "]")
      .done();
}

}  // namespace

std::string to_json(const spg::dds::GripperState& s) { return state_json(s); }
std::string to_json(const spg::dds::GripperState2& s) { return state2_json(s); }
std::string to_json(const spg::dds::OperationEvent& e) { return event_json(e); }
std::string to_json(const spg::dds::StiffnessProfile& p) { return profile_json(p); }
std::string to_json(const spg_msgs::msg::dds_::GripperState_& s) { return state_json(s); }
std::string to_json(const spg_msgs::msg::dds_::GripperState2_& s) { return state2_json(s); }
std::string to_json(const spg_msgs::msg::dds_::OperationEvent_& e) { return event_json(e); }
std::string to_json(const spg_msgs::msg::dds_::StiffnessProfile_& p) { return profile_json(p); }

}  // namespace spg::interop
