#pragma once
// Test harness for the integration suite: temporary directories, child processes spawned with
// posix_spawn and ended only by their own pid, and a running spgd reached through its address file.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace spg::test {

/// A fresh directory under $TMPDIR (or /tmp), removed with its contents on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "spg-test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::string read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, const std::string& text);

/// Outcome of a finished child process.
struct ProcessResult {
  int exit_code = -1;    ///< exit status, or 128 + signal if it was killed
  bool timed_out = false;
  std::string out;       ///< everything it wrote to stdout
  std::string err;       ///< everything it wrote to stderr
};

/// Runs argv[0] (a path) with the given arguments, stdout and stderr captured through files in
/// `scratch`; waits at most `limit`, then SIGKILLs that pid and reports timed_out.
ProcessResult run_process(const std::vector<std::string>& argv,
                          const std::filesystem::path& scratch,
                          std::chrono::seconds limit = std::chrono::seconds(120),
                          const std::vector<std::string>& extra_env = {});

/// A child process owned by the test: spawned with posix_spawn, ended only through its pid
/// (SIGTERM, bounded wait, then SIGKILL). The destructor stops it if still running.
class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& log_file);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// Non-blocking: true while the child has not exited (reaps it if it has).
  bool running();
  /// SIGTERM, wait up to `grace`, then SIGKILL and wait. Returns the exit code (128+sig if killed).
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));
  /// Exit code once reaped, -1 while running.
  int exit_code() const { return exit_code_; }

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

/// Settings a test writes into a per-test spgd config.
struct DaemonOptions {
  /// The driver: section (kind is always mock). The same map builds the in-test truth model.
  std::map<std::string, std::string> driver{
      {"object", "medium"}, {"time_scale", "50"}, {"clock", "stepped"}};
  std::string extra_yaml;  ///< appended verbatim at the top level (e.g. a safety: block)

  static DaemonOptions for_object(const std::string& object, double time_scale = 50.0);
};

/// One spgd process on a free loopback port, with its own storage under `dir`.
class Daemon {
 public:
  /// Writes dir/spgd.yaml and starts spgd; blocks until the address file appears (bounded).
  /// Throws std::runtime_error with the daemon log if it exits or never serves.
  Daemon(const std::filesystem::path& dir, const DaemonOptions& options = {});
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  const std::string& address() const { return address_; }
  pid_t pid() const { return process_ ? process_->pid() : -1; }
  std::string log() const;
  /// Stops the process by its pid; returns its exit code (0 after a clean SIGTERM shutdown).
  int stop();
  /// Starts a new process on the same config and storage (after stop()).
  void restart();

  static std::string config_yaml(const std::filesystem::path& dir, const DaemonOptions& options);

 private:
  void start();
  std::filesystem::path dir_;
  std::filesystem::path address_file_;
  std::filesystem::path log_file_;
  std::string address_;
  std::unique_ptr<ChildProcess> process_;
};

/// Paths filled in by CMake (compile definitions) and the test data folder.
std::string spgd_path();
std::string spgctl_path();
std::filesystem::path data_dir();
std::filesystem::path source_dir();

}  // namespace spg::test
