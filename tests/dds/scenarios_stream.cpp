// Scenarios with live streams: fan-out to four subscribers, and two grippers on one domain.
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "systest.hpp"

namespace spg::ddstest {

std::vector<std::string> lines_of(const std::string& path, const std::string& topic) {
  std::vector<std::string> out;
  for (const auto& l : read_lines(path)) {
    if (json_str(l, "topic") == topic) {
      out.push_back(l);
    }
  }
  return out;
}

namespace {

std::vector<std::string> subscriber_argv(const Env& env, const std::string& filter) {
  std::vector<std::string> a{env.client, "--config", env.config,   "--topic", "state,event,profile",
                             "--json",   "--stats",  "--duration", "90",      "--idle-timeout",
                             "3"};
  if (!filter.empty()) {
    a.insert(a.end(), {"--gripper-id", filter});
  }
  return a;
}

std::string stats_line(const std::string& path, const std::string& stream) {
  for (const auto& l : lines_of(path, "stats")) {
    if (json_str(l, "stream") == stream) {
      return l;
    }
  }
  return {};
}

std::string end_line(const std::string& path) {
  for (const auto& l : read_lines(path)) {
    if (json_str(l, "phase") == "END") {
      return l;
    }
  }
  return {};
}

/// Checks one operation's events: STARTED, PROGRESS 1..n, COMPLETED, in this order.
bool sweep_events_ok(const std::vector<std::string>& events, const std::string& op, int steps) {
  std::vector<std::string> mine;
  for (const auto& e : events) {
    if (json_str(e, "operation_id") == op) {
      mine.push_back(e);
    }
  }
  if (mine.size() != static_cast<size_t>(steps) + 2) {
    return false;
  }
  if (json_str(mine.front(), "kind") != "EVENT_STARTED") {
    return false;
  }
  if (json_str(mine.back(), "kind") != "EVENT_COMPLETED") {
    return false;
  }
  for (int k = 1; k <= steps; ++k) {
    const auto& e = mine[static_cast<size_t>(k)];
    if (json_str(e, "kind") != "EVENT_PROGRESS" || json_num(e, "step") != k ||
        json_num(e, "step_count") != steps) {
      return false;
    }
  }
  return true;
}

}  // namespace

int fanout(const Env& env) {
  Checker c("fanout");
  const int steps = 10;
  const std::string pub_out = env.dir + "/pub.out";
  const pid_t pub = spawn({env.testpub,
                           "--config",
                           env.config,
                           "--gripper-id",
                           "gripper-A",
                           "--operation-id",
                           "op-fanout",
                           "--rate",
                           "100",
                           "--wait-subscribers",
                           "4",
                           "--wait-timeout",
                           "60",
                           "--warmup",
                           "1",
                           "--sweeps",
                           "1",
                           "--steps",
                           std::to_string(steps),
                           "--sweep-duration",
                           "5",
                           "--linger",
                           "1"},
                          env.config, pub_out, env.dir + "/pub.err");
  std::vector<pid_t> subs;
  for (int i = 0; i < 4; ++i) {
    const std::string base = env.dir + "/sub" + std::to_string(i);
    subs.push_back(spawn(subscriber_argv(env, ""), env.config, base + ".out", base + ".err"));
  }
  const ChildExit pe = wait_child(pub, 100);
  c.check(pe.exited && pe.code == 0, "test publisher ended cleanly: " + describe(pe));
  const std::string end = end_line(pub_out);
  const double sensing = json_num(end, "sensing_states");
  const double events = json_num(end, "events");
  std::printf("publisher: %s\n", end.c_str());
  c.check(sensing > 0 && events == steps + 2 && json_num(end, "profiles") == 1,
          "publisher played the sweep (sensing states, 12 events, 1 profile)");
  for (int i = 0; i < 4; ++i) {
    const std::string out = env.dir + "/sub" + std::to_string(i) + ".out";
    const std::string who = "subscriber " + std::to_string(i) + ": ";
    const ChildExit se = wait_child(subs[static_cast<size_t>(i)], 100);
    c.check(se.exited && se.code == 0, who + "ended by itself: " + describe(se));
    uint64_t n = 0, lo = UINT64_MAX, hi = 0;
    for (const auto& l : lines_of(out, "state")) {
      if (json_str(l, "state") == "STATE_SENSING" && json_str(l, "operation_id") == "op-fanout") {
        const auto seq = static_cast<uint64_t>(json_num(l, "sequence_number"));
        ++n;
        lo = std::min(lo, seq);
        hi = std::max(hi, seq);
      }
    }
    c.check(static_cast<double>(n) == sensing,
            who + "received every sensing state sample: " + std::to_string(n) + " of " +
                std::to_string(static_cast<uint64_t>(sensing)));
    c.check(n > 0 && hi - lo + 1 == n, who + "sensing samples have contiguous sequence numbers");
    const std::string st = stats_line(out, "state");
    c.check(json_num(st, "sequence_gaps") == 0 && json_num(st, "missing") == 0 &&
                json_num(st, "reordered") == 0 && json_num(st, "received") > 0,
            who + "--stats reports no sequence gap");
    std::printf("  %s state %g samples, %.1f Hz, latency us p50 %.1f p99 %.1f max %.1f\n",
                who.c_str(), json_num(st, "received"), json_num(st, "rate_hz"), json_num(st, "p50"),
                json_num(st, "p99"), json_num(st, "max"));
    c.check(sweep_events_ok(lines_of(out, "event"), "op-fanout", steps),
            who + "saw STARTED, PROGRESS 1..10 of 10, COMPLETED in order");
    const auto profiles = lines_of(out, "profile");
    c.check(profiles.size() == 1 && json_str(profiles[0], "profile_id") == "op-fanout-profile" &&
                json_str(profiles[0], "classification") == "tube_B",
            who + "saw the sweep's profile once");
  }
  return c.result();
}

int two_grippers(const Env& env) {
  Checker c("two-grippers");
  std::vector<pid_t> pubs;
  for (const std::string g : {"A", "B"}) {
    pubs.push_back(spawn({env.testpub,
                          "--config",
                          env.config,
                          "--gripper-id",
                          "gripper-" + g,
                          "--operation-id",
                          "op-" + g,
                          "--wait-subscribers",
                          "2",
                          "--wait-timeout",
                          "60",
                          "--warmup",
                          "1",
                          "--sweeps",
                          "1",
                          "--steps",
                          "2",
                          "--sweep-duration",
                          "1",
                          "--linger",
                          "1"},
                         env.config, env.dir + "/pub" + g + ".out", env.dir + "/pub" + g + ".err"));
  }
  const pid_t only_a =
      spawn(subscriber_argv(env, "gripper-A"), env.config, env.dir + "/a.out", env.dir + "/a.err");
  const pid_t all =
      spawn(subscriber_argv(env, ""), env.config, env.dir + "/all.out", env.dir + "/all.err");
  for (const pid_t p : pubs) {
    const ChildExit e = wait_child(p, 100);
    c.check(e.exited && e.code == 0, "publisher ended cleanly: " + describe(e));
  }
  const ChildExit ea = wait_child(only_a, 100), eall = wait_child(all, 100);
  c.check(ea.exited && ea.code == 0, "filtered subscriber ended by itself: " + describe(ea));
  c.check(eall.exited && eall.code == 0,
          "unfiltered subscriber ended by itself: " + describe(eall));

  // Filtered by key: only gripper-A on every topic.
  std::map<std::string, std::set<std::string>> ids_a, ids_all;
  for (const std::string t : {"state", "event", "profile"}) {
    for (const auto& l : lines_of(env.dir + "/a.out", t)) {
      ids_a[t].insert(json_str(l, "gripper_id"));
    }
    for (const auto& l : lines_of(env.dir + "/all.out", t)) {
      ids_all[t].insert(json_str(l, "gripper_id"));
    }
    c.check(ids_a[t] == std::set<std::string>{"gripper-A"},
            "--gripper-id gripper-A: " + t + " samples of gripper-A only");
    c.check(ids_all[t] == std::set<std::string>({"gripper-A", "gripper-B"}),
            "no filter: " + t + " samples of both grippers");
  }
  c.check(sweep_events_ok(lines_of(env.dir + "/a.out", "event"), "op-A", 2),
          "filtered subscriber saw gripper-A's sweep events");
  const auto all_events = lines_of(env.dir + "/all.out", "event");
  c.check(sweep_events_ok(all_events, "op-A", 2) && sweep_events_ok(all_events, "op-B", 2),
          "unfiltered subscriber saw both sweeps' events");
  // Per-key sequences: each gripper's own numbering, contiguous, never interleaved.
  std::map<std::string, uint64_t> last;
  bool contiguous = true;
  for (const auto& l : lines_of(env.dir + "/all.out", "state")) {
    const auto seq = static_cast<uint64_t>(json_num(l, "sequence_number"));
    auto it = last.find(json_str(l, "gripper_id"));
    if (it != last.end() && seq != it->second + 1) {
      contiguous = false;
    }
    last[json_str(l, "gripper_id")] = seq;
  }
  c.check(last.size() == 2 && contiguous, "each gripper's state sequence is contiguous by key");
  const std::string st = stats_line(env.dir + "/all.out", "state");
  c.check(json_num(st, "instances") == 2 && json_num(st, "sequence_gaps") == 0 &&
              json_num(st, "reordered") == 0,
          "--stats: 2 instances, no gaps, nothing reordered");
  return c.result();
}

}  // namespace spg::ddstest
