// The DDS publisher of spgd: four writers on one participant (eight with the ROS 2-shaped topics)
// and the state thread. Each state sample goes out twice: GripperState and GripperState2 (the
// same sample with the lease, issue 12), with the same sequence number, each only to a topic
// with a matched reader (issue 15: a best-effort volatile sample nobody reads is dropped by DDS
// anyway; the sample is still taken and numbered every period).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "convert.hpp"
#include "convert_ros.hpp"
#include "duplicate.hpp"
#include "spg/dds/domain.hpp"
#include "spg/telemetry/telemetry.hpp"

namespace spg::telemetry {

using dds::dds_error;
using dds::DdsEntity;
using dds::DdsParticipant;
using dds::DdsQos;
using dds::durable_qos;
using dds::kEventTopic;
using dds::kProfileTopic;
using dds::kRosEventTopic;
using dds::kRosProfileTopic;
using dds::kRosStateTopic;
using dds::kRosStateV2Topic;
using dds::kStateTopic;
using dds::kStateV2Topic;
using dds::open_participant;
using dds::state_qos;

struct Publisher::Impl {
  TelemetryConfig config;
  std::function<StateSample()> source;
  // Matched readers of the state writers, kept by their publication-matched listeners (declared
  // before the entities, so that they outlive them).
  std::atomic<uint32_t> state_readers{0}, state_v2_readers{0};
  std::atomic<uint32_t> ros_state_readers{0}, ros_state_v2_readers{0};
  DdsParticipant dds;  // deleted last (declared first)
  DdsEntity state_topic, event_topic, profile_topic;
  DdsEntity state_writer, event_writer, profile_writer;
  DdsEntity state_v2_topic, state_v2_writer;
  // telemetry.ros2: the same samples on rt/spg/... in the ROS 2 message types (invalid otherwise).
  DdsEntity ros_state_topic, ros_event_topic, ros_profile_topic;
  DdsEntity ros_state_writer, ros_event_writer, ros_profile_writer;
  DdsEntity ros_state_v2_topic, ros_state_v2_writer;

  std::mutex thread_mutex;  // guards stop_requested and thread start/stop
  std::condition_variable wake;
  bool stop_requested = false;
  std::thread thread;

  std::mutex write_mutex;  // orders events and profiles with their sequence numbers
  std::atomic<uint64_t> state_seq{0}, event_seq{0}, profile_seq{0};
  std::atomic<uint64_t> publish_errors{0}, source_errors{0}, missed{0};
  DuplicateGuard guard;
  mutable std::mutex error_mutex;
  std::string last_error;

  void fail(const std::string& what) {
    publish_errors.fetch_add(1);
    const std::lock_guard<std::mutex> lock(error_mutex);
    last_error = what;
  }
  void publish_state_once();
  void check_duplicate();
  void run();
};

namespace {

void on_publication_matched(dds_entity_t /*writer*/, const dds_publication_matched_status_t status,
                            void* arg) {
  static_cast<std::atomic<uint32_t>*>(arg)->store(status.current_count, std::memory_order_relaxed);
}

/// `readers`, if set, follows the writer's matched-reader count (a listener; it must outlive
/// the writer).
bool make_writer(dds_entity_t pp, const dds_topic_descriptor_t* desc, const char* name,
                 const DdsQos& qos, DdsEntity* topic, DdsEntity* writer, std::string* error,
                 std::atomic<uint32_t>* readers = nullptr) {
  const dds_entity_t t = dds_create_topic(pp, desc, name, qos.get(), nullptr);
  if (t < 0) {
    *error = dds_error((std::string("DDS topic ") + name).c_str(), t);
    return false;
  }
  *topic = DdsEntity(t);
  dds_listener_t* listener = nullptr;
  if (readers != nullptr) {
    listener = dds_create_listener(readers);
    dds_lset_publication_matched(listener, on_publication_matched);
  }
  const dds_entity_t w = dds_create_writer(pp, t, qos.get(), listener);
  if (listener != nullptr) {
    dds_delete_listener(listener);  // the writer keeps a copy
  }
  if (w < 0) {
    *error = dds_error((std::string("DDS writer on ") + name).c_str(), w);
    return false;
  }
  *writer = DdsEntity(w);
  return true;
}

std::string validate(const TelemetryConfig& c) {
  if (c.gripper_id.empty() || c.gripper_id.size() > 64) {
    return "telemetry gripper_id must have 1..64 characters";
  }
  if (!(c.state_rate_hz > 0.0 && c.state_rate_hz <= 10000.0)) {
    return "telemetry state_rate_hz must be in (0, 10000]";
  }
  if (c.event_history < 1 || c.event_history > 10000) {
    return "telemetry event_history must be in 1..10000";
  }
  return {};
}

/// Registers the one state instance (this gripper's id) with each valid state writer. A
/// best-effort volatile writer keeps no instance of its own: unregistered, every dds_write made
/// Cyclone's key-to-instance entry anew, dropped it after the write and queued its memory for
/// Cyclone's gc thread, a thread wake-up per sample competing with the subscriber for a CPU
/// (issue 15). Registered, the entry lives as long as the participant. Nothing goes on the wire.
std::string register_state_instances(const std::string& gripper_id, const DdsEntity& v1,
                                     const DdsEntity& v2, const DdsEntity& ros_v1,
                                     const DdsEntity& ros_v2) {
  spg_dds_GripperState out{};
  to_dds(StateSample{}, gripper_id, 0, &out);
  spg_dds_GripperState2 out2{};
  to_dds(out, LeaseSample{}, &out2);
  spg_msgs_msg_dds__GripperState_ ros{};
  to_ros(out, &ros);
  spg_msgs_msg_dds__GripperState2_ ros2{};
  to_ros(out2, &ros2);
  const std::pair<const DdsEntity*, const void*> writers[] = {
      {&v1, &out}, {&v2, &out2}, {&ros_v1, &ros}, {&ros_v2, &ros2}};
  for (const auto& [writer, sample] : writers) {
    dds_instance_handle_t handle = 0;
    const dds_return_t rc =
        writer->valid() ? dds_register_instance(writer->get(), &handle, sample) : DDS_RETCODE_OK;
    if (rc < 0) {
      return dds_error("state instance registration", rc);
    }
  }
  return {};
}

uint32_t matched(const DdsEntity& writer) {
  dds_publication_matched_status_t st{};
  if (!writer.valid() || dds_get_publication_matched_status(writer.get(), &st) < 0) {
    return 0;
  }
  return st.current_count;
}

}  // namespace

void Publisher::Impl::publish_state_once() {
  StateSample sample;
  try {
    sample = source ? source() : StateSample{};
  } catch (...) {
    source_errors.fetch_add(1);
    return;
  }
  // Only to the topics somebody reads; the project's clients read v2, written first.
  const auto wanted = [](const std::atomic<uint32_t>& readers) {
    return readers.load(std::memory_order_relaxed) > 0;
  };
  const bool v1 = wanted(state_readers), v2 = wanted(state_v2_readers);
  const bool ros1 = ros_state_writer.valid() && wanted(ros_state_readers);
  const bool ros2 = ros_state_v2_writer.valid() && wanted(ros_state_v2_readers);
  const auto write = [this](dds_entity_t writer, const void* data, const char* what) {
    const dds_return_t rc = dds_write(writer, data);
    if (rc < 0) {
      fail(dds_error(what, rc));
    }
  };
  spg_dds_GripperState out{};
  to_dds(sample, config.gripper_id, state_seq.fetch_add(1) + 1, &out);
  if (v2 || ros2) {
    spg_dds_GripperState2 out2{};
    to_dds(out, sample.lease, &out2);
    if (v2) {
      write(state_v2_writer.get(), &out2, "state v2 write");
    }
    if (ros2) {
      spg_msgs_msg_dds__GripperState2_ ros{};
      to_ros(out2, &ros);
      write(ros_state_v2_writer.get(), &ros, "ROS 2 state v2 write");
    }
  }
  if (v1) {
    write(state_writer.get(), &out, "state write");
  }
  if (ros1) {
    spg_msgs_msg_dds__GripperState_ ros{};
    to_ros(out, &ros);
    write(ros_state_writer.get(), &ros, "ROS 2 state write");
  }
}

void Publisher::Impl::check_duplicate() {
  const std::optional<DuplicateReport> r = guard.step(state_seq.load());
  if (r && config.on_duplicate) {
    try {
      config.on_duplicate(*r);
    } catch (...) {
    }
  }
}

void Publisher::Impl::run() {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / config.state_rate_hz));
  auto next = Clock::now();
  std::unique_lock<std::mutex> lock(thread_mutex);
  while (!stop_requested) {
    lock.unlock();
    check_duplicate();
    if (!guard.yielded()) {
      publish_state_once();
    }
    lock.lock();
    next += period;
    const auto now = Clock::now();
    if (now >= next + period) {  // late by more than a period: skip the lost ones, keep phase
      const auto behind = (now - next) / period;
      missed.fetch_add(static_cast<uint64_t>(behind));
      next += behind * period;
    }
    wake.wait_until(lock, next, [this] { return stop_requested; });
  }
}

Publisher::Publisher(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Publisher::~Publisher() { stop(); }

std::unique_ptr<Publisher> Publisher::create(const TelemetryConfig& config,
                                             std::function<StateSample()> state_source,
                                             std::string* error) {
  std::string local_error;
  std::string& err = error != nullptr ? *error : local_error;
  try {
    auto impl = std::make_unique<Impl>();
    impl->config = config;
    impl->source = std::move(state_source);
    if (!config.enabled) {
      return std::unique_ptr<Publisher>(new Publisher(std::move(impl)));
    }
    err = validate(config);
    if (!err.empty()) {
      return nullptr;
    }
    const SecurityFiles& sec = config.security;
    const dds::SecurityFiles dsec{sec.identity_ca,    sec.identity_certificate, sec.private_key,
                                  sec.permissions_ca, sec.governance,           sec.permissions};
    if (!open_participant(config.domain_id, config.cyclonedds_config_path, dsec, &impl->dds,
                          &err)) {
      return nullptr;
    }
    const dds_entity_t pp = impl->dds.participant.get();
    const auto depth = static_cast<int32_t>(config.event_history);
    if (!make_writer(pp, &spg_dds_GripperState_desc, kStateTopic, state_qos(1), &impl->state_topic,
                     &impl->state_writer, &err, &impl->state_readers) ||
        !make_writer(pp, &spg_dds_GripperState2_desc, kStateV2Topic, state_qos(1),
                     &impl->state_v2_topic, &impl->state_v2_writer, &err,
                     &impl->state_v2_readers) ||
        !make_writer(pp, &spg_dds_OperationEvent_desc, kEventTopic, durable_qos(depth),
                     &impl->event_topic, &impl->event_writer, &err) ||
        !make_writer(pp, &spg_dds_StiffnessProfile_desc, kProfileTopic, durable_qos(1),
                     &impl->profile_topic, &impl->profile_writer, &err)) {
      return nullptr;
    }
    if (config.ros2 &&
        (!make_writer(pp, &spg_msgs_msg_dds__GripperState__desc, kRosStateTopic, state_qos(1),
                      &impl->ros_state_topic, &impl->ros_state_writer, &err,
                      &impl->ros_state_readers) ||
         !make_writer(pp, &spg_msgs_msg_dds__GripperState2__desc, kRosStateV2Topic, state_qos(1),
                      &impl->ros_state_v2_topic, &impl->ros_state_v2_writer, &err,
                      &impl->ros_state_v2_readers) ||
         !make_writer(pp, &spg_msgs_msg_dds__OperationEvent__desc, kRosEventTopic,
                      durable_qos(depth), &impl->ros_event_topic, &impl->ros_event_writer, &err) ||
         !make_writer(pp, &spg_msgs_msg_dds__StiffnessProfile__desc, kRosProfileTopic,
                      durable_qos(1), &impl->ros_profile_topic, &impl->ros_profile_writer, &err))) {
      return nullptr;
    }
    // Not fatal: without it each state write only costs more (see the function).
    const std::string reg_error =
        register_state_instances(config.gripper_id, impl->state_writer, impl->state_v2_writer,
                                 impl->ros_state_writer, impl->ros_state_v2_writer);
    if (!reg_error.empty()) {
      impl->last_error = reg_error;
    }
    // Samples started within a second of each other are a tie, decided by writer GUID.
    const auto margin = static_cast<uint64_t>(config.state_rate_hz) + 1;
    // Not fatal (e.g. permissions without subscribe on the state topic): reported in Stats.
    std::string guard_error;
    if (!impl->guard.create(pp, impl->state_topic.get(), impl->state_writer.get(),
                            config.gripper_id, margin, &guard_error)) {
      impl->last_error = "duplicate gripper_id detection off: " + guard_error;
    }
    err.clear();
    return std::unique_ptr<Publisher>(new Publisher(std::move(impl)));
  } catch (const std::exception& e) {
    err = std::string("telemetry: ") + e.what();
    return nullptr;
  }
}

void Publisher::start() {
  if (!impl_->config.enabled) {
    return;
  }
  const std::lock_guard<std::mutex> lock(impl_->thread_mutex);
  if (impl_->thread.joinable()) {
    return;
  }
  impl_->stop_requested = false;
  try {
    impl_->thread = std::thread([this] { impl_->run(); });
  } catch (const std::system_error& e) {
    const std::lock_guard<std::mutex> elock(impl_->error_mutex);
    impl_->last_error = std::string("telemetry thread: ") + e.what();
  }
}

void Publisher::stop() {
  std::thread t;
  {
    const std::lock_guard<std::mutex> lock(impl_->thread_mutex);
    impl_->stop_requested = true;
    t = std::move(impl_->thread);
  }
  impl_->wake.notify_all();
  if (t.joinable()) {
    t.join();
  }
}

bool Publisher::publish_event(const OperationEvent& event) {
  if (!impl_->config.enabled) {
    return true;
  }
  if (impl_->guard.yielded()) {
    impl_->fail("event not published: another writer publishes as gripper '" +
                impl_->config.gripper_id + "' (duplicate gripper_id)");
    return false;
  }
  spg_dds_OperationEvent out{};
  const std::lock_guard<std::mutex> lock(impl_->write_mutex);
  to_dds(event, impl_->config.gripper_id, impl_->event_seq.fetch_add(1) + 1, &out);
  const dds_return_t rc = dds_write(impl_->event_writer.get(), &out);
  if (rc < 0) {
    impl_->fail(dds_error("event write", rc));
    return false;
  }
  if (impl_->ros_event_writer.valid()) {
    spg_msgs_msg_dds__OperationEvent_ ros{};
    to_ros(out, &ros);
    const dds_return_t rrc = dds_write(impl_->ros_event_writer.get(), &ros);
    if (rrc < 0) {
      impl_->fail(dds_error("ROS 2 event write", rrc));
      return false;
    }
  }
  return true;
}

bool Publisher::publish_profile(const spg::StiffnessProfile& profile, const std::string& profile_id,
                                const std::string& classification) {
  if (!impl_->config.enabled) {
    return true;
  }
  if (impl_->guard.yielded()) {
    impl_->fail("profile not published: another writer publishes as gripper '" +
                impl_->config.gripper_id + "' (duplicate gripper_id)");
    return false;
  }
  try {
    ProfileBuffers buffers;
    spg_dds_StiffnessProfile out{};
    const std::lock_guard<std::mutex> lock(impl_->write_mutex);
    if (!to_dds(profile, profile_id, classification, impl_->config.gripper_id,
                impl_->profile_seq.load() + 1, &buffers, &out)) {
      impl_->fail("profile exceeds the IDL bounds (128 steps, 256 curve points)");
      return false;
    }
    impl_->profile_seq.fetch_add(1);
    const dds_return_t rc = dds_write(impl_->profile_writer.get(), &out);
    if (rc < 0) {
      impl_->fail(dds_error("profile write", rc));
      return false;
    }
    if (impl_->ros_profile_writer.valid()) {
      RosProfileBuffers ros_buffers;
      spg_msgs_msg_dds__StiffnessProfile_ ros{};
      to_ros(out, &ros_buffers, &ros);
      const dds_return_t rrc = dds_write(impl_->ros_profile_writer.get(), &ros);
      if (rrc < 0) {
        impl_->fail(dds_error("ROS 2 profile write", rrc));
        return false;
      }
    }
    return true;
  } catch (const std::exception& e) {
    impl_->fail(std::string("profile: ") + e.what());
    return false;
  }
}

Stats Publisher::stats() const {
  Stats s;
  s.enabled = impl_->config.enabled;
  {
    const std::lock_guard<std::mutex> lock(impl_->thread_mutex);
    s.running = impl_->thread.joinable();
  }
  s.states_published = impl_->state_seq.load();
  s.events_published = impl_->event_seq.load();
  s.profiles_published = impl_->profile_seq.load();
  s.publish_errors = impl_->publish_errors.load();
  s.state_source_errors = impl_->source_errors.load();
  s.missed_periods = impl_->missed.load();
  s.state_subscribers = matched(impl_->state_writer);
  s.state_v2_subscribers = matched(impl_->state_v2_writer);
  s.event_subscribers = matched(impl_->event_writer);
  s.profile_subscribers = matched(impl_->profile_writer);
  s.ros2_state_subscribers = matched(impl_->ros_state_writer);
  s.ros2_state_v2_subscribers = matched(impl_->ros_state_v2_writer);
  s.ros2_event_subscribers = matched(impl_->ros_event_writer);
  s.ros2_profile_subscribers = matched(impl_->ros_profile_writer);
  s.secure = impl_->dds.participant.valid() && !impl_->config.security.identity_ca.empty();
  s.foreign_state_samples = impl_->guard.foreign_samples();
  s.duplicate_yielded = impl_->guard.yielded();
  s.duplicate_detection = impl_->guard.active();
  s.duplicate_writer = impl_->guard.writer();
  const std::lock_guard<std::mutex> lock(impl_->error_mutex);
  s.last_error = impl_->last_error;
  return s;
}

const char* to_string(GripperStateKind kind) noexcept {
  switch (kind) {
    case GripperStateKind::kIdle:
      return "IDLE";
    case GripperStateKind::kSensing:
      return "SENSING";
    case GripperStateKind::kGrasping:
      return "GRASPING";
    case GripperStateKind::kHolding:
      return "HOLDING";
    case GripperStateKind::kVenting:
      return "VENTING";
    case GripperStateKind::kFault:
      return "FAULT";
  }
  return "UNKNOWN";
}

const char* to_string(EventKind kind) noexcept {
  switch (kind) {
    case EventKind::kStarted:
      return "STARTED";
    case EventKind::kProgress:
      return "PROGRESS";
    case EventKind::kCompleted:
      return "COMPLETED";
    case EventKind::kFailed:
      return "FAILED";
    case EventKind::kCancelled:
      return "CANCELLED";
  }
  return "UNKNOWN";
}

}  // namespace spg::telemetry
