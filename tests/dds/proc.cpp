#include "proc.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace spg::ddstest {

pid_t spawn(const std::vector<std::string>& argv, const std::string& dds_config,
            const std::string& out_path, const std::string& err_path) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "CYCLONEDDS_URI=", 15) != 0) {
      env.emplace_back(*e);
    }
  }
  if (!dds_config.empty()) {
    env.push_back("CYCLONEDDS_URI=file://" + dds_config);
  }
  std::vector<char*> cargv, cenv;
  for (const auto& a : argv) {
    cargv.push_back(const_cast<char*>(a.c_str()));
  }
  cargv.push_back(nullptr);
  for (const auto& e : env) {
    cenv.push_back(const_cast<char*>(e.c_str()));
  }
  cenv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, cargv[0], &fa, nullptr, cargv.data(), cenv.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    std::fprintf(stderr, "spawn %s: %s\n", cargv[0], std::strerror(rc));
    return -1;
  }
  return pid;
}

ChildExit wait_child(pid_t pid, double timeout_s) {
  ChildExit r;
  if (pid <= 0) {
    return r;
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (true) {
    const pid_t got = wait4(pid, &status, WNOHANG, &r.usage);
    if (got == pid) {
      break;
    }
    if (got < 0) {
      return r;
    }
    if (std::chrono::steady_clock::now() > end) {
      r.timed_out = true;
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &r.usage);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (WIFEXITED(status)) {
    r.exited = !r.timed_out;
    r.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
  }
  return r;
}

bool wait_for_text(const std::string& path, const std::string& text, pid_t pid, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (read_text(path).find(text) != std::string::npos) {
      return true;
    }
    if (kill(pid, 0) != 0) {
      return read_text(path).find(text) != std::string::npos;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::string make_config(const std::string& template_path, const std::string& tag,
                        const std::string& dir) {
  std::string xml = read_text(template_path);
  const std::string anchor = "<Discovery>";
  const size_t root = xml.find("<CycloneDDS");  // after the leading comments
  const size_t at = root == std::string::npos ? root : xml.find(anchor, root);
  if (at == std::string::npos) {
    return {};
  }
  xml.insert(at + anchor.size(), "<Tag>" + tag + "</Tag>");
  std::string path = dir + "/cyclonedds-" + tag + ".xml";
  write_text(path, xml);
  return path;
}

std::string unique_tag(const std::string& prefix) {
  const auto t = std::chrono::system_clock::now().time_since_epoch();
  return prefix + "-" + std::to_string(getpid()) + "-" +
         std::to_string(std::chrono::duration_cast<std::chrono::microseconds>(t).count());
}

std::string make_dir(const std::string& base, const std::string& prefix) {
  std::string templ = base + "/" + prefix + "-XXXXXX";
  if (mkdtemp(templ.data()) == nullptr) {
    return {};
  }
  return templ;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> read_lines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    out.push_back(line);
  }
  return out;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string json_str(const std::string& line, const std::string& key) {
  const std::string k = "\"" + key + "\":\"";
  const size_t at = line.find(k);
  if (at == std::string::npos) {
    return {};
  }
  const size_t end = line.find('"', at + k.size());
  return line.substr(at + k.size(), end - at - k.size());
}

double json_num(const std::string& line, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const size_t at = line.find(k);
  if (at == std::string::npos) {
    return std::nan("");
  }
  char* end = nullptr;
  const double v = std::strtod(line.c_str() + at + k.size(), &end);
  return end == line.c_str() + at + k.size() ? std::nan("") : v;
}

bool Checker::check(bool ok, const std::string& what) {
  std::printf("%s [%s] %s\n", ok ? "ok  " : "FAIL", test_.c_str(), what.c_str());
  std::fflush(stdout);
  (ok ? passed_ : failed_) += 1;
  return ok;
}

int Checker::result() const {
  std::printf("[%s] %d checks passed, %d failed\n", test_.c_str(), passed_, failed_);
  return failed_ == 0 && passed_ > 0 ? 0 : 1;
}

std::string describe(const ChildExit& e) {
  if (e.timed_out) {
    return "timed out (killed)";
  }
  if (e.exited) {
    return "exit " + std::to_string(e.code);
  }
  if (e.signal != 0) {
    return std::string("signal ") + strsignal(e.signal);
  }
  return "not reaped";
}

}  // namespace spg::ddstest
