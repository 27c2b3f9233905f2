#pragma once
// Shared by the benches of tests/bench: the baseline echo server and spgd as processes, a client
// call timer, percentiles, a process's CPU time, and the figures table every bench prints.
// Benches print figures and ratios against the baseline run in the same invocation; they fail
// only when a process or call fails, never on a time.
#include <sys/types.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "spg/test/process.hpp"

namespace spg::bench {

using Clock = std::chrono::steady_clock;

/// Microseconds between two instants.
inline double us_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

/// The q-quantile (0..1) of the values (nearest rank); NaN when empty.
double quantile(std::vector<double> v, double q);
inline double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

/// utime + stime of a running process (all its threads, also the ended ones), in seconds.
double process_cpu_s(pid_t pid);

/// The echo baseline (spg-bench-echo) as a child process on a free loopback port.
class EchoServer {
 public:
  EchoServer(const std::filesystem::path& dir, const std::string& echo_path);
  ~EchoServer();
  const std::string& address() const { return address_; }
  pid_t pid() const { return process_->pid(); }
  test::Process& process() { return *process_; }

 private:
  std::unique_ptr<test::Process> process_;
  std::string address_;
};

#ifdef SPG_BENCH_ECHO
/// Path of spg-bench-echo (compile definition of the benches that run it).
inline std::string echo_server_path() { return SPG_BENCH_ECHO; }
#endif

/// Prints a table row "| work | spg | baseline | ratio | goal |" and keeps it for the summary.
class Table {
 public:
  void row(const std::string& work, const std::string& spg, const std::string& baseline,
           double ratio, const std::string& goal);
  void print() const;
  /// Fails the bench (exit code 1) with a message: a process or call failed.
  void fail(const std::string& what);
  int exit_code() const { return failed_ ? 1 : 0; }

 private:
  std::vector<std::string> rows_;
  bool failed_ = false;
};

/// printf into a std::string.
std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));

/// Common options: --quick (the suite's brief run), --work DIR.
struct CommonArgs {
  bool quick = false;
  std::filesystem::path work = std::filesystem::temp_directory_path();
  std::vector<std::string> rest;  ///< the other arguments, in order
};
CommonArgs parse_common(int argc, char** argv);

}  // namespace spg::bench
