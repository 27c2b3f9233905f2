#pragma once
// JSON lines of the Fast DDS test subscriber, in spg-telemetry --json's exact form (field order,
// enumerator names, numbers as proto3 JSON: "NaN", shortest round-trip digits), so that a line
// received through Fast DDS equals the line Cyclone's spg-telemetry printed for the same sample.
// The ROS 2-shaped samples are printed in the native shape: stamp -> timestamp_ns, the integer
// constants -> the enumerator names (through the generated ROS constants).
#include <string>

#include "ros2.h"
#include "telemetry.h"

namespace spg::interop {

/// GripperState prints as topic "state_v1"; GripperState2 as "state" (spg-telemetry's state line).
std::string to_json(const spg::dds::GripperState& s);
std::string to_json(const spg::dds::GripperState2& s);
std::string to_json(const spg::dds::OperationEvent& e);
std::string to_json(const spg::dds::StiffnessProfile& p);
std::string to_json(const spg_msgs::msg::dds_::GripperState_& s);
std::string to_json(const spg_msgs::msg::dds_::GripperState2_& s);
std::string to_json(const spg_msgs::msg::dds_::OperationEvent_& e);
std::string to_json(const spg_msgs::msg::dds_::StiffnessProfile_& p);

}  // namespace spg::interop
