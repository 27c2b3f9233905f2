// spg-telemetry-bench TESTPUB CLIENT LOOPBACK_XML WORK_DIR [SPGD]
// Benchmark (figures, no timed assertion), one invocation, one loopback config (own tag):
//  1. Cyclone's own ddsperf ping-pong at 1 kHz (ddsperf from PATH), listener and waitset:
//     round-trip latency.
//  2. spg state stream at 1 kHz: publish-to-receive latency (one way, sample timestamp to take)
//     measured by spg-telemetry --stats, and the publisher's CPU use (getrusage).
//  3. With SPGD: the real daemon at telemetry.state_rate_hz 1000 (idle mock) for 4 s: its CPU
//     from /proc/<pid>/stat and the rate and latency one subscriber receives; then its CPU with
//     no subscriber (1 kHz) and with telemetry off (the baseline), 4 s each.
// Prints both and their ratio. Fails only if a process fails or no figure could be read.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_daemon.hpp"
#include "dds_common.hpp"
#include "spg/test/files.hpp"
#include "spg/test/process.hpp"
#include "spg/test/temp_dir.hpp"

using namespace spg::ddstest;
using spg::test::ExitStatus;
using spg::test::Process;
using spg::test::read_lines;
using std::chrono::seconds;

namespace {

struct PingFigures {
  double mean_us = NAN, p50_us = NAN, p99_us = NAN;
  double count = 0;
};

/// ddsperf ping prints per second: "... size 12 mean 31.1us min 11.1us 50% 16.7us 90% ..
/// 99% 81.6us max 5693.9us cnt 15933". Mean weighted by cnt; p50/p99: median of the seconds.
PingFigures parse_ddsperf(const std::string& path) {
  PingFigures f;
  std::vector<double> p50, p99;
  double weighted = 0;
  for (const auto& l : read_lines(path)) {
    const size_t m = l.find(" mean "), h = l.find(" 50% "), q = l.find(" 99% "),
                 c = l.find(" cnt ");
    if (m == std::string::npos || h == std::string::npos || q == std::string::npos ||
        c == std::string::npos) {
      continue;
    }
    const double cnt = std::atof(l.c_str() + c + 5);
    if (cnt <= 0) {
      continue;
    }
    weighted += std::atof(l.c_str() + m + 6) * cnt;
    f.count += cnt;
    p50.push_back(std::atof(l.c_str() + h + 5));
    p99.push_back(std::atof(l.c_str() + q + 5));
  }
  if (f.count > 0) {
    f.mean_us = weighted / f.count;
    std::sort(p50.begin(), p50.end());
    std::sort(p99.begin(), p99.end());
    f.p50_us = p50[p50.size() / 2];
    f.p99_us = p99[p99.size() / 2];
  }
  return f;
}

/// Prints and counts the bench's sanity checks (it has no timed assertion).
class Checker {
 public:
  bool check(bool ok, const std::string& what) {
    std::printf("%s [bench] %s\n", ok ? "ok  " : "FAIL", what.c_str());
    std::fflush(stdout);
    (ok ? passed_ : failed_) += 1;
    return ok;
  }
  int result() const {
    std::printf("[bench] %d checks passed, %d failed\n", passed_, failed_);
    return failed_ == 0 && passed_ > 0 ? 0 : 1;
  }

 private:
  int failed_ = 0, passed_ = 0;
};

Process spawn(const std::vector<std::string>& argv, const std::filesystem::path& cfg,
              const std::string& out, const std::string& err) {
  return Process(argv, {out, err, {cyclone_env(cfg)}});
}

double cpu_s(const rusage& ru) {
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc != 5 && argc != 6) {
    std::fprintf(stderr, "usage: %s TESTPUB CLIENT LOOPBACK_XML WORK_DIR [SPGD]\n", argv[0]);
    return 2;
  }
  const std::string testpub = argv[1], client = argv[2];
  spg::test::TempDir scratch(argv[4], "bench");
  scratch.keep();  // the children's outputs stay for inspection, as the figures' evidence
  const std::string dir = scratch.path().string();
  const std::string cfg = make_config(argv[3], unique_tag("spg-bench"), dir).string();
  std::printf("bench: %s, config %s (CYCLONEDDS_URI of every child)\n", dir.c_str(), cfg.c_str());
  Checker c;

  // 1. ddsperf ping-pong at 1 kHz, both waiting (bounded) for each other first; triggered by
  //    a listener (ddsperf's default, what spg-telemetry uses) and by a waitset.
  PingFigures dp[2];
  const char* modes[2] = {"listener", "waitset"};
  for (int m = 0; m < 2; ++m) {
    const std::string base = dir + "/" + modes[m];
    Process pong = spawn(
        {"/usr/bin/env", "ddsperf", "-Qminmatch:1", "-Qinitwait:20", "-D", "7", "pong", modes[m]},
        cfg, base + "-pong.out", base + "-pong.err");
    Process ping = spawn({"/usr/bin/env", "ddsperf", "-Qminmatch:1", "-Qinitwait:20", "-D", "4",
                          "ping", "1kHz", modes[m]},
                         cfg, base + "-ping.out", base + "-ping.err");
    const ExitStatus pi = ping.wait(seconds(60)), po = pong.wait(seconds(60));
    c.check(pi.ok(), std::string("ddsperf ping ") + modes[m] + ": " + pi.describe());
    c.check(po.ok(), std::string("ddsperf pong ") + modes[m] + ": " + po.describe());
    dp[m] = parse_ddsperf(base + "-ping.out");
    c.check(dp[m].count > 0, std::string("ddsperf ") + modes[m] + " latency figures parsed");
  }

  // 2. spg state at 1 kHz for 5 s to one subscriber.
  const std::string sub_out = dir + "/sub.out", pub_out = dir + "/pub.out";
  Process sub = spawn({client, "--config", cfg, "--topic", "state", "--json", "--stats", "--quiet",
                       "--duration", "60", "--idle-timeout", "2"},
                      cfg, sub_out, dir + "/sub.err");
  Process pub = spawn({testpub, "--config", cfg, "--rate", "1000", "--wait-subscribers", "1",
                       "--wait-timeout", "30", "--warmup", "5", "--sweeps", "0", "--linger", "0"},
                      cfg, pub_out, dir + "/pub.err");
  const ExitStatus pe = pub.wait(seconds(90)), se = sub.wait(seconds(90));
  c.check(pe.ok(), "1 kHz publisher ran: " + pe.describe());
  c.check(se.ok(), "subscriber ran: " + se.describe());
  std::string stats, end;
  for (const auto& l : read_lines(sub_out)) {
    if (json_str(l, "topic") == "stats") {
      stats = l;
    }
  }
  for (const auto& l : read_lines(pub_out)) {
    if (json_str(l, "phase") == "END") {
      end = l;
    }
  }
  const double p50 = json_num(stats, "p50"), p99 = json_num(stats, "p99"),
               mean = json_num(stats, "mean");
  c.check(json_num(stats, "received") > 0 && std::isfinite(p50), "state latency figures read");
  c.check(std::isfinite(json_num(end, "cpu_percent")), "publisher CPU figures read");
  DaemonFigures d, alone, off;
  if (argc == 6) {
    d = run_daemon_1khz(argv[5], client, cfg, dir, 1.0, 4.0);
    c.check(d.served, "spgd served (1 kHz state)");
    c.check(json_num(d.stats, "received") > 0, "spgd's state received");
    c.check(std::isfinite(d.cpu_percent), "spgd CPU figures read from /proc");
    alone = run_daemon_alone(argv[5], cfg, dir, true, 1.0, 4.0);
    off = run_daemon_alone(argv[5], cfg, dir, false, 1.0, 4.0);
    c.check(alone.served && off.served, "spgd served (1 kHz, no subscriber; telemetry off)");
    c.check(std::isfinite(alone.cpu_percent) && std::isfinite(off.cpu_percent),
            "spgd CPU figures (no subscriber, telemetry off) read from /proc");
  }

  for (int m = 0; m < 2; ++m) {
    std::printf("\n=== ddsperf ping-pong (Cyclone's own, 1 kHz, %s, %.0f round trips) ===\n",
                modes[m], dp[m].count);
    std::printf("round trip us: mean %.1f  p50 %.1f  p99 %.1f  (one way ~ half: p50 %.1f)\n",
                dp[m].mean_us, dp[m].p50_us, dp[m].p99_us, dp[m].p50_us / 2);
  }
  std::printf("=== spg state stream, 1 kHz, one subscriber process ===\n");
  std::printf("one way us (sample timestamp -> take): mean %.1f  p50 %.1f  p99 %.1f  max %.1f\n",
              mean, p50, p99, json_num(stats, "max"));
  std::printf("received %.0f of %.0f published, %.1f Hz, sequence gaps %.0f, missed periods %.0f\n",
              json_num(stats, "received"), json_num(end, "states"), json_num(stats, "rate_hz"),
              json_num(stats, "sequence_gaps"), json_num(end, "missed_periods"));
  std::printf(
      "publisher CPU while publishing: %.2f %% of one core (%.3f s in %.3f s); whole "
      "process incl. DDS set-up (wait4): %.3f s\n",
      json_num(end, "cpu_percent"), json_num(end, "cpu_s"), json_num(end, "wall_s"),
      cpu_s(pe.usage));
  const double dp50 = json_num(d.stats, "p50"), dmean = json_num(d.stats, "mean");
  if (argc == 6) {
    std::printf("=== spgd (real daemon, telemetry.state_rate_hz 1000, idle mock) ===\n");
    std::printf(
        "daemon CPU (/proc utime+stime): %.2f %% of one core (%.3f s in %.3f s; schedstat "
        "%.2f %%); %s\n",
        d.cpu_percent, d.cpu_s, d.wall_s, d.cpu_sched_percent, d.daemon.describe().c_str());
    std::printf(
        "received %.0f, %.1f Hz, sequence gaps %.0f; one way us: mean %.1f  p50 %.1f  "
        "p99 %.1f  max %.1f\n",
        json_num(d.stats, "received"), json_num(d.stats, "rate_hz"),
        json_num(d.stats, "sequence_gaps"), dmean, dp50, json_num(d.stats, "p99"),
        json_num(d.stats, "max"));
    std::printf(
        "daemon CPU, 1 kHz state, no subscriber: %.2f %% of one core (%.3f s in %.3f s; "
        "schedstat %.2f %%)\n",
        alone.cpu_percent, alone.cpu_s, alone.wall_s, alone.cpu_sched_percent);
    std::printf(
        "daemon CPU, telemetry off (baseline): %.2f %% of one core (%.3f s in %.3f s; schedstat "
        "%.2f %%)\n",
        off.cpu_percent, off.cpu_s, off.wall_s, off.cpu_sched_percent);
  }
  std::printf("=== ratio (spg one way / ddsperf one way = rtt/2) ===\n");
  for (int m = 0; m < 2; ++m) {
    std::printf(
        "vs ddsperf %-8s  p50 %.2f  mean %.2f   (spg one way p50 / ddsperf rtt p50: %.2f)\n",
        modes[m], p50 / (dp[m].p50_us / 2), mean / (dp[m].mean_us / 2), p50 / dp[m].p50_us);
    if (argc == 6)
      std::printf("  spgd vs ddsperf %-8s  p50 %.2f  mean %.2f\n", modes[m],
                  dp50 / (dp[m].p50_us / 2), dmean / (dp[m].mean_us / 2));
  }
  return c.result();
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench: %s\n", e.what());
  return 2;
}
