#pragma once
// DDS telemetry of spgd (issue 6): gripper state at a fixed rate (also with the control lease on
// the v2 state topics, issue 12), stiffness profiles and operation
// events on Eclipse Cyclone DDS, keyed by gripper id (types: proto/dds/telemetry.idl), and
// optionally the same samples as ROS 2 messages (proto/dds/ros2.idl, docs/ros2.md).
// No DDS type appears here; nothing in this API throws. Failures are return values and Stats.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "spg/core/sensing.hpp"

namespace spg::telemetry {

/// What the gripper is doing (IDL GripperStateKind).
enum class GripperStateKind { kIdle, kSensing, kGrasping, kHolding, kVenting, kFault };

/// The control lease as GetState reports it (IDL GripperState2's lease_* fields).
struct LeaseSample {
  bool enabled = false;        ///< leases are configured
  bool held = false;           ///< a live lease exists
  std::string holder;          ///< its identity; empty when none is live
  int64_t expire_time_ns = 0;  ///< CLOCK_REALTIME when it expires unless retained; 0: none
  bool expired = false;        ///< the last lease was not retained in time
};

/// One state sample, as the daemon's state source returns it.
struct StateSample {
  /// When the state was sampled, in `clock`. 0: the publisher stamps it at publish time
  /// with CLOCK_REALTIME and sets clock to "realtime".
  int64_t timestamp_ns = 0;
  std::string clock = "realtime";  ///< "realtime" (CLOCK_REALTIME) or "monotonic" (same host only)
  uint64_t sequence = 0;           ///< ignored on input: the publisher assigns 1, 2, 3, ...
  GripperStateKind state = GripperStateKind::kIdle;
  std::string operation_id;  ///< empty when no operation runs
  double commanded_pressure_kpa = 0.0;
  double measured_pressure_kpa = 0.0;
  double left_deflection_mm = 0.0;
  bool left_deflection_valid = false;
  double right_deflection_mm = 0.0;
  bool right_deflection_valid = false;
  double estimated_force_n = std::numeric_limits<double>::quiet_NaN();
  int32_t fault_code = 0;  ///< 0: no fault
  std::string fault_text;
  LeaseSample lease;  ///< published on the v2 state topics only (spg_gripper_state_v2)
};

/// Lifecycle of an operation (IDL OperationEventKind).
enum class EventKind { kStarted, kProgress, kCompleted, kFailed, kCancelled };

struct OperationEvent {
  EventKind kind = EventKind::kStarted;
  std::string operation_id;
  std::string operation_kind;  ///< "SenseStiffness", "Grasp", "Release", ...
  std::string client;          ///< who asked (gRPC peer or client id)
  uint32_t step = 0;           ///< progress: step k of n; 0 of 0 when not applicable
  uint32_t step_count = 0;
  std::string reason;        ///< failed/cancelled: the stable reason and/or text
  int64_t timestamp_ns = 0;  ///< 0: stamped at publish time (CLOCK_REALTIME)
};

/// DDS Security keystore files (docs/security-dds.md); all empty: unsecured telemetry.
struct SecurityFiles {
  std::string identity_ca, identity_certificate, private_key;
  std::string permissions_ca, governance, permissions;
};

/// A foreign writer of our gripper id was seen on the state topic (duplicate.hpp).
struct DuplicateReport {
  std::string writer;  ///< its GUID (hex)
  uint64_t foreign_sequence = 0;
  uint64_t own_sequence = 0;
  bool yielded = false;  ///< we are the duplicate: this publisher stopped publishing
};

struct TelemetryConfig {
  bool enabled = true;                 ///< false: create() returns an inert publisher
  uint32_t domain_id = 0;              ///< DDS domain (0..232)
  std::string cyclonedds_config_path;  ///< Cyclone DDS XML file; empty: Cyclone's default
                                       ///< (CYCLONEDDS_URI if set)
  double state_rate_hz = 100;          ///< state publishing rate, (0, 10000]
  std::string gripper_id;              ///< the key of every sample; non-empty, <= 64 chars
  size_t event_history = 32;           ///< events kept for late joiners (transient local)
  /// Also publish the ROS 2-shaped topics (rt/spg/gripper_state, rt/spg/gripper_state_v2,
  /// rt/spg/operation_event, rt/spg/stiffness_profile; types spg_msgs::msg::dds_::*_ of
  /// proto/dds/ros2.idl, keyless).
  bool ros2 = false;
  SecurityFiles security;  ///< any path set: a secure participant (all six required)
  /// Called on the state thread when a foreign writer of our key is first seen and when the
  /// verdict changes to yield; must be quick and must not call stop(). May be empty.
  std::function<void(const DuplicateReport&)> on_duplicate;
};

/// Counters since create(). Matched counts are the subscribers currently discovered.
struct Stats {
  bool enabled = false;
  bool running = false;  ///< state thread active
  /// State samples taken and numbered (one a period). Each goes to the state topics (v1, v2,
  /// ROS 2) that have a matched reader; a topic without one is not written (issue 15).
  uint64_t states_published = 0;
  uint64_t events_published = 0;
  uint64_t profiles_published = 0;
  uint64_t publish_errors = 0;       ///< failed DDS writes (all topics)
  uint64_t state_source_errors = 0;  ///< state source threw; that period was skipped
  uint64_t missed_periods = 0;       ///< periods skipped because the thread ran late
  uint32_t state_subscribers = 0;
  uint32_t state_v2_subscribers = 0;  ///< spg_gripper_state_v2 (GripperState2, with the lease)
  uint32_t event_subscribers = 0;
  uint32_t profile_subscribers = 0;
  uint32_t ros2_state_subscribers = 0;  ///< the ROS 2-shaped topics' (0 unless config.ros2)
  uint32_t ros2_state_v2_subscribers = 0;
  uint32_t ros2_event_subscribers = 0;
  uint32_t ros2_profile_subscribers = 0;
  std::string last_error;            ///< empty if none
  bool secure = false;               ///< the participant uses DDS Security
  bool duplicate_detection = false;  ///< the reader of our own state topic exists
  /// Duplicate gripper id: foreign state samples with our key, and whether we yielded (then no
  /// state, event or profile is published any more).
  uint64_t foreign_state_samples = 0;
  bool duplicate_yielded = false;
  std::string duplicate_writer;  ///< GUID of the last foreign writer of our key ("" if none)
};

class Publisher {
 public:
  /// Creates the DDS domain (from the XML config file), participant, topics and writers.
  /// Returns nullptr and sets *error (if error is not null) on a bad config, a bad file, an
  /// unavailable domain or invalid settings; never throws. `state_source` is called on the
  /// publisher's thread at state_rate_hz once start() ran; it must be thread-safe and quick.
  static std::unique_ptr<Publisher> create(const TelemetryConfig& config,
                                           std::function<StateSample()> state_source,
                                           std::string* error);
  ~Publisher();  ///< stops and deletes every DDS entity it created
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Starts the state thread (idempotent). Paced with sleep_until on the steady clock.
  void start();
  /// Stops the state thread and joins it (idempotent, prompt).
  void stop();

  /// Reliable, transient local. Thread-safe. False (and Stats::last_error) on a failed write.
  /// A disabled publisher does nothing and returns true (the same for publish_profile).
  bool publish_event(const OperationEvent& event);
  /// Publishes a profile when a sweep completes: reliable, transient local, latest per gripper.
  /// False if the write failed or the profile exceeds the IDL bounds (128 steps, 256 points).
  bool publish_profile(const spg::StiffnessProfile& profile, const std::string& profile_id,
                       const std::string& classification);

  Stats stats() const;

  struct Impl;  ///< DDS entities and the state thread (telemetry.cpp)

 private:
  explicit Publisher(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Names used on the wire (IDL enum names without prefix), e.g. "SENSING", "COMPLETED".
const char* to_string(GripperStateKind kind) noexcept;
const char* to_string(EventKind kind) noexcept;

}  // namespace spg::telemetry
