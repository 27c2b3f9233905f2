#include "harness.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace spg::test {
namespace fs = std::filesystem;
namespace {

constexpr std::chrono::milliseconds kPoll{20};

int decode_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

/// Waits for `pid` at most `limit`; returns the exit code or -1 if it is still running.
int wait_bounded(pid_t pid, std::chrono::milliseconds limit) {
  const auto rounds = limit / kPoll + 1;
  for (long i = 0; i < rounds; ++i) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return decode_status(status);
    if (r < 0) return -1;
    std::this_thread::sleep_for(kPoll);
  }
  return -1;
}

int kill_and_reap(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  if (::waitpid(pid, &status, 0) == pid) return decode_status(status);
  return 128 + SIGKILL;
}

std::vector<char*> c_argv(std::vector<std::string>& args) {
  std::vector<char*> out;
  for (auto& a : args) out.push_back(a.data());
  out.push_back(nullptr);
  return out;
}

pid_t spawn(std::vector<std::string> argv, const fs::path& out_file, const fs::path& err_file,
            std::vector<std::string> env) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  if (err_file == out_file) {
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  } else {
    posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  for (char** e = environ; e && *e; ++e) env.emplace_back(*e);
  auto cargs = c_argv(argv);
  auto cenv = c_argv(env);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, cargs[0], &actions, nullptr, cargs.data(), cenv.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("posix_spawn " + argv[0] + ": " + std::to_string(rc));
  return pid;
}

}  // namespace

TempDir::TempDir(const std::string& prefix) {
  const char* base = std::getenv("TMPDIR");
  fs::path root = base && *base ? fs::path(base) : fs::temp_directory_path();
  std::random_device rd;
  for (int i = 0; i < 100; ++i) {
    fs::path p = root / (prefix + "-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    if (fs::create_directory(p)) {
      path_ = p;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary directory under " + root.string());
}

TempDir::~TempDir() {
  std::error_code ec;
  if (!std::getenv("SPG_TEST_KEEP")) fs::remove_all(path_, ec);
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

ProcessResult run_process(const std::vector<std::string>& argv, const fs::path& scratch,
                          std::chrono::seconds limit, const std::vector<std::string>& extra_env) {
  static int counter = 0;
  const std::string tag = std::to_string(++counter);
  const fs::path out_file = scratch / ("proc-" + tag + ".out");
  const fs::path err_file = scratch / ("proc-" + tag + ".err");
  const pid_t pid = spawn(argv, out_file, err_file, extra_env);
  ProcessResult result;
  result.exit_code = wait_bounded(pid, limit);
  if (result.exit_code < 0) {
    result.timed_out = true;
    result.exit_code = kill_and_reap(pid);
  }
  result.out = read_file(out_file);
  result.err = read_file(err_file);
  return result;
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const fs::path& log_file)
    : pid_(spawn(argv, log_file, log_file, {})) {}

ChildProcess::~ChildProcess() { stop(); }

bool ChildProcess::running() {
  if (exit_code_ >= 0 || pid_ <= 0) return false;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == pid_) {
    exit_code_ = decode_status(status);
    return false;
  }
  return true;
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  if (!running()) return exit_code_;
  ::kill(pid_, SIGTERM);
  exit_code_ = wait_bounded(pid_, grace);
  if (exit_code_ < 0) exit_code_ = kill_and_reap(pid_);
  return exit_code_;
}

DaemonOptions DaemonOptions::for_object(const std::string& object, double time_scale) {
  DaemonOptions o;
  o.driver["object"] = object;
  std::ostringstream ts;
  ts << time_scale;
  o.driver["time_scale"] = ts.str();
  return o;
}

std::string Daemon::config_yaml(const fs::path& dir, const DaemonOptions& o) {
  std::ostringstream y;
  y << "listen: 127.0.0.1:0\n"
    << "gripper_id: test-gripper\n"
    << "storage:\n  path: " << (dir / "spg.db").string() << "\n"
    << "driver:\n  kind: mock\n";
  for (const auto& kv : o.driver) y << "  " << kv.first << ": " << kv.second << "\n";
  y << "telemetry:\n  enabled: false\n"
    << "log:\n  level: info\n"
    << o.extra_yaml;
  return y.str();
}

Daemon::Daemon(const fs::path& dir, const DaemonOptions& options)
    : dir_(dir), address_file_(dir / "spgd.address"), log_file_(dir / "spgd.log") {
  write_file(dir / "spgd.yaml", config_yaml(dir, options));
  start();
}

Daemon::~Daemon() { stop(); }

std::string Daemon::log() const { return read_file(log_file_); }

void Daemon::start() {
  std::error_code ec;
  fs::remove(address_file_, ec);
  process_ = std::make_unique<ChildProcess>(
      std::vector<std::string>{spgd_path(), "--config", (dir_ / "spgd.yaml").string(),
                               "--address-file", address_file_.string()},
      log_file_);
  // Bounded wait for the address file: 30 s in 20 ms polls.
  for (int i = 0; i < 1500; ++i) {
    if (!process_->running()) {
      throw std::runtime_error("spgd exited with " + std::to_string(process_->exit_code()) +
                               " before serving:\n" + log());
    }
    std::string text = read_file(address_file_);
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    if (!text.empty() && text.find(':') != std::string::npos && text.back() != ':') {
      address_ = text;
      return;
    }
    std::this_thread::sleep_for(kPoll);
  }
  process_->stop();
  throw std::runtime_error("spgd did not write its address file:\n" + log());
}

int Daemon::stop() { return process_ ? process_->stop() : -1; }

void Daemon::restart() {
  stop();
  start();
}

std::string spgd_path() { return SPG_TEST_SPGD; }
std::string spgctl_path() { return SPG_TEST_SPGCTL; }
fs::path data_dir() { return SPG_TEST_DATA_DIR; }
fs::path source_dir() { return SPG_TEST_SOURCE_DIR; }

}  // namespace spg::test
