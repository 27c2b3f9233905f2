#pragma once
// Opening a Cyclone DDS domain from an XML config file and the QoS of the three topics.
// Shared by the publisher library (server/telemetry) and the spg-telemetry client
// (spg_dds_runtime).
#include <cstddef>
#include <cstdint>
#include <string>

#include "spg/dds/entity.hpp"
#include "spg/dds/security.hpp"

namespace spg::dds {

inline constexpr const char* kStateTopic = "spg_gripper_state";
/// GripperState2 (the state with the control lease), same QoS, beside kStateTopic (issue 12).
inline constexpr const char* kStateV2Topic = "spg_gripper_state_v2";
inline constexpr const char* kProfileTopic = "spg_stiffness_profile";
inline constexpr const char* kEventTopic = "spg_operation_event";
// ROS 2-shaped topics (telemetry.ros2): "rt/" + the ROS topic name, types of proto/dds/ros2.idl.
inline constexpr const char* kRosStateTopic = "rt/spg/gripper_state";
inline constexpr const char* kRosStateV2Topic = "rt/spg/gripper_state_v2";
inline constexpr const char* kRosProfileTopic = "rt/spg/stiffness_profile";
inline constexpr const char* kRosEventTopic = "rt/spg/operation_event";
inline constexpr uint32_t kMaxDomainId = 232;  ///< Cyclone's port mapping limit

/// A domain (if a config file was given) and a participant on it.
struct DdsParticipant {
  DdsEntity domain;       ///< invalid if the process default config is used or already open
  DdsEntity participant;  ///< declared after domain: deleted first
};

/// Reads `config_path` (empty: Cyclone's default, CYCLONEDDS_URI if set), creates the domain
/// and a participant. False with *error set on any failure; never throws.
bool open_participant(uint32_t domain_id, const std::string& config_path, DdsParticipant* out,
                      std::string* error) noexcept;
/// The same with DDS Security when security.any(): the participant authenticates with the
/// keystore and is refused (false, *error) if a file is missing or the plugins reject it.
bool open_participant(uint32_t domain_id, const std::string& config_path,
                      const SecurityFiles& security, DdsParticipant* out,
                      std::string* error) noexcept;

/// QoS of the state topic: best effort, volatile, keep last `depth` (1 for the writer), XCDR1.
/// ROS 2's sensor-data profile (best effort, volatile, keep last 5) matches it.
DdsQos state_qos(int32_t depth);
/// QoS of profiles and events: reliable, transient local, keep last `depth`, XCDR1. A default
/// ROS 2 subscription (reliable, volatile) matches it; a transient-local one also gets history.
DdsQos durable_qos(int32_t depth);

/// "what: <Cyclone's text for rc>".
std::string dds_error(const char* what, dds_return_t rc);

}  // namespace spg::dds
