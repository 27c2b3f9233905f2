// Scenarios: a late joiner gets the latest profile and recent events; bad configs are reported.
#include <signal.h>

#include <cstdio>

#include "systest.hpp"

namespace spg::ddstest {

int late_joiner(const Env& env) {
  Checker c("late-joiner");
  const std::string pub_out = env.dir + "/pub.out";
  // Two sweeps of 3 steps: 2 x 5 events (<= the 32 kept), 2 profiles of which the latest counts.
  const pid_t pub = spawn({env.testpub, "--config", env.config, "--gripper-id", "gripper-L",
                           "--operation-id", "op-late", "--warmup", "0.2", "--sweeps", "2",
                           "--steps", "3", "--sweep-duration", "0.3", "--linger", "60"},
                          env.config, pub_out, env.dir + "/pub.err");
  const bool played = wait_for_text(pub_out, "PLAY_DONE", pub, 60);
  c.check(played, "publisher played both sweeps before the subscriber started");
  const std::string out = env.dir + "/late.out";
  const pid_t sub = spawn({env.client, "--config", env.config, "--topic", "profile,event", "--json",
                           "--count", "11", "--duration", "30"},
                          env.config, out, env.dir + "/late.err");
  const ChildExit se = wait_child(sub, 60);
  c.check(se.exited && se.code == 0, "late subscriber got its 11 samples: " + describe(se));
  kill(pub, SIGTERM);  // ends the linger phase; the publisher stops by itself
  const ChildExit pe = wait_child(pub, 30);
  c.check(pe.exited && pe.code == 0, "publisher ended cleanly on SIGTERM: " + describe(pe));

  const auto profiles = lines_of(out, "profile");
  c.check(profiles.size() == 1,
          "exactly one profile (the latest): " + std::to_string(profiles.size()));
  c.check(!profiles.empty() && json_str(profiles[0], "profile_id") == "op-late-2-profile" &&
              json_num(profiles[0], "sequence_number") == 2,
          "it is the second sweep's profile (op-late-2-profile, sequence 2)");
  const auto events = lines_of(out, "event");
  bool in_order = events.size() == 10;
  for (size_t i = 0; in_order && i < events.size(); ++i) {
    in_order = json_num(events[i], "sequence_number") == static_cast<double>(i + 1);
  }
  c.check(in_order,
          "all 10 recent events, sequence 1..10 in order: got " + std::to_string(events.size()));
  c.check(!events.empty() && json_str(events.front(), "kind") == "EVENT_STARTED" &&
              json_str(events.front(), "operation_id") == "op-late-1" &&
              json_str(events.back(), "kind") == "EVENT_COMPLETED" &&
              json_str(events.back(), "operation_id") == "op-late-2",
          "from op-late-1 STARTED to op-late-2 COMPLETED");
  return c.result();
}

namespace {

/// Runs a program that must fail: exit 2 (reported), not a signal, with `expect` on stderr.
void expect_reported(Checker& c, const Env& env, const std::string& name,
                     const std::vector<std::string>& argv, const std::string& expect) {
  const std::string err = env.dir + "/" + name + ".err";
  const ChildExit e = wait_child(spawn(argv, env.config, env.dir + "/" + name + ".out", err), 30);
  const std::string text = read_text(err);
  c.check(e.exited && e.code == 2, name + ": exits with 2, no crash: " + describe(e));
  c.check(text.find(expect) != std::string::npos, name + ": reports '" + expect + "'");
  std::printf("  %s stderr: %s", name.c_str(), text.empty() ? "(empty)\n" : text.c_str());
}

}  // namespace

int bad_config(const Env& env) {
  Checker c("bad-config");
  const std::string missing = env.dir + "/no-such-dir/none.xml";
  expect_reported(c, env, "missing-file",
                  {env.testpub, "--config", missing, "--sweeps", "0", "--warmup", "0"},
                  "cannot read Cyclone DDS config '" + missing + "'");
  // Cyclone itself would run a truncated file on its defaults (any interface): refused by us.
  const std::string truncated = env.dir + "/truncated.xml";
  write_text(truncated, "<CycloneDDS><Domain id=\"any\"><General><Interfaces>\n");
  expect_reported(c, env, "truncated-xml",
                  {env.testpub, "--config", truncated, "--sweeps", "0", "--warmup", "0"},
                  "is not complete XML");
  const std::string mismatch = env.dir + "/mismatch.xml";
  write_text(mismatch, "<CycloneDDS><Domain id=\"any\"></General></CycloneDDS>\n");
  expect_reported(c, env, "malformed-xml",
                  {env.testpub, "--config", mismatch, "--sweeps", "0", "--warmup", "0"},
                  "DDS domain 0 with config '" + mismatch + "'");
  const std::string unknown = env.dir + "/unknown-setting.xml";
  write_text(unknown,
             "<CycloneDDS><Domain id=\"any\"><General><NoSuchSetting>1</NoSuchSetting>"
             "</General></Domain></CycloneDDS>\n");
  expect_reported(c, env, "unknown-setting",
                  {env.testpub, "--config", unknown, "--sweeps", "0", "--warmup", "0"},
                  "NoSuchSetting: unknown element");
  // An interface this machine does not have (TEST-NET-3): Cyclone must refuse, not fall back.
  std::string xml = read_text(env.config);
  for (size_t at; (at = xml.find("127.0.0.1")) != std::string::npos;) {
    xml.replace(at, 9, "203.0.113.77");
  }
  const std::string no_nic = env.dir + "/no-such-interface.xml";
  write_text(no_nic, xml);
  expect_reported(c, env, "no-such-interface",
                  {env.testpub, "--config", no_nic, "--sweeps", "0", "--warmup", "0"}, "DDS");
  expect_reported(
      c, env, "domain-out-of-range",
      {env.testpub, "--config", env.config, "--domain", "500", "--sweeps", "0", "--warmup", "0"},
      "out of range");
  // Positive control: the shipped cell example, its example addresses (192.168.10.x) and tag
  // swapped for loopback and this run's, is accepted and publishes.
  std::string cell = read_text(env.loopback.substr(0, env.loopback.rfind('/') + 1) +
                               "cyclonedds-cell-example.xml");
  for (size_t at; (at = cell.find("\"192.168.10.")) != std::string::npos;) {
    cell.replace(at + 1, cell.find('"', at + 1) - at - 1, "127.0.0.1");
  }
  const size_t tag = cell.find("<Tag>cell-A</Tag>");
  c.check(tag != std::string::npos, "cell example has its example tag");
  if (tag != std::string::npos) {
    cell.replace(tag, 17, "<Tag>" + unique_tag("spg-cell") + "</Tag>");
  }
  const std::string cell_path = env.dir + "/cell-on-loopback.xml";
  write_text(cell_path, cell);
  const ChildExit ce = wait_child(spawn({env.testpub, "--config", cell_path, "--sweeps", "0",
                                         "--warmup", "0.2", "--linger", "0"},
                                        env.config, env.dir + "/cell.out", env.dir + "/cell.err"),
                                  30);
  c.check(ce.exited && ce.code == 0 && json_num(read_text(env.dir + "/cell.out"), "states") > 0,
          "cell example (on loopback) is accepted and publishes: " + describe(ce));
  expect_reported(c, env, "client-missing-file",
                  {env.client, "--config", missing, "--duration", "1"},
                  "cannot read Cyclone DDS config");
  return c.result();
}

}  // namespace spg::ddstest
