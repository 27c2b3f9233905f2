#pragma once
// Native telemetry samples -> their ROS 2-shaped twins (proto/dds/ros2.idl): the same values, the
// enums as the messages' integer constants, timestamp_ns as a builtin_interfaces Time.
#include <vector>

#include "ros2.h"
#include "telemetry.h"

namespace spg::telemetry {

void to_ros(const spg_dds_GripperState& in, spg_msgs_msg_dds__GripperState_* out) noexcept;
void to_ros(const spg_dds_GripperState2& in, spg_msgs_msg_dds__GripperState2_* out) noexcept;
void to_ros(const spg_dds_OperationEvent& in, spg_msgs_msg_dds__OperationEvent_* out) noexcept;

/// The ROS profile's sequences point into these, which must outlive the converted sample.
struct RosProfileBuffers {
  std::vector<spg_msgs_msg_dds__ProfileStep_> steps;
  std::vector<spg_msgs_msg_dds__CurvePoint_> curve;
};
void to_ros(const spg_dds_StiffnessProfile& in, RosProfileBuffers* buffers,
            spg_msgs_msg_dds__StiffnessProfile_* out);

/// ns since the epoch -> ROS Time (sec rounded down, nanosec in [0, 1e9)).
builtin_interfaces_msg_dds__Time_ to_ros_time(int64_t ns) noexcept;

}  // namespace spg::telemetry
