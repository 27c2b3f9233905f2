// Two real spgd processes with different gripper ids on one domain (same per-test discovery tag)
// are told apart by key: a subscriber filtered by one id sees only that id, an unfiltered one sees
// both, each id with its own contiguous sequence numbers.
#include <signal.h>
#include <unistd.h>

#include <map>
#include <set>

#include "systest.hpp"

namespace spg::ddstest {

namespace {

struct Daemon {
  std::string id;
  pid_t pid = -1;
  std::string address;
};

/// Starts spgd `id` with its own files under env.dir; pid -1 / empty address if it failed.
Daemon start(const Env& env, const std::string& id) {
  Daemon d;
  d.id = id;
  const std::string base = env.dir + "/" + id;
  write_text(base + ".yaml", "listen: 127.0.0.1:0\ngripper_id: " + id +
                                 "\nstorage:\n  path: \":memory:\"\n"
                                 "driver:\n  kind: mock\n  object: medium\n  time_scale: 20\n"
                                 "telemetry:\n  enabled: true\n  domain_id: 0\n  config: " +
                                 env.config + "\n  state_rate_hz: 100\n");
  d.pid = spawn({env.spgd, "--config", base + ".yaml", "--address-file", base + ".address"},
                env.config, base + ".out", base + ".err");
  if (d.pid > 0 && wait_for_text(base + ".address", "\n", d.pid, 60)) {
    d.address = read_text(base + ".address");
    d.address.pop_back();
  }
  return d;
}

/// SIGTERM to this pid only, then wait_child's bound (SIGKILL of the same pid past it).
ChildExit stop(const Daemon& d) {
  if (d.pid <= 0) return ChildExit{};
  kill(d.pid, SIGTERM);
  return wait_child(d.pid, 30);
}

std::vector<std::string> sub_argv(const Env& env, const std::string& filter) {
  std::vector<std::string> a{env.client, "--config",   env.config, "--topic", "state",
                             "--json",   "--stats",    "--duration", "60",    "--idle-timeout",
                             "3"};
  if (!filter.empty()) a.insert(a.end(), {"--gripper-id", filter});
  return a;
}

/// Per-id state samples; false in *contiguous when one id's sequence skips or goes back.
std::map<std::string, size_t> ids_of(const std::string& out, bool* contiguous) {
  std::map<std::string, size_t> count;
  std::map<std::string, double> last;
  *contiguous = true;
  for (const auto& l : lines_of(out, "state")) {
    const std::string id = json_str(l, "gripper_id");
    const double seq = json_num(l, "sequence_number");
    const auto it = last.find(id);
    if (it != last.end() && seq != it->second + 1) *contiguous = false;
    last[id] = seq;
    ++count[id];
  }
  return count;
}

std::string summary(const std::map<std::string, size_t>& ids) {
  std::string s;
  for (const auto& [id, n] : ids) s += " " + id + "=" + std::to_string(n);
  return s;
}

}  // namespace

int two_daemons(const Env& env) {
  Checker c("daemon-two");
  const Daemon a = start(env, "spg-two-a"), b = start(env, "spg-two-b");
  c.check(!a.address.empty() && !b.address.empty(),
          "both spgd serve gRPC: " + a.address + ", " + b.address);
  const std::string only_out = env.dir + "/only-a.out", all_out = env.dir + "/all.out";
  const pid_t only = spawn(sub_argv(env, a.id), env.config, only_out, env.dir + "/only-a.err");
  const pid_t all = spawn(sub_argv(env, ""), env.config, all_out, env.dir + "/all.err");
  const bool a_seen = wait_for_text(all_out, "\"gripper_id\":\"" + a.id + "\"", all, 60);
  const bool b_seen = wait_for_text(all_out, "\"gripper_id\":\"" + b.id + "\"", all, 60);
  c.check(a_seen && b_seen, "the unfiltered subscriber receives both daemons");
  c.check(wait_for_text(only_out, "\"topic\":\"state\"", only, 60),
          "the filtered subscriber receives state");
  sleep(2);  // both streams for a while
  const ChildExit ea = stop(a), eb = stop(b);
  c.check(ea.exited && ea.code == 0, a.id + " stopped cleanly: " + describe(ea));
  c.check(eb.exited && eb.code == 0, b.id + " stopped cleanly: " + describe(eb));
  const ChildExit eo = wait_child(only, 60), eall = wait_child(all, 60);
  c.check(eo.exited && eo.code == 0, "filtered subscriber ended by itself: " + describe(eo));
  c.check(eall.exited && eall.code == 0, "unfiltered subscriber ended by itself: " + describe(eall));

  bool only_contiguous = false, all_contiguous = false;
  const auto only_ids = ids_of(only_out, &only_contiguous);
  const auto all_ids = ids_of(all_out, &all_contiguous);
  c.check(only_ids.size() == 1 && only_ids.count(a.id) == 1,
          "--gripper-id " + a.id + ": its samples only:" + summary(only_ids));
  c.check(all_ids.size() == 2 && all_ids.count(a.id) == 1 && all_ids.count(b.id) == 1,
          "no filter: samples of both daemons:" + summary(all_ids));
  c.check(only_contiguous, "filtered: contiguous sequence");
  c.check(all_contiguous, "unfiltered: each id's sequence contiguous by key");
  return c.result();
}

}  // namespace spg::ddstest
