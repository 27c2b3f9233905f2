// The regulator dropped in the middle of a sweep with the camera in the loop: the sweep fails
// UNAVAILABLE with DEVICE_LOST, the daemon stays up and answers GetState with the fault, the
// motion's vent is attempted; once the regulator listens again the supervisor reconnects
// (activation vents it) and the next sweep succeeds. The simulator's own state file is the
// independent witness of what the regulator was told.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "camera_cell.hpp"
#include "spg/test/files.hpp"

namespace spg::test {
namespace {

using namespace std::chrono_literals;
using client::RpcError;

TEST(SpgdCamera, ARegulatorDroppedMidSweepIsUnavailableThenTheNextSweepSucceeds) {
  CameraCell cell("reglost");
  auto& c = cell.client();
  fit_table_model(c);

  const InterruptedSweep end =
      sweep_interrupted_at_third_step(c, [&] { cell.sim_control(R"({"drop": true})"); });
  ASSERT_TRUE(end.reached_third_step) << "the sweep ended before its third step: " << end.reason;
  EXPECT_EQ(end.code, grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(end.reason, "DEVICE_LOST");

  const auto st = c.get_state().state();
  EXPECT_EQ(st.kind(), v1::GRIPPER_STATE_KIND_FAULT) << st.DebugString();
  EXPECT_EQ(st.driver_state(), "ERROR");
  EXPECT_NE(st.last_error().find("[DEVICE_LOST]"), std::string::npos) << st.last_error();
  auto logged = [&](const char* text) {
    return eventually([&] { return cell.spgd_log().find(text) != std::string::npos; }, 10s);
  };
  EXPECT_TRUE(logged("vent failed")) << cell.spgd_log();
  EXPECT_TRUE(logged("recovery attempt 2 failed")) << cell.spgd_log();

  cell.sim_control("{}");
  ASSERT_TRUE(eventually([&] { return c.get_state().state().driver_state() == "ACTIVE"; }, 30s))
      << c.get_state().state().DebugString() << cell.spgd_log();
  EXPECT_TRUE(eventually(
      [&] {
        const SimState s = cell.sim_state();
        return s.vent && s.setpoint_kpa == 0.0;
      },
      10s))
      << "the reconnected regulator was not vented";
  v1::SenseStiffnessRequest again;
  for (double p : {0.0, 50.0, 100.0}) {
    again.add_pressures_kpa(p);
  }
  again.set_hold_between_steps(true);
  const auto profile = c.sense(again).profile();
  ASSERT_EQ(profile.steps_size(), 3) << profile.DebugString();
  EXPECT_TRUE(profile.steps(2).accepted()) << profile.DebugString();
  EXPECT_EQ(c.get_state().state().kind(), v1::GRIPPER_STATE_KIND_IDLE);
}

}  // namespace
}  // namespace spg::test
