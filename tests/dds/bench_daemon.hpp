#pragma once
// The bench's spgd run: a real daemon publishing state at 1 kHz (idle mock) for a few seconds,
// its CPU from /proc/<pid>/stat and the stream as one subscriber receives it.
#include <cmath>
#include <string>

#include "spg/test/process.hpp"

namespace spg::ddstest {

struct DaemonFigures {
  bool served = false;       ///< spgd wrote its address
  double cpu_s = NAN;        ///< utime + stime over the measured window
  double wall_s = NAN;       ///< the measured window (steady clock)
  double cpu_percent = NAN;  ///< of one core
  /// The same from the scheduler's per-thread account in ns (schedstat; the utime + stime above
  /// come in 10 ms clock ticks, 0.25 % of a core over 4 s)
  double cpu_sched_percent = NAN;
  std::string stats;  ///< spg-telemetry's --stats JSON line of the state stream ("" if none)
  test::ExitStatus daemon, subscriber;
};

/// Runs spgd (state_rate_hz 1000) on `cfg` under `dir` for about warmup_s + window_s.
DaemonFigures run_daemon_1khz(const std::string& spgd, const std::string& client,
                              const std::string& cfg, const std::string& dir, double warmup_s,
                              double window_s);

/// spgd's CPU (idle mock, no subscriber) over window_s after warmup_s: telemetry at 1 kHz
/// (`telemetry` true) or off. Fills served, cpu_s, wall_s, cpu_percent and daemon.
DaemonFigures run_daemon_alone(const std::string& spgd, const std::string& cfg,
                               const std::string& dir, bool telemetry, double warmup_s,
                               double window_s);

}  // namespace spg::ddstest
