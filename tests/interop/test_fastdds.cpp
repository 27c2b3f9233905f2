// Cross-vendor telemetry (issue 13): a real spgd (mock driver) publishes on Cyclone DDS; an
// eProsima Fast DDS 2.9 subscriber (spg-fastdds-sub) joins late and must get the first sweep's
// events and profile from the writers' history, then the second sweep live, and the state
// stream. Every sample it prints must equal, character for character, the line Cyclone's
// spg-telemetry printed for the same sample (same gripper, topic and sequence number): all fields,
// NaN and strings included. The ROS 2 case does the same on the ROS 2-shaped topics. The state is
// compared on the v2 topic (with the lease, issue 12); the v1 topic's samples must be the same
// minus the lease fields.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <set>

#include "lines.hpp"

namespace spg::interop {
namespace {

/// A v2 state line ("state", with the lease) as the v1 line of the same sample would print.
std::string as_v1(std::string line) {
  line.replace(0, line.find(','), "{\"topic\":\"state_v1\"");
  const size_t lease = line.find(",\"lease_enabled\":");
  return lease == std::string::npos ? line : line.substr(0, lease) + "}";
}

struct Sub {
  std::string name, out;
  std::unique_ptr<Child> child;
};

/// Event kinds of one operation, as "KIND step/count".
std::vector<std::string> op_kinds(const std::vector<std::string>& events, const std::string& op) {
  std::vector<std::string> out;
  for (const auto& e : events)
    if (json_str(e, "operation_id") == op)
      out.push_back(json_str(e, "kind") + " " + std::to_string(json_int(e, "step")) + "/" +
                    std::to_string(json_int(e, "step_count")));
  return out;
}

void run_scenario(bool ros2) {
  const std::string dir = scratch_dir();
  ASSERT_FALSE(dir.empty());
  // A domain of its own (no discovery tag: Fast DDS would not match a Cyclone tag) and an id of
  // its own, so a parallel run's participants, if any, are filtered out by gripper id.
  const int domain = 100 + static_cast<int>(getpid() % 60) * 2 + (ros2 ? 1 : 0);
  const std::string id = std::string("spg-interop-") + std::to_string(getpid());
  std::printf("domain %d, gripper %s, scratch %s\n", domain, id.c_str(), dir.c_str());
  write_text(dir + "/spgd.yaml",
             "listen: 127.0.0.1:0\ngripper_id: " + id +
                 "\nstorage:\n  path: \":memory:\"\n"
                 "driver:\n  kind: mock\n  object: medium\n  time_scale: 20\n"
                 "telemetry:\n  enabled: true\n  domain_id: " +
                 std::to_string(domain) + "\n  config: " + SPG_INTEROP_DDS_XML +
                 "\n  state_rate_hz: 100\n  ros2: " + (ros2 ? "true" : "false") + "\n");
  Child spgd({SPG_INTEROP_SPGD, "--config", dir + "/spgd.yaml", "--address-file", dir + "/addr"},
             dir + "/spgd.out", dir + "/spgd.err");
  ASSERT_TRUE(wait_until([&] { return read_text(dir + "/addr").find('\n') != std::string::npos; },
                         &spgd, 60))
      << read_text(dir + "/spgd.err");
  std::string address = read_text(dir + "/addr");
  address.pop_back();
  auto sweep = [&](const std::string& name) {
    Child c({SPG_INTEROP_SPGCTL, "--address", address, "--timeout", "120", "sense", "--pressures",
             "0,25,50,75,100"},
            dir + "/" + name + ".out", dir + "/" + name + ".err");
    return c.wait(150);
  };
  ASSERT_EQ(sweep("sweep1"), 0) << read_text(dir + "/sweep1.err");

  // Late joiners: Cyclone's spg-telemetry (the reference) and Fast DDS on the native topics
  // (and on the ROS 2 topics).
  std::vector<Sub> subs;
  auto start = [&](const std::string& name, const std::vector<std::string>& argv) {
    Sub s{name, dir + "/" + name + ".out", nullptr};
    s.child = std::make_unique<Child>(argv, s.out, dir + "/" + name + ".err");
    subs.push_back(std::move(s));
  };
  start("cyclone",
        {SPG_INTEROP_TELEMETRY, "--config", SPG_INTEROP_DDS_XML, "--domain", std::to_string(domain),
         "--topic", "state,event,profile", "--gripper-id", id, "--json", "--duration", "240"});
  start("fastdds",
        {SPG_INTEROP_FASTDDS_SUB, "--domain", std::to_string(domain), "--timeout", "240"});
  if (ros2) {
    start("fastdds-ros2", {SPG_INTEROP_FASTDDS_SUB, "--ros2", "--domain", std::to_string(domain),
                           "--timeout", "240"});
    start("fastdds-ros2-default", {SPG_INTEROP_FASTDDS_SUB, "--ros2-default-events", "--domain",
                                   std::to_string(domain), "--timeout", "240"});
  }
  const size_t samplers = ros2 ? 3 : 2;  // subscribers of all three topics
  for (size_t i = 0; i < samplers; ++i) {
    Sub& s = subs[i];
    ASSERT_TRUE(wait_until(
        [&] {
          return !lines_of(s.out, "profile", id).empty() && !lines_of(s.out, "state", id).empty();
        },
        s.child.get(), 90))
        << s.name << " got no profile history or no state: " << read_text(s.out).substr(0, 2000);
  }
  if (ros2) {  // the volatile (ROS 2 default QoS) event reader must be matched before sweep 2
    ASSERT_TRUE(wait_until(
        [&] {
          return read_text(subs[3].out).find("\"stream\":\"event_volatile\",\"writers\":1") !=
                 std::string::npos;
        },
        subs[3].child.get(), 60));
  }
  ASSERT_EQ(sweep("sweep2"), 0) << read_text(dir + "/sweep2.err");
  // Everything spgd published before spgctl returned has arrived once every subscriber has a
  // state sample stamped 3 s later (the reliable topics are delivered in milliseconds here).
  const long long after = std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count() +
                          3000000000LL;
  for (size_t i = 0; i < samplers; ++i) {
    Sub& s = subs[i];
    EXPECT_TRUE(wait_until(
        [&] {
          const auto st = lines_of(s.out, "state", id);
          return !st.empty() && json_int(st.back(), "timestamp_ns") > after;
        },
        s.child.get(), 60))
        << s.name;
  }
  for (auto& s : subs)
    EXPECT_EQ(s.child->stop(), 0) << s.name << read_text(dir + "/" + s.name + ".err");
  EXPECT_EQ(spgd.stop(60), 0);

  // The reference: Cyclone's late joiner has the whole event history and both sweeps.
  const auto& ref = subs[0];
  const auto events = lines_of(ref.out, "event", id), profiles = lines_of(ref.out, "profile", id);
  std::vector<std::string> sweeps;
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(json_int(events[i], "sequence_number"), static_cast<long long>(i + 1));
    if (json_str(events[i], "kind") == "EVENT_STARTED" &&
        json_str(events[i], "operation_kind") == "SenseStiffness")
      sweeps.push_back(json_str(events[i], "operation_id"));
  }
  ASSERT_EQ(sweeps.size(), 2u);
  const std::vector<std::string> expected{
      "EVENT_STARTED 0/0",  "EVENT_PROGRESS 1/5", "EVENT_PROGRESS 2/5", "EVENT_PROGRESS 3/5",
      "EVENT_PROGRESS 4/5", "EVENT_PROGRESS 5/5", "EVENT_COMPLETED 0/0"};
  for (const auto& op : sweeps) EXPECT_EQ(op_kinds(events, op), expected) << op;
  ASSERT_EQ(profiles.size(), 2u);
  EXPECT_EQ(json_int(profiles[0], "sequence_number"), 1);
  EXPECT_EQ(json_int(profiles[1], "sequence_number"), 2);
  EXPECT_NE(profiles[0].find("\"pressure_kpa\":\"NaN\""), std::string::npos)
      << "the curve's contact point has no pressure: NaN, written as proto3 JSON does";

  std::map<long long, std::string> ref_states;
  for (const auto& l : lines_of(ref.out, "state", id))
    ref_states[json_int(l, "sequence_number")] = l;
  for (size_t i = 1; i < samplers; ++i) {
    const Sub& s = subs[i];
    const auto ev = lines_of(s.out, "event", id), pr = lines_of(s.out, "profile", id),
               st = lines_of(s.out, "state", id);
    EXPECT_EQ(ev, events) << s.name << ": the same events, every field";
    EXPECT_EQ(pr, profiles) << s.name << ": the same profiles, every field";
    size_t common = 0, equal = 0, sensing = 0;
    for (const auto& l : st) {
      const auto it = ref_states.find(json_int(l, "sequence_number"));
      if (it == ref_states.end()) continue;
      ++common;
      equal += it->second == l ? 1 : 0;
      sensing += json_str(l, "state") == "STATE_SENSING" ? 1 : 0;
    }
    EXPECT_GE(common, 100u) << s.name;
    EXPECT_EQ(equal, common) << s.name << ": state samples equal to Cyclone's";
    EXPECT_GT(sensing, 0u) << s.name << ": the live sweep's sensing states";
    // The original state topic (GripperState, kept beside v2): the same samples, fields, order.
    size_t v1_common = 0, v1_equal = 0;
    for (const auto& l : lines_of(s.out, "state_v1", id)) {
      const auto it = ref_states.find(json_int(l, "sequence_number"));
      if (it == ref_states.end()) continue;
      ++v1_common;
      v1_equal += as_v1(it->second) == l ? 1 : 0;
    }
    EXPECT_GE(v1_common, 100u) << s.name << ": state samples on the v1 topic";
    EXPECT_EQ(v1_equal, v1_common) << s.name << ": v1 samples equal to the v2 ones minus the lease";
    for (const auto& l : st) EXPECT_EQ(json_bool(l, "lease_enabled"), 0) << l;
    std::printf(
        "%s: %zu state (%zu also at Cyclone, %zu equal, %zu sensing; v1 %zu equal of %zu), "
        "%zu events, %zu profiles; Cyclone: %zu state, %zu events, %zu profiles\n",
        s.name.c_str(), st.size(), common, equal, sensing, v1_equal, v1_common, ev.size(),
        pr.size(), ref_states.size(), events.size(), profiles.size());
  }
  if (ros2) {
    // ROS 2's default QoS (reliable, volatile) matches the events: it gets every event published
    // after it matched, each equal to Cyclone's, in order. Observed here: it also gets the
    // writer's history (Cyclone 0.10 writer, Fast DDS 2.9 volatile reader), so only a tail of the
    // event stream that holds the live events is required, not their exact set.
    std::vector<std::string> vol;
    for (auto l : lines_of(subs[3].out, "event_volatile", id))
      vol.push_back(l.replace(0, l.find(','), "{\"topic\":\"event\""));
    const auto from = std::find_if(events.begin(), events.end(), [&](const std::string& e) {
      return json_str(e, "operation_id") == sweeps[1];
    });
    const size_t live = static_cast<size_t>(events.end() - from);
    EXPECT_GE(vol.size(), live);
    EXPECT_TRUE(vol.size() <= events.size() &&
                std::equal(vol.begin(), vol.end(), events.end() - static_cast<long>(vol.size())))
        << "the volatile reader's events are the tail of the event stream";
    std::printf("fastdds-ros2-default (volatile events): %zu events (%zu live after it matched)\n",
                vol.size(), live);
  }
}

TEST(FastDdsInterop, NativeTopicsLateJoinerAndLive) { run_scenario(false); }
TEST(FastDdsInterop, Ros2TopicsLateJoinerAndLive) { run_scenario(true); }

}  // namespace
}  // namespace spg::interop
