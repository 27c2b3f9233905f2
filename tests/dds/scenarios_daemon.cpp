// Scenarios with the real spgd (registered only when spgd and spgctl are built): the daemon's
// sweep appears on DDS, and a bad DDS config is reported while the gRPC API stays up.
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "systest.hpp"

namespace spg::ddstest {

namespace {

const char* kGripper = "spg-dds-daemon";

std::string daemon_yaml(const std::string& dds_config) {
  return std::string("listen: 127.0.0.1:0\n") + "gripper_id: " + kGripper +
         "\n"
         "storage:\n  path: \":memory:\"\n"
         "driver:\n  kind: mock\n  object: medium\n  time_scale: 20\n"
         "telemetry:\n  enabled: true\n  domain_id: 0\n  config: " +
         dds_config + "\n  state_rate_hz: 100\n";
}

/// Starts spgd on `yaml`; returns its pid and its address (empty if it never served).
pid_t start_daemon(const Env& env, const std::string& yaml, std::string* address) {
  const std::string cfg = env.dir + "/spgd.yaml", addr = env.dir + "/address";
  write_text(cfg, yaml);
  const pid_t pid = spawn({env.spgd, "--config", cfg, "--address-file", addr}, env.config,
                          env.dir + "/spgd.out", env.dir + "/spgd.err");
  if (wait_for_text(addr, "\n", pid, 60)) {
    *address = read_text(addr);
    address->pop_back();
  }
  return pid;
}

ChildExit stop_daemon(pid_t pid) {
  if (pid <= 0) return ChildExit{};  // never kill(-1)
  kill(pid, SIGTERM);
  return wait_child(pid, 60);
}

}  // namespace

int daemon_sweep(const Env& env) {
  Checker c("daemon-sweep");
  std::string address;
  const pid_t spgd = start_daemon(env, daemon_yaml(env.config), &address);
  c.check(!address.empty(), "spgd serves gRPC on " + address);
  const std::string out = env.dir + "/sub.out";
  const pid_t sub =
      spawn({env.client, "--config", env.config, "--topic", "state,event,profile", "--gripper-id",
             kGripper, "--json", "--stats", "--duration", "180", "--idle-timeout", "3"},
            env.config, out, env.dir + "/sub.err");
  c.check(wait_for_text(out, "\"topic\":\"state\"", sub, 60), "subscriber receives spgd's state");
  const ChildExit se = wait_child(spawn({env.spgctl, "--address", address, "--timeout", "120",
                                         "sense", "--pressures", "0,20,40,60,80,100"},
                                        "", env.dir + "/sense.out", env.dir + "/sense.err"),
                                  150);
  c.check(se.exited && se.code == 0, "spgctl sense ran the sweep: " + describe(se));
  const ChildExit de = stop_daemon(spgd);
  c.check(de.exited && de.code == 0, "spgd stopped cleanly: " + describe(de));
  const ChildExit sube = wait_child(sub, 60);
  c.check(sube.exited && sube.code == 0, "subscriber ended by itself: " + describe(sube));

  std::string op;
  for (const auto& l : lines_of(out, "event")) {
    if (json_str(l, "kind") == "EVENT_STARTED") op = json_str(l, "operation_id");
  }
  c.check(!op.empty(), "a STARTED event with an operation id: " + op);
  std::vector<std::string> kinds;
  for (const auto& l : lines_of(out, "event")) {
    if (json_str(l, "operation_id") == op) kinds.push_back(json_str(l, "kind"));
  }
  c.check(
      kinds.size() >= 3 && kinds.front() == "EVENT_STARTED" && kinds.back() == "EVENT_COMPLETED" &&
          kinds[1] == "EVENT_PROGRESS",
      "the sweep's events: STARTED, PROGRESS..., COMPLETED (" + std::to_string(kinds.size()) + ")");
  size_t sensing = 0;
  for (const auto& l : lines_of(out, "state")) {
    sensing += json_str(l, "operation_id") == op && json_str(l, "state") != "STATE_IDLE" ? 1 : 0;
  }
  c.check(sensing > 0, "state samples carry the running operation: " + std::to_string(sensing));
  // The controller's latest tip measurement: valid deflections in the SPA's range (0..12 mm, with
  // the vision's noise of the 0 kPa step, 0.2 mm) and a finite positive model force once
  // pressurised; after the final vent, unknown again. The sweep does not report a commanded
  // pressure, hence the measured one.
  size_t measured = 0;
  double max_mm = 0.0, max_force = 0.0;
  std::string implausible;  // the first valid sample out of range
  const auto states = lines_of(out, "state");
  for (const auto& l : states) {
    const bool valid = l.find("\"left_deflection_valid\":true") != std::string::npos &&
                       l.find("\"right_deflection_valid\":true") != std::string::npos;
    const double left = json_num(l, "left_deflection_mm"), right = json_num(l, "right_deflection_mm");
    const double force = json_num(l, "estimated_force_n");
    if (!valid || !(json_num(l, "measured_pressure_kpa") > 0)) continue;
    if (!(left >= -0.2 && left <= 12 && right >= -0.2 && right <= 12)) {
      if (implausible.empty()) implausible = l;
      continue;
    }
    max_mm = std::max({max_mm, left, right});
    if (std::isfinite(force) && force > 0) {
      ++measured;
      max_force = std::max(max_force, force);
    }
  }
  c.check(implausible.empty(), "valid deflections within 0..12 mm " + implausible);
  c.check(measured > 0, "state samples with valid deflections and a positive force: " +
                            std::to_string(measured) + " (max " + std::to_string(max_mm) +
                            " mm, " + std::to_string(max_force) + " N)");
  c.check(!states.empty() && states.back().find("\"left_deflection_valid\":false") !=
                                 std::string::npos,
          "after the vent the deflection is unknown");
  const auto profiles = lines_of(out, "profile");
  c.check(profiles.size() == 1 && json_str(profiles[0], "gripper_id") == kGripper &&
              !json_str(profiles[0], "profile_id").empty(),
          "the sweep's profile, once");
  const std::string st = [&] {
    for (const auto& l : lines_of(out, "stats")) {
      if (json_str(l, "stream") == "state") return l;
    }
    return std::string();
  }();
  c.check(json_num(st, "sequence_gaps") == 0 && json_num(st, "received") > 0,
          "state stream without sequence gap");
  std::printf("  state %g samples, %.1f Hz, latency us p50 %.1f p99 %.1f\n",
              json_num(st, "received"), json_num(st, "rate_hz"), json_num(st, "p50"),
              json_num(st, "p99"));
  return c.result();
}

int daemon_bad_dds(const Env& env) {
  Checker c("daemon-bad-dds");
  const std::string missing = env.dir + "/no-such-cyclonedds.xml";
  std::string address;
  const pid_t spgd = start_daemon(env, daemon_yaml(missing), &address);
  c.check(!address.empty(), "spgd serves gRPC despite the bad DDS config: " + address);
  const ChildExit st =
      wait_child(spawn({env.spgctl, "--address", address, "--timeout", "20", "state"}, "",
                       env.dir + "/state.out", env.dir + "/state.err"),
                 60);
  c.check(st.exited && st.code == 0, "GetState answers: " + describe(st));
  const ChildExit de = stop_daemon(spgd);
  c.check(de.exited && de.code == 0, "spgd stopped cleanly: " + describe(de));
  const std::string log = read_text(env.dir + "/spgd.out") + read_text(env.dir + "/spgd.err");
  c.check(log.find(missing) != std::string::npos, "spgd reported the DDS failure with the path");
  return c.result();
}

}  // namespace spg::ddstest
