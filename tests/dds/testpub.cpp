// spg-telemetry-testpub: plays a fake sensing sweep through spg_telemetry, as spgd would:
// state at a fixed rate (idle warm-up, sensing during the sweep) plus STARTED / PROGRESS k of n /
// COMPLETED events and the sweep's profile. Prints one JSON line per phase on stdout.
// Bounded: every phase has a duration; SIGINT/SIGTERM end the linger phase early.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <thread>

#include "spg/telemetry/telemetry.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using spg::telemetry::EventKind;
using spg::telemetry::GripperStateKind;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

struct Shared {  // read by the state source on the publisher's thread
  std::mutex m;
  GripperStateKind state = GripperStateKind::kIdle;
  std::string operation_id;
  double pressure_kpa = 0.0;
  std::atomic<uint64_t> sensing_states{0};
};

void sleep_for_s(double s) {
  const auto end = Clock::now() + std::chrono::duration<double>(s);
  while (!g_stop.load() && Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

double cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

spg::StiffnessProfile fake_profile(int steps) {
  spg::StiffnessProfile p;
  p.gap_mm = p.left_gap_mm = p.right_gap_mm = 1.3;
  p.object_width_mm = 21.0;
  p.curve.push_back({spg::kNaN, 0.0, 0.0, spg::kNaN, spg::kNaN});
  for (int k = 1; k <= steps; ++k) {
    spg::ProfileStep s;
    s.pressure_kpa = 10.0 * k;
    s.deflection_mm = s.symmetric_deflection_mm = 1.3 + 0.4 * k;
    s.deformation_mm = 0.4 * k;
    s.force_n = 0.15 * k;
    s.stiffness_n_per_mm = s.smoothed_stiffness_n_per_mm = 0.375;
    s.accepted = true;
    p.steps.push_back(s);
    p.curve.push_back({s.pressure_kpa, s.deformation_mm, s.force_n, 0.375, 0.01});
  }
  return p;
}

void event(spg::telemetry::Publisher& pub, EventKind kind, const std::string& op, uint32_t k,
           uint32_t n) {
  spg::telemetry::OperationEvent e;
  e.kind = kind;
  e.operation_id = op;
  e.operation_kind = "SenseStiffness";
  e.client = "testpub";
  e.step = k;
  e.step_count = n;
  if (!pub.publish_event(e)) {
    std::fprintf(stderr, "testpub: event: %s\n", pub.stats().last_error.c_str());
  }
}

int run(int argc, char** argv) {
  spg::telemetry::TelemetryConfig cfg;
  cfg.gripper_id = "gripper-A";
  std::string op = "op-1";
  int sweeps = 1, steps = 10;
  unsigned wait_subscribers = 0;
  double wait_timeout_s = 30, warmup_s = 1, sweep_s = 5, linger_s = 1;
  CLI::App app{"Test publisher: a fake sensing sweep on spg's DDS telemetry"};
  app.add_option("--gripper-id", cfg.gripper_id);
  app.add_option("--config", cfg.cyclonedds_config_path, "Cyclone DDS XML file");
  app.add_option("--domain", cfg.domain_id);
  app.add_option("--rate", cfg.state_rate_hz, "State rate, Hz");
  app.add_option("--event-history", cfg.event_history);
  app.add_option("--operation-id", op, "Operation id prefix");
  app.add_option("--sweeps", sweeps, "Number of sweeps (0: state only)");
  app.add_option("--steps", steps, "Progress steps per sweep");
  app.add_option("--wait-subscribers", wait_subscribers,
                 "Wait for N readers on every topic (state only if --sweeps 0)");
  app.add_option("--wait-timeout", wait_timeout_s);
  app.add_option("--warmup", warmup_s, "Idle state publishing before the sweeps, s");
  app.add_option("--sweep-duration", sweep_s, "Duration of one sweep, s");
  app.add_option("--linger", linger_s, "Keep publishing after the sweeps, s");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  Shared shared;
  std::string error;
  auto pub = spg::telemetry::Publisher::create(
      cfg,
      [&shared] {
        spg::telemetry::StateSample s;
        const std::lock_guard<std::mutex> lock(shared.m);
        s.state = shared.state;
        s.operation_id = shared.operation_id;
        s.commanded_pressure_kpa = s.measured_pressure_kpa = shared.pressure_kpa;
        s.left_deflection_mm = s.right_deflection_mm = shared.pressure_kpa * 0.04;
        s.left_deflection_valid = s.right_deflection_valid = true;
        s.estimated_force_n = shared.pressure_kpa * 0.015;
        if (s.state == GripperStateKind::kSensing) {
          shared.sensing_states.fetch_add(1);
        }
        return s;
      },
      &error);
  if (!pub) {
    std::fprintf(stderr, "testpub: telemetry unavailable: %s\n", error.c_str());
    return 2;
  }
  const auto wait_end = Clock::now() + std::chrono::duration<double>(wait_timeout_s);
  while (wait_subscribers > 0 && !g_stop.load()) {
    const auto st = pub->stats();
    // spg-telemetry reads the state on the v2 topic (GripperState2).
    const bool sweeping = sweeps > 0;  // state only: event and profile readers not needed
    if (st.state_v2_subscribers >= wait_subscribers &&
        (!sweeping || (st.event_subscribers >= wait_subscribers &&
                       st.profile_subscribers >= wait_subscribers))) {
      break;
    }
    if (Clock::now() > wait_end) {
      std::fprintf(stderr, "testpub: only %u/%u/%u of %u subscribers matched\n",
                   st.state_v2_subscribers, st.event_subscribers, st.profile_subscribers,
                   wait_subscribers);
      return 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const double cpu0 = cpu_s();
  const auto t0 = Clock::now();
  pub->start();
  sleep_for_s(warmup_s);
  for (int w = 1; w <= sweeps && !g_stop.load(); ++w) {
    const std::string id = sweeps > 1 ? op + "-" + std::to_string(w) : op;
    {
      const std::lock_guard<std::mutex> lock(shared.m);
      shared.state = GripperStateKind::kSensing;
      shared.operation_id = id;
    }
    event(*pub, EventKind::kStarted, id, 0, static_cast<uint32_t>(steps));
    for (int k = 1; k <= steps; ++k) {
      {
        const std::lock_guard<std::mutex> lock(shared.m);
        shared.pressure_kpa = 10.0 * k;
      }
      sleep_for_s(sweep_s / steps);
      event(*pub, EventKind::kProgress, id, static_cast<uint32_t>(k), static_cast<uint32_t>(steps));
    }
    {
      const std::lock_guard<std::mutex> lock(shared.m);
      shared.state = GripperStateKind::kIdle;
      shared.operation_id.clear();
      shared.pressure_kpa = 0.0;
    }
    if (!pub->publish_profile(fake_profile(steps), id + "-profile", "tube_B")) {
      std::fprintf(stderr, "testpub: profile: %s\n", pub->stats().last_error.c_str());
    }
    event(*pub, EventKind::kCompleted, id, static_cast<uint32_t>(steps),
          static_cast<uint32_t>(steps));
  }
  std::printf("{\"phase\":\"PLAY_DONE\"}\n");
  std::fflush(stdout);
  sleep_for_s(linger_s);
  pub->stop();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = cpu_s() - cpu0;
  const auto st = pub->stats();
  std::printf(
      "{\"phase\":\"END\",\"gripper_id\":\"%s\",\"states\":%llu,\"sensing_states\":%llu,"
      "\"events\":%llu,\"profiles\":%llu,\"publish_errors\":%llu,\"missed_periods\":%llu,"
      "\"rate_hz\":%.1f,\"wall_s\":%.3f,\"cpu_s\":%.4f,\"cpu_percent\":%.2f}\n",
      cfg.gripper_id.c_str(), static_cast<unsigned long long>(st.states_published),
      static_cast<unsigned long long>(shared.sensing_states.load()),
      static_cast<unsigned long long>(st.events_published),
      static_cast<unsigned long long>(st.profiles_published),
      static_cast<unsigned long long>(st.publish_errors),
      static_cast<unsigned long long>(st.missed_periods), cfg.state_rate_hz, wall, cpu,
      100.0 * cpu / wall);
  std::fflush(stdout);
  return st.publish_errors == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "testpub: %s\n", e.what());
    return 4;
  }
}
