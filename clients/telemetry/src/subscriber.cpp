#include "subscriber.hpp"

#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>

#include "format.hpp"
#include "spg/dds/domain.hpp"
#include "stream_stats.hpp"

namespace spg::telemetry_cli {

namespace {

using spg::dds::DdsEntity;
constexpr int kMaxTake = 64;

struct Stream {
  std::string name;
  DdsEntity topic, reader, condition;
  StreamStats stats;
  explicit Stream(std::string n) : name(n), stats(std::move(n)) {}
};

/// Turns SIGINT/SIGTERM into a waitset trigger (a signal handler may not call DDS).
class SignalTrigger {
 public:
  explicit SignalTrigger(dds_entity_t waitset) : waitset_(waitset) {
    thread_ = std::thread([this] { wait(); });
  }
  ~SignalTrigger() {
    pthread_kill(thread_.native_handle(), SIGUSR1);
    thread_.join();
  }
  static void block_signals() {
    sigset_t set = signals();
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
  }

 private:
  static sigset_t signals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGUSR1);
    return set;
  }
  void wait() {
    const sigset_t set = signals();
    int sig = 0;
    while (sigwait(&set, &sig) == 0 && sig != SIGUSR1) {
      dds_waitset_set_trigger(waitset_, true);
    }
  }
  dds_entity_t waitset_;
  std::thread thread_;
};

bool make_reader(dds_entity_t pp, Stream* s, std::string* error) {
  // "state": the v2 topic, the same samples as spg_gripper_state with the lease.
  const dds_topic_descriptor_t* desc = &spg_dds_GripperState2_desc;
  const char* name = spg::dds::kStateV2Topic;
  if (s->name == "event") {
    desc = &spg_dds_OperationEvent_desc;
    name = spg::dds::kEventTopic;
  } else if (s->name == "profile") {
    desc = &spg_dds_StiffnessProfile_desc;
    name = spg::dds::kProfileTopic;
  }
  // A deep state reader cache, so that any gap --stats counts is the wire's, not this process's.
  const spg::dds::DdsQos qos = s->name == "state"   ? spg::dds::state_qos(1024)
                               : s->name == "event" ? spg::dds::durable_qos(1000)
                                                    : spg::dds::durable_qos(16);
  const dds_entity_t t = dds_create_topic(pp, desc, name, qos.get(), nullptr);
  if (t < 0) {
    *error = spg::dds::dds_error("DDS topic", t);
    return false;
  }
  s->topic = DdsEntity(t);
  const dds_entity_t r = dds_create_reader(pp, t, qos.get(), nullptr);
  if (r < 0) {
    *error = spg::dds::dds_error("DDS reader", r);
    return false;
  }
  s->reader = DdsEntity(r);
  const dds_entity_t c = dds_create_readcondition(r, DDS_ANY_STATE);
  if (c < 0) {
    *error = spg::dds::dds_error("DDS read condition", c);
    return false;
  }
  s->condition = DdsEntity(c);
  return true;
}

/// Takes what is there; returns the number of samples that passed the filter.
uint64_t drain(Stream* s, const Options& o) {
  void* samples[kMaxTake] = {nullptr};
  dds_sample_info_t infos[kMaxTake];
  const dds_return_t n = dds_take(s->reader.get(), samples, infos, kMaxTake, kMaxTake);
  if (n <= 0) {
    return 0;
  }
  uint64_t kept = 0;
  for (int i = 0; i < n; ++i) {
    if (!infos[i].valid_data) {
      continue;
    }
    const char* gid = nullptr;
    uint64_t seq = 0;
    double lat = 0.0;
    std::string line;
    if (s->name == "state") {
      const auto* m = static_cast<const spg_dds_GripperState2*>(samples[i]);
      gid = m->gripper_id;
      seq = m->sequence_number;
      lat = latency_ns(m->timestamp_ns, m->clock, infos[i].source_timestamp);
      if (!o.quiet && (o.gripper_id.empty() || o.gripper_id == gid)) {
        line = format_state(*m, o.json);
      }
    } else if (s->name == "event") {
      const auto* m = static_cast<const spg_dds_OperationEvent*>(samples[i]);
      gid = m->gripper_id;
      seq = m->sequence_number;
      lat = latency_ns(m->timestamp_ns, m->clock, infos[i].source_timestamp);
      if (!o.quiet && (o.gripper_id.empty() || o.gripper_id == gid)) {
        line = format_event(*m, o.json);
      }
    } else {
      const auto* m = static_cast<const spg_dds_StiffnessProfile*>(samples[i]);
      gid = m->gripper_id;
      seq = m->sequence_number;
      lat = latency_ns(m->timestamp_ns, m->clock, infos[i].source_timestamp);
      if (!o.quiet && (o.gripper_id.empty() || o.gripper_id == gid)) {
        line = format_profile(*m, o.json);
      }
    }
    if (!o.gripper_id.empty() && o.gripper_id != gid) {
      continue;
    }
    ++kept;
    s->stats.add(gid, seq, lat);
    if (!line.empty()) {
      std::fputs(line.c_str(), stdout);
      std::fputc('\n', stdout);
    }
  }
  dds_return_loan(s->reader.get(), samples, n);
  return kept;
}

}  // namespace

int run_subscriber(const Options& o) {
  using Clock = std::chrono::steady_clock;
  if (!o.quiet) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a line as soon as it came, also into a pipe
  }
  SignalTrigger::block_signals();  // before DDS starts its threads, so they inherit the mask
  std::string error;
  spg::dds::DdsParticipant dds;
  if (!spg::dds::open_participant(o.domain_id, o.config_path, o.security, &dds, &error)) {
    std::fprintf(stderr, "spg-telemetry: %s\n", error.c_str());
    return 2;
  }
  std::vector<std::unique_ptr<Stream>> streams;
  for (const std::string& t : o.topics) {
    streams.push_back(std::make_unique<Stream>(t));
    if (!make_reader(dds.participant.get(), streams.back().get(), &error)) {
      std::fprintf(stderr, "spg-telemetry: %s\n", error.c_str());
      return 2;
    }
  }
  DdsEntity waitset(dds_create_waitset(dds.participant.get()));
  if (!waitset.valid()) {
    std::fprintf(stderr, "spg-telemetry: %s\n",
                 spg::dds::dds_error("DDS waitset", waitset.get()).c_str());
    return 2;
  }
  for (auto& s : streams) {
    dds_waitset_attach(waitset.get(), s->condition.get(), 0);
  }
  dds_waitset_attach(waitset.get(), waitset.get(), static_cast<dds_attach_t>(waitset.get()));
  SignalTrigger trigger(waitset.get());

  const auto start = Clock::now();
  auto last_sample = start;
  uint64_t total = 0;
  bool interrupted = false;
  while (true) {
    const auto now = Clock::now();
    if (o.duration_s > 0 && now - start >= std::chrono::duration<double>(o.duration_s)) {
      break;
    }
    if (o.idle_s > 0 && total > 0 && now - last_sample >= std::chrono::duration<double>(o.idle_s)) {
      break;
    }
    dds_attach_t xs[8];
    const dds_return_t rc = dds_waitset_wait(waitset.get(), xs, 8, DDS_MSECS(100));
    if (rc < 0) {
      std::fprintf(stderr, "spg-telemetry: %s\n", spg::dds::dds_error("DDS wait", rc).c_str());
      return 2;
    }
    bool triggered = false;
    for (dds_return_t i = 0; i < rc; ++i) {
      triggered = triggered || xs[i] == static_cast<dds_attach_t>(waitset.get());
    }
    for (auto& s : streams) {
      const uint64_t got = drain(s.get(), o);
      if (got > 0) {
        total += got;
        last_sample = Clock::now();
      }
    }
    if (triggered) {
      interrupted = true;
      break;
    }
    if (o.count > 0 && total >= o.count) {
      break;
    }
  }
  if (o.stats) {
    for (auto& s : streams) {
      std::puts(s->stats.summary(o.json).c_str());
    }
  }
  std::fflush(stdout);
  if (o.count > 0 && total < o.count && !interrupted) {
    std::fprintf(stderr, "spg-telemetry: received %llu of %llu samples\n",
                 static_cast<unsigned long long>(total), static_cast<unsigned long long>(o.count));
    return 1;
  }
  return 0;
}

}  // namespace spg::telemetry_cli
