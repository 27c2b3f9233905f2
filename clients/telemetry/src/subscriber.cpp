#include "subscriber.hpp"

#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

#include "format.hpp"
#include "spg/dds/domain.hpp"
#include "stream_stats.hpp"

namespace spg::telemetry_cli {

namespace {

using spg::dds::DdsEntity;
constexpr int kMaxTake = 64;
/// Lines a stream holds for the main thread at most (about 10 s of state at 1 kHz): with stdout
/// blocked (a paused pager), further lines are counted and dropped, not kept without bound.
constexpr std::size_t kMaxPendingLines = 10000;
using Clock = std::chrono::steady_clock;

/// What the readers' listeners share with the main thread.
struct Shared {
  const Options* options = nullptr;
  dds_entity_t wake = 0;  ///< guard condition: lines to print, or --count reached
  std::atomic<uint64_t> total{0};
  std::atomic<Clock::rep> last_sample{0};  ///< Clock ticks of the latest kept sample
};

/// One topic. Its samples are taken by a data-available listener, on the Cyclone receive thread
/// that stored them (issue 15: one thread wake-up fewer per sample than a waitset's thread; what
/// ddsperf's default listener mode does): the latency is read at that take, and any line is
/// formatted there; the main thread prints the lines.
struct Stream {
  std::string name;
  Shared* shared = nullptr;
  std::mutex mutex;  // stats and lines: the listener writes them, the main thread reads them
  StreamStats stats;
  std::vector<std::string> lines;
  uint64_t lines_dropped = 0;  ///< since the main thread last printed
  DdsEntity topic, reader;     // declared last: the reader, and with it its listener, goes first
  Stream(std::string n, Shared* sh) : name(n), shared(sh), stats(std::move(n)) {}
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

/// Takes what `reader` has (at most kMaxTake) into s->stats and s->lines, with s->mutex held;
/// returns the number of samples taken. The listener's own reader handle, not s->reader: the
/// main thread sets that only once dds_create_reader returned, when a listener may already run.
int drain_locked(Stream* s, dds_entity_t reader) {
  const Options& o = *s->shared->options;
  void* samples[kMaxTake] = {nullptr};
  dds_sample_info_t infos[kMaxTake];
  const dds_return_t n = dds_take(reader, samples, infos, kMaxTake, kMaxTake);
  if (n <= 0) {
    return 0;
  }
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
    if (o.count > 0 && s->shared->total.load() >= o.count) {
      break;  // --count N: exactly N samples are counted and printed
    }
    // Before the count moves: a main thread that sees the count also sees this time.
    s->shared->last_sample.store(Clock::now().time_since_epoch().count());
    s->shared->total.fetch_add(1);
    s->stats.add(gid, seq, lat);
    if (!line.empty()) {
      if (s->lines.size() < kMaxPendingLines) {
        s->lines.push_back(std::move(line));
      } else {
        ++s->lines_dropped;
      }
    }
  }
  dds_return_loan(reader, samples, n);
  return n;
}

/// The readers' data-available listener (a Cyclone receive thread).
void on_data_available(dds_entity_t reader, void* arg) {
  auto* s = static_cast<Stream*>(arg);
  bool wake = false;
  {
    // Locked before shared->wake is read: set after DDS started its threads (run_subscriber).
    const std::lock_guard<std::mutex> lock(s->mutex);
    while (drain_locked(s, reader) == kMaxTake) {
    }
    const uint64_t count = s->shared->options->count;
    wake = !s->lines.empty() || (count > 0 && s->shared->total.load() >= count);
  }
  if (wake) {
    dds_set_guardcondition(s->shared->wake, true);
  }
}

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
  { const std::lock_guard<std::mutex> publish(s->mutex); }  // shared->wake, for the listener
  dds_listener_t* listener = dds_create_listener(s);
  dds_lset_data_available(listener, on_data_available);
  const dds_entity_t r = dds_create_reader(pp, t, qos.get(), listener);
  dds_delete_listener(listener);  // the reader keeps a copy
  if (r < 0) {
    *error = spg::dds::dds_error("DDS reader", r);
    return false;
  }
  s->reader = DdsEntity(r);
  return true;
}

/// Prints the lines the listeners formatted (on this thread: a slow stdout never holds up a
/// Cyclone receive thread).
void print_lines(const std::vector<std::unique_ptr<Stream>>& streams) {
  for (const auto& s : streams) {
    std::vector<std::string> lines;
    uint64_t dropped = 0;
    {
      const std::lock_guard<std::mutex> lock(s->mutex);
      lines.swap(s->lines);
      std::swap(dropped, s->lines_dropped);
    }
    for (const std::string& line : lines) {
      std::fputs(line.c_str(), stdout);
      std::fputc('\n', stdout);
    }
    if (dropped > 0) {
      std::fprintf(stderr, "spg-telemetry: %s: %llu lines not printed (output too slow)\n",
                   s->name.c_str(), static_cast<unsigned long long>(dropped));
    }
  }
}

}  // namespace

int run_subscriber(const Options& o) {
  if (!o.quiet) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a line as soon as it came, also into a pipe
  }
  SignalTrigger::block_signals();  // before DDS starts its threads, so they inherit the mask
  // Made before DDS starts its threads: what the listeners read of them was written before
  // those threads were created (an order ThreadSanitizer sees, not only Cyclone's own hand-over
  // of the listener argument, libddsc not being instrumented); what is set later is read under
  // the stream's mutex (see make_reader).
  Shared shared;
  shared.options = &o;
  std::vector<std::unique_ptr<Stream>> streams;
  for (const std::string& t : o.topics) {
    streams.push_back(std::make_unique<Stream>(t, &shared));
  }
  std::string error;
  spg::dds::DdsParticipant dds;
  if (!spg::dds::open_participant(o.domain_id, o.config_path, o.security, &dds, &error)) {
    std::fprintf(stderr, "spg-telemetry: %s\n", error.c_str());
    return 2;
  }
  // Before the readers: their listeners set it.
  const DdsEntity wake(dds_create_guardcondition(dds.participant.get()));
  if (!wake.valid()) {
    std::fprintf(stderr, "spg-telemetry: %s\n",
                 spg::dds::dds_error("DDS guard condition", wake.get()).c_str());
    return 2;
  }
  shared.wake = wake.get();
  for (auto& s : streams) {
    if (!make_reader(dds.participant.get(), s.get(), &error)) {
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
  dds_waitset_attach(waitset.get(), wake.get(), 0);
  dds_waitset_attach(waitset.get(), waitset.get(), static_cast<dds_attach_t>(waitset.get()));
  SignalTrigger trigger(waitset.get());

  const auto start = Clock::now();
  bool interrupted = false;
  dds_return_t failed = 0;
  while (true) {
    const auto now = Clock::now();
    if (o.duration_s > 0 && now - start >= std::chrono::duration<double>(o.duration_s)) {
      break;
    }
    const Clock::time_point last{Clock::duration(shared.last_sample.load())};
    if (o.idle_s > 0 && shared.total.load() > 0 &&
        now - last >= std::chrono::duration<double>(o.idle_s)) {
      break;
    }
    dds_attach_t xs[8];
    const dds_return_t rc = dds_waitset_wait(waitset.get(), xs, 8, DDS_MSECS(100));
    if (rc < 0) {
      failed = rc;
      break;
    }
    bool triggered = false;
    for (dds_return_t i = 0; i < rc; ++i) {
      triggered = triggered || xs[i] == static_cast<dds_attach_t>(waitset.get());
    }
    bool woken = false;
    dds_take_guardcondition(wake.get(), &woken);
    print_lines(streams);
    if (triggered) {
      interrupted = true;
      break;
    }
    if (o.count > 0 && shared.total.load() >= o.count) {
      break;
    }
  }
  for (auto& s : streams) {
    s->reader.reset();  // waits for a listener still running; none runs after this
  }
  if (failed < 0) {
    std::fprintf(stderr, "spg-telemetry: %s\n", spg::dds::dds_error("DDS wait", failed).c_str());
    return 2;
  }
  print_lines(streams);
  if (o.stats) {
    for (auto& s : streams) {
      const std::lock_guard<std::mutex> lock(s->mutex);
      std::puts(s->stats.summary(o.json).c_str());
    }
  }
  std::fflush(stdout);
  const uint64_t total = shared.total.load();
  if (o.count > 0 && total < o.count && !interrupted) {
    std::fprintf(stderr, "spg-telemetry: received %llu of %llu samples\n",
                 static_cast<unsigned long long>(total), static_cast<unsigned long long>(o.count));
    return 1;
  }
  return 0;
}

}  // namespace spg::telemetry_cli
