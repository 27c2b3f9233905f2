#include "bench_daemon.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include "dds_common.hpp"
#include "spg/test/files.hpp"

namespace spg::ddstest {

namespace {

const char* kGripper = "spg-bench-daemon";

/// utime + stime of `pid` in clock ticks from /proc/<pid>/stat; -1 if unreadable.
long long cpu_ticks(pid_t pid) {
  const std::string stat = test::read_file_if_present("/proc/" + std::to_string(pid) + "/stat");
  const size_t close = stat.rfind(')');  // the command name may hold spaces and parentheses
  if (close == std::string::npos) return -1;
  std::istringstream in(stat.substr(close + 1));
  std::string field;
  long long utime = -1, stime = -1;
  for (int i = 3; i <= 15 && in >> field; ++i) {  // field 3 is the state; 14 utime, 15 stime
    if (i == 14) utime = std::stoll(field);
    if (i == 15) stime = std::stoll(field);
  }
  return utime < 0 || stime < 0 ? -1 : utime + stime;
}

/// Nanoseconds on a CPU of every thread of `pid` (/proc/<pid>/task/*/schedstat, first field: the
/// scheduler's own account, not sampled at the clock tick); -1 if unreadable. A thread that ends
/// between two readings takes its share of the interval with it: the daemon measured here is
/// idle, its threads live as long as it does.
long long cpu_ns(pid_t pid) {
  std::error_code ec;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid) + "/task";
  long long sum = 0;
  int threads = 0;
  for (const auto& t : std::filesystem::directory_iterator(tasks, ec)) {
    const std::string stat = test::read_file_if_present((t.path() / "schedstat").string());
    if (stat.empty()) continue;
    sum += std::stoll(stat);
    ++threads;
  }
  return ec || threads == 0 ? -1 : sum;
}

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

std::string daemon_yaml(const std::string& cfg, bool telemetry) {
  return std::string("listen: 127.0.0.1:0\ngripper_id: ") + kGripper +
         "\nstorage:\n  path: \":memory:\"\n"
         "driver:\n  kind: mock\n  object: medium\n"
         "telemetry:\n  enabled: " +
         (telemetry ? "true" : "false") + "\n  domain_id: 0\n  config: " + cfg +
         "\n  state_rate_hz: 1000\n";
}

/// The CPU of `pid` over window_s (after warmup_s), into f.
void measure_cpu(pid_t pid, double warmup_s, double window_s, DaemonFigures& f) {
  sleep_s(warmup_s);  // discovery and the daemon's start-up out of the window
  const long long t0 = cpu_ticks(pid), n0 = cpu_ns(pid);
  const auto w0 = std::chrono::steady_clock::now();
  sleep_s(window_s);
  const long long t1 = cpu_ticks(pid), n1 = cpu_ns(pid);
  f.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  if (t0 >= 0 && t1 >= t0) {
    f.cpu_s = static_cast<double>(t1 - t0) / static_cast<double>(sysconf(_SC_CLK_TCK));
    f.cpu_percent = 100.0 * f.cpu_s / f.wall_s;
  }
  if (n0 >= 0 && n1 >= n0)
    f.cpu_sched_percent = 100.0 * static_cast<double>(n1 - n0) * 1e-9 / f.wall_s;
}

}  // namespace

DaemonFigures run_daemon_alone(const std::string& spgd, const std::string& cfg,
                               const std::string& dir, bool telemetry, double warmup_s,
                               double window_s) {
  DaemonFigures f;
  const std::string base = dir + (telemetry ? "/spgd-alone" : "/spgd-off");
  test::write_file(base + ".yaml", daemon_yaml(cfg, telemetry));
  test::Process daemon({spgd, "--config", base + ".yaml", "--address-file", base + ".address"},
                       {base + ".out", base + ".err", {cyclone_env(cfg)}});
  f.served = !test::wait_for_address(base + ".address", daemon, std::chrono::seconds(60)).empty();
  if (f.served) measure_cpu(daemon.pid(), warmup_s, window_s, f);
  f.daemon = daemon.stop(std::chrono::seconds(30));
  return f;
}

DaemonFigures run_daemon_1khz(const std::string& spgd, const std::string& client,
                              const std::string& cfg, const std::string& dir, double warmup_s,
                              double window_s) {
  DaemonFigures f;
  const std::string base = dir + "/spgd";
  test::write_file(base + ".yaml", daemon_yaml(cfg, true));
  const std::string sub_out = dir + "/spgd-sub.out";
  test::Process sub({client, "--config", cfg, "--topic", "state", "--gripper-id", kGripper,
                     "--json", "--stats", "--quiet", "--duration", "60", "--idle-timeout", "2"},
                    {sub_out, dir + "/spgd-sub.err", {cyclone_env(cfg)}});
  test::Process daemon({spgd, "--config", base + ".yaml", "--address-file", base + ".address"},
                       {base + ".out", base + ".err", {cyclone_env(cfg)}});
  const pid_t pid = daemon.pid();
  f.served = !test::wait_for_address(base + ".address", daemon, std::chrono::seconds(60)).empty();
  if (f.served) measure_cpu(pid, warmup_s, window_s, f);
  f.daemon = daemon.stop(std::chrono::seconds(30));  // SIGTERM to this pid, SIGKILL past 30 s
  f.subscriber = sub.wait(std::chrono::seconds(30));
  f.stats = stats_line(sub_out, "state");
  return f;
}

}  // namespace spg::ddstest
