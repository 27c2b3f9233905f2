#pragma once
// Helpers of the DDS test drivers: spawn children with posix_spawn, reap them by pid within a
// bound, per-test Cyclone DDS configs with their own discovery tag, and flat JSON-line fields.
#include <sys/resource.h>
#include <sys/types.h>

#include <string>
#include <vector>

namespace spg::ddstest {

struct ChildExit {
  bool exited = false;  ///< normal exit (code valid)
  int code = -1;
  int signal = 0;          ///< killed by this signal
  bool timed_out = false;  ///< did not end within the bound: SIGKILLed by us
  rusage usage{};
};

/// Starts argv[0] with stdout/stderr to files and CYCLONEDDS_URI=file://<dds_config> in its
/// environment (only in the child's). Returns the pid, or -1.
pid_t spawn(const std::vector<std::string>& argv, const std::string& dds_config,
            const std::string& out_path, const std::string& err_path);
/// Waits for this pid at most timeout_s; past it, SIGKILLs and reaps it.
ChildExit wait_child(pid_t pid, double timeout_s);
/// Waits until `path` contains `text` or the pid ended or timeout_s passed.
bool wait_for_text(const std::string& path, const std::string& text, pid_t pid, double timeout_s);

/// A copy of the shipped loopback config with <Discovery><Tag>tag</Tag> added; returns its path.
std::string make_config(const std::string& template_path, const std::string& tag,
                        const std::string& dir);
/// A unique tag: prefix-pid-time.
std::string unique_tag(const std::string& prefix);
/// mkdtemp under `base`.
std::string make_dir(const std::string& base, const std::string& prefix);

std::string read_text(const std::string& path);
std::vector<std::string> read_lines(const std::string& path);
void write_text(const std::string& path, const std::string& text);

/// First top-level occurrence of "key": in a JSON line; "" / NaN if absent.
std::string json_str(const std::string& line, const std::string& key);
double json_num(const std::string& line, const std::string& key);

/// Prints and counts a failed check.
class Checker {
 public:
  explicit Checker(std::string test) : test_(std::move(test)) {}
  bool check(bool ok, const std::string& what);
  int result() const;  ///< 0 if every check passed
 private:
  std::string test_;
  int failed_ = 0, passed_ = 0;
};

std::string describe(const ChildExit& e);

}  // namespace spg::ddstest
