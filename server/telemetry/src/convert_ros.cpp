#include "convert_ros.hpp"

#include <cstring>

#include "convert.hpp"

namespace spg::telemetry {

namespace {

// The IDL enums' ordinals are the ROS messages' constants: a renumbering breaks the build here.
static_assert(spg_dds_STATE_IDLE == spg_msgs_msg_dds__GripperState_Constants_STATE_IDLE &&
              spg_dds_STATE_SENSING == spg_msgs_msg_dds__GripperState_Constants_STATE_SENSING &&
              spg_dds_STATE_GRASPING == spg_msgs_msg_dds__GripperState_Constants_STATE_GRASPING &&
              spg_dds_STATE_HOLDING == spg_msgs_msg_dds__GripperState_Constants_STATE_HOLDING &&
              spg_dds_STATE_VENTING == spg_msgs_msg_dds__GripperState_Constants_STATE_VENTING &&
              spg_dds_STATE_FAULT == spg_msgs_msg_dds__GripperState_Constants_STATE_FAULT);
static_assert(spg_dds_STATE_IDLE == spg_msgs_msg_dds__GripperState2_Constants_STATE_IDLE &&
              spg_dds_STATE_SENSING == spg_msgs_msg_dds__GripperState2_Constants_STATE_SENSING &&
              spg_dds_STATE_GRASPING == spg_msgs_msg_dds__GripperState2_Constants_STATE_GRASPING &&
              spg_dds_STATE_HOLDING == spg_msgs_msg_dds__GripperState2_Constants_STATE_HOLDING &&
              spg_dds_STATE_VENTING == spg_msgs_msg_dds__GripperState2_Constants_STATE_VENTING &&
              spg_dds_STATE_FAULT == spg_msgs_msg_dds__GripperState2_Constants_STATE_FAULT);
static_assert(spg_dds_EVENT_STARTED == spg_msgs_msg_dds__OperationEvent_Constants_EVENT_STARTED &&
              spg_dds_EVENT_PROGRESS == spg_msgs_msg_dds__OperationEvent_Constants_EVENT_PROGRESS &&
              spg_dds_EVENT_COMPLETED ==
                  spg_msgs_msg_dds__OperationEvent_Constants_EVENT_COMPLETED &&
              spg_dds_EVENT_FAILED == spg_msgs_msg_dds__OperationEvent_Constants_EVENT_FAILED &&
              spg_dds_EVENT_CANCELLED ==
                  spg_msgs_msg_dds__OperationEvent_Constants_EVENT_CANCELLED);
static_assert(spg_dds_SOURCE_SYMMETRIC ==
                  spg_msgs_msg_dds__StiffnessProfile_Constants_SOURCE_SYMMETRIC &&
              spg_dds_SOURCE_PER_SIDE ==
                  spg_msgs_msg_dds__StiffnessProfile_Constants_SOURCE_PER_SIDE);

/// Bounded strings of the same bound on both sides.
template <size_t N>
void copy_str(char (&dst)[N], const char (&src)[N]) noexcept {
  std::memcpy(dst, src, N);
  dst[N - 1] = '\0';
}

}  // namespace

builtin_interfaces_msg_dds__Time_ to_ros_time(int64_t ns) noexcept {
  int64_t sec = ns / 1000000000LL;
  int64_t rem = ns % 1000000000LL;
  if (rem < 0) {
    rem += 1000000000LL;
    sec -= 1;
  }
  return {static_cast<int32_t>(sec), static_cast<uint32_t>(rem)};
}

void to_ros(const spg_dds_GripperState& in, spg_msgs_msg_dds__GripperState_* out) noexcept {
  out->stamp = to_ros_time(in.timestamp_ns);
  copy_state_fields(*out, in);
  out->state = static_cast<uint8_t>(in.state);
}

void to_ros(const spg_dds_GripperState2& in, spg_msgs_msg_dds__GripperState2_* out) noexcept {
  out->stamp = to_ros_time(in.timestamp_ns);
  copy_state_fields(*out, in);
  out->state = static_cast<uint8_t>(in.state);
  out->lease_enabled = in.lease_enabled;
  out->lease_held = in.lease_held;
  copy_str(out->lease_holder, in.lease_holder);
  out->lease_expire_time = to_ros_time(in.lease_expire_time_ns);
  out->lease_expired = in.lease_expired;
}

void to_ros(const spg_dds_OperationEvent& in, spg_msgs_msg_dds__OperationEvent_* out) noexcept {
  out->stamp = to_ros_time(in.timestamp_ns);
  copy_str(out->gripper_id, in.gripper_id);
  copy_str(out->clock, in.clock);
  out->sequence_number = in.sequence_number;
  out->kind = static_cast<uint8_t>(in.kind);
  copy_str(out->operation_id, in.operation_id);
  copy_str(out->operation_kind, in.operation_kind);
  copy_str(out->client, in.client);
  out->step = in.step;
  out->step_count = in.step_count;
  copy_str(out->reason, in.reason);
}

void to_ros(const spg_dds_StiffnessProfile& in, RosProfileBuffers* buffers,
            spg_msgs_msg_dds__StiffnessProfile_* out) {
  out->stamp = to_ros_time(in.timestamp_ns);
  copy_str(out->gripper_id, in.gripper_id);
  copy_str(out->clock, in.clock);
  out->sequence_number = in.sequence_number;
  copy_str(out->profile_id, in.profile_id);
  copy_str(out->classification, in.classification);
  out->gap_mm = in.gap_mm;
  out->left_gap_mm = in.left_gap_mm;
  out->right_gap_mm = in.right_gap_mm;
  out->object_width_mm = in.object_width_mm;
  out->max_force_mismatch_n = in.max_force_mismatch_n;
  out->source = static_cast<uint8_t>(in.source);
  buffers->steps.assign(in.steps._length, spg_msgs_msg_dds__ProfileStep_{});
  for (uint32_t i = 0; i < in.steps._length; ++i) {
    const spg_dds_ProfileStep& s = in.steps._buffer[i];
    spg_msgs_msg_dds__ProfileStep_& d = buffers->steps[i];
    copy_step_numbers(d, s);
    copy_str(d.reason, s.reason);
  }
  buffers->curve.assign(in.curve._length, spg_msgs_msg_dds__CurvePoint_{});
  for (uint32_t i = 0; i < in.curve._length; ++i) {
    const spg_dds_CurvePoint& c = in.curve._buffer[i];
    buffers->curve[i] = {c.pressure_kpa, c.deformation_mm, c.force_n, c.stiffness_n_per_mm,
                         c.stiffness_sigma_n_per_mm};
  }
  out->steps._maximum = out->steps._length = in.steps._length;
  out->steps._buffer = buffers->steps.data();
  out->steps._release = false;
  out->curve._maximum = out->curve._length = in.curve._length;
  out->curve._buffer = buffers->curve.data();
  out->curve._release = false;
}

}  // namespace spg::telemetry
