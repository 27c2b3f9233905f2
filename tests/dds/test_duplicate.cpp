// Two spgd with the same gripper_id on one DDS domain (issue 12): the newer one sees the older's
// state samples with its key, reports the conflict (log, GetState) and stops publishing, while it
// keeps serving gRPC; the older reports it too (log, GetState, an event) and keeps publishing.
#include <thread>

#include "daemon_scenario.hpp"
#include "spg/test/files.hpp"

namespace spg::ddstest {
namespace {

class Duplicate : public DaemonScenario {};

const char* kId = "spg-twin";

TEST_F(Duplicate, TheNewerDaemonStopsPublishing) {
  std::string addr_a, addr_b;
  Process a = start_daemon("a", daemon_yaml(kId), &addr_a);
  ASSERT_NE(addr_a, "") << log_of("a");
  Process events = spawn({client(), "--config", config_.string(), "--topic", "event", "--json",
                          "--duration", "120", "--idle-timeout", "1"},
                         "events");
  // A runs (and counts) for a while first: its sequence numbers are ahead of B's.
  Process first = spawn({client(), "--config", config_.string(), "--count", "100"}, "first");
  ASSERT_TRUE(first.wait(seconds(60)).ok()) << log_of("first");
  Process b = start_daemon("b", daemon_yaml(kId), &addr_b);
  ASSERT_NE(addr_b, "") << log_of("b");

  std::string state_b;
  {
    std::string out;
    for (int i = 0; i < 60 && state_b.empty(); ++i) {
      if (spgctl_ok(addr_b, {"state"}, "state-b", &out) &&
          out.find("telemetry_conflict") != std::string::npos)
        state_b = out;
      else
        std::this_thread::sleep_for(seconds(1));
    }
  }
  ASSERT_NE(state_b, "") << "B never reported the duplicate\n" << log_of("b");
  EXPECT_NE(state_b.find("stopped publishing"), std::string::npos) << state_b;
  EXPECT_NE(state_b.find("DUPLICATE_GRIPPER_ID"), std::string::npos) << state_b;
  std::string state_a;
  EXPECT_TRUE(spgctl_ok(addr_a, {"state"}, "state-a", &state_a)) << state_a;
  EXPECT_NE(state_a.find("keeps publishing"), std::string::npos) << state_a << log_of("a");
  EXPECT_NE(log_of("b").find("DUPLICATE_GRIPPER_ID"), std::string::npos) << log_of("b");

  // From now on one writer of the key: a fresh subscriber sees one contiguous sequence.
  Process after =
      spawn({client(), "--config", config_.string(), "--json", "--duration", "3"}, "after");
  EXPECT_TRUE(after.wait(seconds(60)).ok()) << log_of("after");
  const auto lines = lines_of(path("after.out"), "state");
  ASSERT_GT(lines.size(), 10u) << log_of("after");
  std::string jump;
  for (size_t i = 1; i < lines.size() && jump.empty(); ++i) {
    if (json_num(lines[i], "sequence_number") != json_num(lines[i - 1], "sequence_number") + 1)
      jump = lines[i - 1] + "\n" + lines[i];
  }
  EXPECT_EQ(jump, "") << "two writers of " << kId << " still interleave";
  std::string info;
  EXPECT_TRUE(spgctl_ok(addr_b, {"info"}, "info-b", &info)) << "B keeps serving gRPC: " << info;

  EXPECT_TRUE(b.stop(seconds(60)).ok());
  EXPECT_TRUE(a.stop(seconds(60)).ok());
  EXPECT_TRUE(events.wait(seconds(150)).ok()) << log_of("events");
  bool conflict_event = false;
  for (const auto& l : lines_of(path("events.out"), "event"))
    conflict_event = conflict_event || json_str(l, "operation_kind") == "TelemetryConflict";
  EXPECT_TRUE(conflict_event) << "no TelemetryConflict event from the older daemon\n"
                              << test::read_file_if_present(path("events.out"));
}

}  // namespace
}  // namespace spg::ddstest
