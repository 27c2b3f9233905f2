#include "spg/test/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "spg/test/files.hpp"

extern char** environ;

namespace spg::test {
namespace fs = std::filesystem;
namespace {

constexpr std::chrono::milliseconds kPoll{10};

std::string name_of(const std::string& entry) { return entry.substr(0, entry.find('=')); }

/// The parent's environment with the overrides applied.
std::vector<std::string> child_env(const std::vector<std::string>& overrides) {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry = *e;
    bool overridden = false;
    for (const auto& o : overrides) overridden = overridden || name_of(o) == name_of(entry);
    if (!overridden) env.push_back(entry);
  }
  for (const auto& o : overrides) {
    if (o.find('=') != std::string::npos) env.push_back(o);
  }
  return env;
}

std::vector<char*> c_array(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

pid_t spawn(std::vector<std::string> argv, const SpawnOptions& o) {
  if (argv.empty()) throw std::invalid_argument("spawn: empty argv");
  if (o.stdout_file.empty()) throw std::invalid_argument("spawn " + argv[0] + ": no stdout file");
  const fs::path& err_file = o.stderr_file.empty() ? o.stdout_file : o.stderr_file;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, o.stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  if (err_file == o.stdout_file) {
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  } else {
    posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
  }
  std::vector<std::string> env = child_env(o.env);
  auto cargv = c_array(argv);
  auto cenv = c_array(env);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, cargv[0], &actions, nullptr, cargv.data(), cenv.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

ExitStatus decode(int status, const rusage& usage) {
  ExitStatus s;
  s.usage = usage;
  if (WIFEXITED(status)) {
    s.exited = true;
    s.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    s.signal = WTERMSIG(status);
  }
  return s;
}

}  // namespace

int ExitStatus::exit_code() const {
  if (exited) return code;
  if (signal != 0) return 128 + signal;
  return -1;
}

std::string ExitStatus::describe() const {
  if (timed_out) return "timed out (killed)";
  if (exited) return "exit " + std::to_string(code);
  if (signal != 0) return std::string("signal ") + ::strsignal(signal);
  return "not reaped";
}

Process::Process(const std::vector<std::string>& argv, const SpawnOptions& options)
    : pid_(spawn(argv, options)) {}

Process::~Process() { stop(); }

Process::Process(Process&& other) noexcept : pid_(other.pid_), status_(other.status_) {
  other.pid_ = -1;
}

Process& Process::operator=(Process&& other) noexcept {
  if (this != &other) {
    stop();
    pid_ = other.pid_;
    status_ = other.status_;
    other.pid_ = -1;
  }
  return *this;
}

bool Process::running() {
  if (pid_ <= 0 || status_) return false;
  int status = 0;
  rusage usage{};
  const pid_t r = ::wait4(pid_, &status, WNOHANG, &usage);
  if (r == pid_) {
    status_ = decode(status, usage);
    return false;
  }
  if (r < 0) {
    status_ = ExitStatus{};  // not our child any more: nothing to wait for
    return false;
  }
  return true;
}

ExitStatus Process::wait(std::chrono::milliseconds limit) {
  const long rounds = static_cast<long>(limit / kPoll) + 1;
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (long i = 0; i < rounds && running(); ++i) {
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(kPoll);
  }
  if (running()) {
    ::kill(pid_, SIGKILL);  // this pid only
    int status = 0;
    rusage usage{};
    ExitStatus s;
    if (::wait4(pid_, &status, 0, &usage) == pid_) s = decode(status, usage);
    s.timed_out = true;
    s.exited = false;
    status_ = s;
  }
  return status_ ? *status_ : ExitStatus{};
}

ExitStatus Process::stop(std::chrono::milliseconds grace) {
  if (running()) ::kill(pid_, SIGTERM);
  return pid_ > 0 ? wait(grace) : ExitStatus{};
}

bool wait_for_text(const fs::path& file, const std::string& text, Process& process,
                   std::chrono::milliseconds limit) {
  const long rounds = static_cast<long>(limit / kPoll) + 1;
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (long i = 0; i < rounds && std::chrono::steady_clock::now() <= deadline; ++i) {
    const bool alive = process.running();  // before reading: its last output counts
    if (read_file_if_present(file).find(text) != std::string::npos) return true;
    if (!alive) return false;
    std::this_thread::sleep_for(kPoll);
  }
  return false;
}

std::string wait_for_address(const fs::path& file, Process& process,
                             std::chrono::milliseconds limit) {
  if (!wait_for_text(file, "\n", process, limit)) return {};
  std::string text = read_file(file);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

ProcessResult run_process(const std::vector<std::string>& argv, const fs::path& scratch,
                          std::chrono::milliseconds limit, const std::vector<std::string>& env) {
  static std::atomic<int> counter{0};
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(++counter);
  SpawnOptions o;
  o.stdout_file = scratch / ("proc-" + tag + ".out");
  o.stderr_file = scratch / ("proc-" + tag + ".err");
  o.env = env;
  Process p(argv, o);
  ProcessResult r;
  r.status = p.wait(limit);
  r.exit_code = r.status.exit_code();
  r.timed_out = r.status.timed_out;
  r.out = read_file_if_present(o.stdout_file);
  r.err = read_file_if_present(o.stderr_file);
  return r;
}

}  // namespace spg::test
