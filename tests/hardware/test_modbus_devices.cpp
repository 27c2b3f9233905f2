// The Modbus regulator and rig against libmodbus's own server (in process): what lands in the
// registers, alarm bits, retries on busy answers, timeouts, dropped connections.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "hardware_test_util.hpp"
#include "modbus_test_server.hpp"
#include "spg/drivers/modbus.hpp"

namespace spg::drivers {
namespace {

using test::ModbusAction;
using test::ModbusRequest;
using test::ModbusTestServer;

std::unique_ptr<RegulatorDevice> regulator(const ModbusTestServer& srv, RegulatorMap map,
                                           int timeout_ms = 100, int retries = 2) {
  return make_modbus_regulator(
      {"regulator", test::local_endpoint(srv.port(), timeout_ms, retries), std::move(map)});
}

TEST(ModbusRegulator, WritesScaledCountsAndReadsTheInputRegister) {
  ModbusTestServer srv;
  auto reg = regulator(srv, test::counts_map());
  ASSERT_TRUE(reg->connect());
  ASSERT_TRUE(reg->write_setpoint_kpa(42.5));
  srv.with_map([](modbus_mapping_t& m) {
    EXPECT_EQ(m.tab_registers[0], 425);
    EXPECT_EQ(m.tab_bits[0], 0);  // the vent coil is cleared before a set-point
    m.tab_input_registers[0] = 399;
  });
  const auto p = reg->read_pressure_kpa();
  ASSERT_TRUE(p.ok()) << p.status.detail;
  EXPECT_NEAR(p.value, 39.9, 1e-9);
}

TEST(ModbusRegulator, Float32SetPointAndHoldingPressureInLowFirstOrder) {
  ModbusTestServer srv;
  RegulatorMap m;
  m.setpoint = {10, RegisterTable::kHolding, ValueType::kFloat32, WordOrder::kLowFirst, 1.0, 0.0};
  m.pressure = {20, RegisterTable::kHolding, ValueType::kFloat32, WordOrder::kLowFirst, 1.0, 0.0};
  auto reg = regulator(srv, m);
  ASSERT_TRUE(reg->write_setpoint_kpa(42.5));
  srv.with_map([](modbus_mapping_t& map) {
    EXPECT_EQ(map.tab_registers[10], 0x0000);
    EXPECT_EQ(map.tab_registers[11], 0x422A);
    map.tab_registers[20] = 0x0000;  // -12.25f low word first
    map.tab_registers[21] = 0xC144;
  });
  EXPECT_DOUBLE_EQ(reg->read_pressure_kpa().value, -12.25);
}

TEST(ModbusRegulator, VentWritesTheVentSetPointAndTheCoil) {
  ModbusTestServer srv;
  RegulatorMap m = test::counts_map();
  m.vent_setpoint_kpa = 1.5;
  auto reg = regulator(srv, m);
  ASSERT_TRUE(reg->write_setpoint_kpa(80.0));
  ASSERT_TRUE(reg->vent());
  srv.with_map([](modbus_mapping_t& map) {
    EXPECT_EQ(map.tab_registers[0], 15);
    EXPECT_EQ(map.tab_bits[0], 1);
  });
  ASSERT_TRUE(reg->write_setpoint_kpa(20.0));
  srv.with_map([](modbus_mapping_t& map) { EXPECT_EQ(map.tab_bits[0], 0); });
}

TEST(ModbusRegulator, AlarmBitsAreNamedAndUnnamedBitsIgnored) {
  ModbusTestServer srv;
  auto reg = regulator(srv, test::counts_map());
  srv.with_map([](modbus_mapping_t& m) { m.tab_input_registers[5] = 0x0002; });  // unnamed bit 1
  EXPECT_TRUE(reg->read_alarm());
  srv.with_map([](modbus_mapping_t& m) { m.tab_input_registers[5] = 0x0007; });
  const Status s = reg->read_alarm();
  EXPECT_EQ(s.reason, "REGULATOR_ALARM");
  EXPECT_NE(s.detail.find("OVERPRESSURE (bit 0), SUPPLY_LOW (bit 2)"), std::string::npos)
      << s.detail;
  EXPECT_NE(s.detail.find("0x7"), std::string::npos) << s.detail;
}

TEST(ModbusRegulator, BusyAnswersAreRetriedUpToTheLimit) {
  ModbusTestServer srv;
  std::atomic<int> busy{2};
  srv.set_hook([&](const ModbusRequest&) {
    ModbusAction a;
    if (busy > 0) {
      --busy;
      a.exception = MODBUS_EXCEPTION_SLAVE_OR_SERVER_BUSY;
    }
    return a;
  });
  auto reg = regulator(srv, test::counts_map(), 100, 2);
  EXPECT_TRUE(reg->read_pressure_kpa().ok());
  EXPECT_EQ(srv.requests(), 3);  // two busy answers, then the value

  busy = 3;  // one more than the retries allow
  const auto r = reg->read_pressure_kpa();
  EXPECT_EQ(r.status.reason, "DEVICE_EXCEPTION");
  EXPECT_EQ(srv.requests(), 6);
}

TEST(ModbusRegulator, IllegalAddressFailsAtOnce) {
  ModbusTestServer srv;
  srv.set_hook([](const ModbusRequest&) {
    ModbusAction a;
    a.exception = MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS;
    return a;
  });
  auto reg = regulator(srv, test::counts_map(), 100, 3);
  const Status s = reg->write_setpoint_kpa(10.0);
  EXPECT_EQ(s.reason, "DEVICE_EXCEPTION");
  EXPECT_NE(s.detail.find("write coil 0"), std::string::npos) << s.detail;
  EXPECT_EQ(srv.requests(), 1);
}

TEST(ModbusRegulator, ALateAnswerTimesOutThenTheLinkRecovers) {
  ModbusTestServer srv;
  srv.set_hook([](const ModbusRequest&) {
    ModbusAction a;
    a.delay_ms = 300;
    return a;
  });
  auto reg = regulator(srv, test::counts_map(), 50, 1);
  const auto r = reg->read_pressure_kpa();
  EXPECT_EQ(r.status.reason, "DEVICE_LOST");
  EXPECT_NE(r.status.detail.find("after 2 attempts"), std::string::npos) << r.status.detail;
  ASSERT_TRUE(srv.wait_handled(2));  // the one-threaded server has sent its late answers
  srv.set_hook([](const ModbusRequest&) { return ModbusAction{}; });
  srv.with_map([](modbus_mapping_t& m) { m.tab_input_registers[0] = 123; });
  const auto ok = reg->read_pressure_kpa();
  ASSERT_TRUE(ok.ok()) << ok.status.detail;
  EXPECT_NEAR(ok.value, 12.3, 1e-9);  // the late answers were not taken for this one
}

TEST(ModbusRegulator, ADroppedConnectionIsReopenedWithinTheRetries) {
  ModbusTestServer srv;
  auto reg = regulator(srv, test::counts_map());
  ASSERT_TRUE(reg->write_setpoint_kpa(10.0));
  int drops = 1;
  srv.set_hook([&](const ModbusRequest&) {
    ModbusAction a;
    a.drop = drops-- > 0;
    return a;
  });
  EXPECT_TRUE(reg->read_pressure_kpa().ok());
}

TEST(ModbusRegulator, AServerThatIsGoneIsDeviceLostNamingTheEndpoint) {
  auto srv = std::make_unique<ModbusTestServer>();
  const int port = srv->port();
  auto reg = regulator(*srv, test::counts_map());
  ASSERT_TRUE(reg->read_pressure_kpa().ok());
  srv.reset();
  const auto r = reg->read_pressure_kpa();
  EXPECT_EQ(r.status.reason, "DEVICE_LOST");
  EXPECT_NE(r.status.detail.find("127.0.0.1:" + std::to_string(port)), std::string::npos);
}

// The rig: a simulated stage moves 0.5 mm toward its set-point per feedback read, optionally
// stalling at a position; the load cell is a holding float32.
struct Stage {
  double target = 0.0, pos = 0.0, stall = 1e9;
};

RigMap rig_map() {
  RigMap m;
  m.position_setpoint = {
      30, RegisterTable::kHolding, ValueType::kInt16, WordOrder::kHighFirst, 0.001, 0.0};
  m.position = {30, RegisterTable::kInput, ValueType::kInt16, WordOrder::kHighFirst, 0.001, 0.0};
  m.force = {40, RegisterTable::kHolding, ValueType::kFloat32, WordOrder::kHighFirst, 1.0, 0.0};
  m.tolerance_mm = 0.002;
  m.move_timeout_ms = 2000;
  m.poll_ms = 1;
  return m;
}

void simulate_stage(ModbusTestServer& srv, Stage& st) {
  srv.set_after([&st](const ModbusRequest& r, modbus_mapping_t& m) {
    if (r.function == 6 && r.address == 30)
      st.target = static_cast<int16_t>(m.tab_registers[30]) * 0.001;
    if (r.function == 4 && r.address == 30) {
      const double step = std::max(-0.5, std::min(0.5, st.target - st.pos));
      st.pos = std::min(st.stall, st.pos + step);
      m.tab_input_registers[30] =
          static_cast<uint16_t>(static_cast<int16_t>(std::lround(st.pos / 0.001)));
    }
  });
}

TEST(ModbusRig, MovesUntilTheFeedbackIsThereAndReadsTheLoadCell) {
  ModbusTestServer srv;
  Stage st;
  simulate_stage(srv, st);
  srv.with_map([](modbus_mapping_t& m) {
    m.tab_registers[40] = 0x3FC0;  // 1.5f
    m.tab_registers[41] = 0x0000;
  });
  auto rig = make_modbus_rig({test::local_endpoint(srv.port()), rig_map()});
  ASSERT_TRUE(rig->move_to_mm(4.2));
  double pos = 0.0;
  srv.with_map([&](modbus_mapping_t&) { pos = st.pos; });
  EXPECT_NEAR(pos, 4.2, 1e-9);
  EXPECT_DOUBLE_EQ(rig->read_force_n().value, 1.5);
  EXPECT_EQ(rig->move_to_mm(10.5).reason, "RIG_OUT_OF_RANGE");
  EXPECT_EQ(rig->move_to_mm(-0.1).reason, "RIG_OUT_OF_RANGE");
}

TEST(ModbusRig, AStageThatStopsShortIsStalledWithItsPosition) {
  ModbusTestServer srv;
  Stage st;
  st.stall = 3.0;
  simulate_stage(srv, st);
  RigMap m = rig_map();
  m.move_timeout_ms = 100;
  auto rig = make_modbus_rig({test::local_endpoint(srv.port()), m});
  const Status s = rig->move_to_mm(6.0);
  EXPECT_EQ(s.reason, "RIG_STALLED");
  EXPECT_NE(s.detail.find("stage at 3 mm"), std::string::npos) << s.detail;
}

}  // namespace
}  // namespace spg::drivers
