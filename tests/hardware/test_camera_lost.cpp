// The camera peer stopped in the middle of a sweep: the sweep fails UNAVAILABLE with
// CAMERA_LOST, the daemon stays up and serves GetState, the fault is published on DDS (read by
// the project's subscriber, spg-telemetry, on a per-test loopback config), the regulator is
// vented; with the peer back, the supervisor reopens the camera with its back-off and the next
// sweep succeeds.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "camera_cell.hpp"
#include "dds_common.hpp"
#include "spg/test/files.hpp"

namespace spg::test {
namespace {

using namespace std::chrono_literals;
using client::RpcError;

TEST(SpgdCamera, ACameraLostMidSweepIsUnavailableOnGrpcAndDdsThenRecovers) {
  TempDir scratch("spg-hwcam-dds");
  const std::string gripper = "spg-hwcam-lost";
  CameraCellOptions options;
  options.dds_config =
      ddstest::make_config(SPG_TEST_DDS_LOOPBACK_XML, ddstest::unique_tag("hwcam"), scratch.path());
  options.gripper_id = gripper;
  CameraCell cell("lost", options);
  auto& c = cell.client();
  Process sub = cell.spawn({SPG_TEST_DDS_CLIENT, "--config", options.dds_config.string(), "--topic",
                            "state,event", "--gripper-id", gripper, "--json", "--duration", "110"},
                           "sub");
  ASSERT_TRUE(wait_for_text(cell.path("sub.out"), "\"topic\":\"state\"", sub, 60s))
      << "the subscriber receives no state from spgd:\n"
      << cell.spgd_log();
  fit_table_model(c);

  // The peer is stopped once the sweep's third step is settling.
  const InterruptedSweep end = sweep_interrupted_at_third_step(c, [&] { cell.stop_peer(); });
  ASSERT_TRUE(end.reached_third_step) << "the sweep ended before its third step: " << end.reason;
  EXPECT_EQ(end.code, grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(end.reason, "CAMERA_LOST");

  // The daemon is up: the state names the fault; the regulator was vented.
  const auto st = c.get_state().state();
  EXPECT_EQ(st.kind(), v1::GRIPPER_STATE_KIND_FAULT) << st.DebugString();
  EXPECT_EQ(st.driver_state(), "ERROR");
  EXPECT_NE(st.last_error().find("[CAMERA_LOST]"), std::string::npos) << st.last_error();
  EXPECT_TRUE(eventually(
      [&] {
        const SimState s = cell.sim_state();
        return s.vent && s.setpoint_kpa == 0.0 && s.pressure_kpa < 1.0;
      },
      10s))
      << "the regulator was not vented";
  // DDS: the sweep's FAILED event with the reason, and the FAULT state.
  EXPECT_TRUE(wait_for_text(cell.path("sub.out"), "CAMERA_LOST", sub, 20s));
  EXPECT_TRUE(wait_for_text(cell.path("sub.out"), "\"state\":\"STATE_FAULT\"", sub, 20s));
  // The supervisor tries to reopen the camera while the peer is away, backing off.
  EXPECT_TRUE(eventually(
      [&] { return cell.spgd_log().find("recovery attempt 2 failed") != std::string::npos; }, 20s))
      << cell.spgd_log();

  cell.start_peer();
  ASSERT_TRUE(eventually([&] { return c.get_state().state().driver_state() == "ACTIVE"; }, 30s))
      << c.get_state().state().DebugString() << cell.spgd_log();
  // The supervisor logs the recovery just after the driver is active again, so GetState can see
  // ACTIVE a moment before the line is in the log (seen once under ASan).
  EXPECT_TRUE(eventually(
      [&] { return cell.spgd_log().find("driver recovered after") != std::string::npos; }, 10s))
      << cell.spgd_log();
  v1::SenseStiffnessRequest again;
  for (double p : {0.0, 50.0, 100.0}) {
    again.add_pressures_kpa(p);
  }
  again.set_hold_between_steps(true);
  const auto profile = c.sense(again).profile();
  ASSERT_EQ(profile.steps_size(), 3) << profile.DebugString();  // 0, 50, 100 kPa
  EXPECT_TRUE(profile.steps(2).accepted()) << profile.DebugString();
  EXPECT_EQ(c.get_state().state().kind(), v1::GRIPPER_STATE_KIND_IDLE);

  sub.stop();
  std::string failed;
  for (const auto& l : ddstest::lines_of(cell.path("sub.out"), "event")) {
    if (ddstest::json_str(l, "kind") == "EVENT_FAILED") {
      failed = l;
    }
  }
  EXPECT_NE(failed.find("CAMERA_LOST"), std::string::npos) << "the FAILED event: " << failed;
  EXPECT_EQ(ddstest::json_str(failed, "operation_kind"), "SenseStiffness") << failed;
}

}  // namespace
}  // namespace spg::test
