// spgd with driver.kind hardware against the pymodbus regulator simulator (its own process): the
// regulator part of the job through gRPC (no camera: fit from a table, grasp by pressure,
// release), and the faults: the regulator dropped mid-motion (UNAVAILABLE with the reason, reads
// served, vent attempted, reconnect with back-off, the next motion succeeds) and a stuck sensor
// (the settle rule's reason, the gripper vented); exception responses and slow answers.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <thread>

#include "sim_cell.hpp"
#include "spg/test/files.hpp"

namespace spg::test {
namespace {

using namespace std::chrono_literals;
using client::RpcError;

v1::GraspRequest by_pressure(double kpa) {
  v1::GraspRequest r;
  r.set_target_pressure_kpa(kpa);
  return r;
}

std::string state_text(client::Client& c) { return c.get_state().state().DebugString(); }

/// The simulator rewrites its state file every 20 ms: a condition on it is waited for (bounded).
bool sim_shows(const SimCell& cell, const std::function<bool(const SimState&)>& pred) {
  return eventually([&] { return pred(cell.sim_state()); }, std::chrono::seconds(5));
}

TEST(SpgdRegulator, FitGraspAndReleaseThroughTheSimulatedRegulator) {
  SimCell cell("job");
  auto& c = cell.client();
  const auto info = c.get_info();
  EXPECT_EQ(info.driver_kind(), "hardware");
  EXPECT_FALSE(info.capabilities().camera());
  EXPECT_NE(info.driver_description().find("modbus tcp 127.0.0.1"), std::string::npos);
  EXPECT_TRUE(sim_shows(cell, [](const SimState& s) { return s.vent && s.setpoint_kpa == 0.0; }))
      << "not vented at start";

  v1::FitSPAModelRequest fit;
  fit.set_table_csv(read_data("spa_calibration_srt_m3064.csv"));
  fit.set_name("study table");
  fit.set_activate(true);
  EXPECT_GT(c.fit_model(fit).model().lines_size(), 0);

  const auto g = c.grasp(by_pressure(40.0));
  EXPECT_EQ(g.outcome(), v1::GRASP_OUTCOME_APPLIED);
  // The simulator's own set-point, coil and true pressure.
  EXPECT_TRUE(sim_shows(cell, [](const SimState& s) {
    return s.setpoint_kpa == 40.0 && !s.vent && std::abs(s.pressure_kpa - 40.0) < 0.6;
  }));
  const auto st = c.get_state().state();
  EXPECT_EQ(st.kind(), v1::GRIPPER_STATE_KIND_HOLDING);
  EXPECT_NEAR(st.pressure_kpa(), 40.0, 0.8);

  const auto rel = c.release();
  EXPECT_NEAR(rel.pressure_kpa(), 0.0, 0.8);
  EXPECT_TRUE(sim_shows(cell, [](const SimState& s) { return s.vent && s.setpoint_kpa == 0.0; }));
  EXPECT_EQ(c.get_state().state().kind(), v1::GRIPPER_STATE_KIND_IDLE);
}

TEST(SpgdRegulator, ARegulatorDroppedMidMotionIsUnavailableThenReconnects) {
  // A slow regulator (tau 1 s): the grasp is still settling when the connection drops.
  SimCell cell("drop", {"--tau", "1.0"}, "sensing:\n  settle_timeout_ms: 30000\n");
  auto& c = cell.client();
  std::atomic<bool> done{false};
  std::string reason;
  grpc::StatusCode code = grpc::StatusCode::OK;
  std::thread grasp([&] {
    try {
      c.grasp(by_pressure(60.0));
    } catch (const RpcError& e) {
      reason = e.reason();
      code = e.code();
    }
    done = true;
  });
  ASSERT_TRUE(eventually([&] { return cell.sim_state().setpoint_kpa == 60.0; }, 30s));
  cell.control(R"({"drop": true})");
  ASSERT_TRUE(eventually([&] { return done.load(); }, 60s));
  grasp.join();
  EXPECT_EQ(code, grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(reason, "DEVICE_LOST");

  // The daemon is up and serves reads; motions are refused with the reason.
  const auto st = c.get_state().state();
  EXPECT_EQ(st.kind(), v1::GRIPPER_STATE_KIND_FAULT) << st.DebugString();
  EXPECT_EQ(st.driver_state(), "ERROR");
  EXPECT_NE(st.last_error().find("[DEVICE_LOST]"), std::string::npos) << st.last_error();
  EXPECT_TRUE(std::isnan(st.pressure_kpa()));
  try {
    c.grasp(by_pressure(20.0));
    ADD_FAILURE() << "a grasp with the regulator gone succeeded";
  } catch (const RpcError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::UNAVAILABLE) << e.what();
    EXPECT_EQ(e.reason(), "DEVICE_LOST") << e.what();
  }
  // The motion's vent was attempted; the supervisor keeps trying (both logged).
  auto logged = [&](const char* text) {
    return eventually([&] { return cell.spgd_log().find(text) != std::string::npos; }, 10s);
  };
  EXPECT_TRUE(logged("vent failed")) << cell.spgd_log();
  EXPECT_TRUE(logged("recovery attempt 2 failed")) << cell.spgd_log();

  // The regulator comes back: the supervisor reconnects, activation vents it.
  cell.control("{}");
  ASSERT_TRUE(eventually([&] { return c.get_state().state().driver_state() == "ACTIVE"; }, 30s))
      << state_text(c) << cell.spgd_log();
  EXPECT_TRUE(sim_shows(cell, [](const SimState& s) { return s.vent && s.setpoint_kpa == 0.0; }));
  EXPECT_EQ(c.grasp(by_pressure(20.0)).outcome(), v1::GRASP_OUTCOME_APPLIED);
  EXPECT_TRUE(sim_shows(cell, [](const SimState& s) { return s.setpoint_kpa == 20.0; }));
  c.release();
}

TEST(SpgdRegulator, AStuckSensorFailsTheSettleRuleAndVents) {
  SimCell cell("stuck", {}, "sensing:\n  settle_timeout_ms: 3000\n");
  auto& c = cell.client();
  cell.control(R"({"stuck": true})");
  ASSERT_TRUE(sim_shows(cell, [](const SimState& s) { return s.stuck; }));
  try {
    c.grasp(by_pressure(50.0));
    ADD_FAILURE() << "a grasp with a stuck sensor succeeded";
  } catch (const RpcError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::UNAVAILABLE) << e.what();
    EXPECT_EQ(e.reason(), "PRESSURE_SENSOR_STUCK") << e.what();
  }
  EXPECT_TRUE(sim_shows(cell, [](const SimState& s) { return s.vent && s.setpoint_kpa == 0.0; }));
  EXPECT_EQ(c.get_state().state().driver_state(), "ACTIVE");  // a sensor fault, not a lost device
}

/// Grasps and expects UNAVAILABLE with `reason`.
void expect_unavailable(client::Client& c, const std::string& reason) {
  try {
    c.grasp(by_pressure(30.0));
    ADD_FAILURE() << "the grasp succeeded; expected " << reason;
  } catch (const RpcError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::UNAVAILABLE) << e.what();
    EXPECT_EQ(e.reason(), reason) << e.what();
  }
}

TEST(SpgdRegulator, ExceptionResponsesAndSlowAnswersAreDeviceFaultsUntilTheyStop) {
  SimCell cell("answers");
  auto& c = cell.client();
  auto active = [&] { return c.get_state().state().driver_state() == "ACTIVE"; };
  cell.control(R"({"exception": 2})");  // illegal data address: the map does not fit the device
  ASSERT_TRUE(sim_shows(cell, [](const SimState& s) { return s.exception == 2; }));
  expect_unavailable(c, "DEVICE_EXCEPTION");
  EXPECT_NE(c.get_state().state().last_error().find("Illegal data address"), std::string::npos)
      << state_text(c);
  cell.control("{}");
  ASSERT_TRUE(eventually(active, 30s)) << state_text(c);

  cell.control(R"({"delay_ms": 700})");  // beyond the 300 ms response timeout
  ASSERT_TRUE(sim_shows(cell, [](const SimState& s) { return s.delay_ms == 700; }));
  expect_unavailable(c, "DEVICE_LOST");
  EXPECT_NE(c.get_state().state().last_error().find("timed out"), std::string::npos)
      << state_text(c);
  cell.control("{}");
  ASSERT_TRUE(eventually(active, 60s)) << state_text(c) << cell.spgd_log();
  EXPECT_EQ(c.grasp(by_pressure(15.0)).outcome(), v1::GRASP_OUTCOME_APPLIED);
}

}  // namespace
}  // namespace spg::test
