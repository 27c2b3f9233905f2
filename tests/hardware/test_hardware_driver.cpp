// The hardware driver composed of Modbus regulators (libmodbus's server in process), a fake camera
// and no rig: lifecycle, vents, limits in the base, device loss and recovery by configure().
#include <gtest/gtest.h>

#include "fake_camera.hpp"
#include "hardware_test_util.hpp"
#include "modbus_test_server.hpp"
#include "spg/core/error.hpp"
#include "spg/drivers/hardware.hpp"
#include "spg/drivers/modbus.hpp"

namespace spg::drivers {
namespace {

using test::ModbusTestServer;

HardwareDevices devices(const ModbusTestServer& srv, int channels = 1,
                        const std::shared_ptr<test::FakeCameraControl>& camera = nullptr) {
  HardwareDevices d;
  for (int i = 0; i < channels; ++i) {
    ModbusRegulatorConfig c{i == 0 ? "left" : "right", test::local_endpoint(srv.port(), 100, 1),
                            test::counts_map()};
    c.map.setpoint.address = i;  // channel i: set-point holding i, pressure input i
    c.map.pressure.address = i;
    c.map.vent_coil = i;
    c.map.max_kpa = 80.0;
    d.regulators.push_back(make_modbus_regulator(c));
  }
  if (camera) d.camera = std::make_unique<test::FakeCamera>(camera);
  return d;
}

/// An instant regulator: the pressure follows the set-point of each channel after every write.
void follow_setpoints(ModbusTestServer& srv) {
  srv.set_after([](const test::ModbusRequest&, modbus_mapping_t& m) {
    m.tab_input_registers[0] = m.tab_registers[0];
    m.tab_input_registers[1] = m.tab_registers[1];
  });
}

TEST(HardwareDriver, ConfigureAndActivateVentAndTheLimitsStayInTheBase) {
  ModbusTestServer srv;
  follow_setpoints(srv);
  srv.with_map([](modbus_mapping_t& m) { m.tab_registers[0] = 500; });  // left at 50 kPa
  HardwareDriver d(devices(srv));
  ASSERT_TRUE(d.configure());
  srv.with_map([](modbus_mapping_t& m) {
    EXPECT_EQ(m.tab_registers[0], 0);
    EXPECT_EQ(m.tab_bits[0], 1);
    m.tab_registers[0] = 300;  // someone else commands 30 kPa before activate
  });
  ASSERT_TRUE(d.activate());
  srv.with_map([](modbus_mapping_t& m) { EXPECT_EQ(m.tab_registers[0], 0); });
  EXPECT_EQ(d.set_pressure_kpa(test::test_key(), 80.5).reason, "PRESSURE_OUT_OF_LIMITS");
  ASSERT_TRUE(d.narrow_pressure_limits(0.0, 40.0));
  const int before = srv.requests();
  EXPECT_EQ(d.set_pressure_kpa(test::test_key(), 45.0).reason, "PRESSURE_OUT_OF_LIMITS");
  EXPECT_EQ(srv.requests(), before);  // nothing reached the device
  ASSERT_TRUE(d.set_pressure_kpa(test::test_key(), 35.0));
  EXPECT_NEAR(d.read_pressure_kpa().value, 35.0, 1e-9);
  ASSERT_TRUE(d.deactivate());
  srv.with_map([](modbus_mapping_t& m) { EXPECT_EQ(m.tab_registers[0], 0); });
  EXPECT_FALSE(d.capabilities().has_camera);
  EXPECT_EQ(d.capture().status.reason, "NOT_ACTIVE");
}

TEST(HardwareDriver, TwoChannelsGetTheCommandAndTheLaggingOneIsReported) {
  ModbusTestServer srv;
  HardwareDriver d(devices(srv, 2));
  EXPECT_TRUE(d.capabilities().per_side_pressure);
  ASSERT_TRUE(d.configure());
  ASSERT_TRUE(d.activate());
  ASSERT_TRUE(d.set_pressure_kpa(test::test_key(), 20.0));
  srv.with_map([](modbus_mapping_t& m) {
    EXPECT_EQ(m.tab_registers[0], 200);
    EXPECT_EQ(m.tab_registers[1], 200);
    m.tab_input_registers[0] = 199;
    m.tab_input_registers[1] = 150;  // right lags
  });
  EXPECT_NEAR(d.read_pressure_kpa().value, 15.0, 1e-9);
}

TEST(HardwareDriver, ARegulatorAlarmIsAnErrorAndTheRegulatorIsVented) {
  ModbusTestServer srv;
  HardwareDriver d(devices(srv));
  ASSERT_TRUE(d.configure());
  ASSERT_TRUE(d.activate());
  ASSERT_TRUE(d.set_pressure_kpa(test::test_key(), 30.0));
  srv.with_map([](modbus_mapping_t& m) { m.tab_input_registers[5] = 1; });
  EXPECT_EQ(d.read_pressure_kpa().status.reason, "REGULATOR_ALARM");
  EXPECT_EQ(d.state(), DriverState::kError);
  EXPECT_EQ(d.error_reason(), "REGULATOR_ALARM");
  srv.with_map([](modbus_mapping_t& m) { EXPECT_EQ(m.tab_registers[0], 0); });
  // Still alarmed: the recovery's activate refuses; cleared: it succeeds.
  ASSERT_TRUE(d.configure());
  EXPECT_EQ(d.activate().reason, "REGULATOR_ALARM");
  srv.with_map([](modbus_mapping_t& m) { m.tab_input_registers[5] = 0; });
  ASSERT_TRUE(d.configure());
  EXPECT_TRUE(d.activate());
}

TEST(HardwareDriver, ALostRegulatorIsDeviceLostAndConfigureBringsItBack) {
  auto srv = std::make_unique<ModbusTestServer>();
  const int port = srv->port();
  HardwareDriver d(devices(*srv));
  ASSERT_TRUE(d.configure());
  ASSERT_TRUE(d.activate());
  srv.reset();
  const Status s = d.set_pressure_kpa(test::test_key(), 10.0);
  EXPECT_EQ(s.reason, "DEVICE_LOST");
  EXPECT_EQ(d.state(), DriverState::kError);
  EXPECT_EQ(d.read_pressure_kpa().status.reason, "DEVICE_LOST");  // no I/O in kError
  EXPECT_EQ(d.configure().reason, "DEVICE_UNREACHABLE");
  srv = std::make_unique<ModbusTestServer>(port);  // the device is back on its address
  ASSERT_TRUE(d.configure());
  ASSERT_TRUE(d.activate());
  EXPECT_TRUE(d.set_pressure_kpa(test::test_key(), 10.0));
  srv->with_map([](modbus_mapping_t& m) { EXPECT_EQ(m.tab_registers[0], 100); });
}

TEST(HardwareDriver, CameraFramesCarryThePressureAndALostCameraIsAnError) {
  ModbusTestServer srv;
  follow_setpoints(srv);
  auto cam = std::make_shared<test::FakeCameraControl>();
  HardwareDriver d(devices(srv, 1, cam));
  EXPECT_TRUE(d.capabilities().has_camera);
  EXPECT_TRUE(d.calibration().has_value());
  ASSERT_TRUE(d.configure());
  ASSERT_TRUE(d.activate());
  ASSERT_TRUE(d.set_pressure_kpa(test::test_key(), 12.0));
  const auto f = d.capture();
  ASSERT_TRUE(f.ok()) << f.status.detail;
  EXPECT_TRUE(f.value.images.has_value());
  EXPECT_NEAR(f.value.pressure_kpa, 12.0, 1e-9);
  cam->lost = true;
  EXPECT_EQ(d.capture().status.reason, "CAMERA_LOST");
  EXPECT_EQ(d.state(), DriverState::kError);
  srv.with_map([](modbus_mapping_t& m) { EXPECT_EQ(m.tab_registers[0], 0); });  // vented
  EXPECT_EQ(d.configure().reason, "CAMERA_OPEN_FAILED");
  cam->lost = false;
  ASSERT_TRUE(d.configure());
  ASSERT_TRUE(d.activate());
  EXPECT_TRUE(d.capture().ok());
}

TEST(HardwareDriver, TheRigMovesThroughTheDriverAndALostRigIsAnError) {
  auto srv = std::make_unique<ModbusTestServer>();
  // A stage that is always where it was told (feedback = set-point), load cell 0.25 N (uint16 mN).
  srv->set_after([](const test::ModbusRequest&, modbus_mapping_t& m) {
    m.tab_input_registers[30] = m.tab_registers[30];
    m.tab_input_registers[40] = 250;
  });
  HardwareDevices d = devices(*srv);
  RigMap map;
  map.position_setpoint = {
      30, RegisterTable::kHolding, ValueType::kUint16, WordOrder::kHighFirst, 0.01, 0.0};
  map.position = {30, RegisterTable::kInput, ValueType::kUint16, WordOrder::kHighFirst, 0.01, 0.0};
  map.force = {40, RegisterTable::kInput, ValueType::kUint16, WordOrder::kHighFirst, 0.001, 0.0};
  map.max_deflection_mm = 8.0;
  d.rig = make_modbus_rig({test::local_endpoint(srv->port(), 100, 1), map});
  HardwareDriver drv(std::move(d));
  EXPECT_TRUE(drv.capabilities().has_rig);
  EXPECT_DOUBLE_EQ(drv.capabilities().rig_max_deflection_mm, 8.0);
  ASSERT_TRUE(drv.configure());
  ASSERT_TRUE(drv.activate());
  ASSERT_TRUE(drv.rig_move_to_mm(test::test_key(), 2.5));
  srv->with_map([](modbus_mapping_t& m) { EXPECT_EQ(m.tab_registers[30], 250); });
  EXPECT_DOUBLE_EQ(drv.rig_read_force_n().value, 0.25);
  EXPECT_EQ(drv.rig_move_to_mm(test::test_key(), 9.0).reason, "RIG_OUT_OF_RANGE");
  EXPECT_EQ(drv.state(), DriverState::kActive);  // a refused move is not a device failure
  srv.reset();
  EXPECT_EQ(drv.rig_move_to_mm(test::test_key(), 1.0).reason, "DEVICE_LOST");
  EXPECT_EQ(drv.state(), DriverState::kError);
}

TEST(HardwareParams, TheRigKeysBuildAModbusRig) {
  DriverParams p{{"regulator_setpoint_register", "0"},
                 {"regulator_pressure_register", "0"},
                 {"rig", "modbus"},
                 {"rig_port", "1503"},
                 {"rig_position_setpoint_register", "30"},
                 {"rig_position_register", "30"},
                 {"rig_force_register", "40"},
                 {"rig_max_deflection_mm", "12"}};
  const auto cfg = rig_config_from_params(p);
  EXPECT_EQ(cfg.endpoint.port, 1503);
  EXPECT_EQ(cfg.map.force.table, RegisterTable::kInput);
  auto drv = make_hardware_driver(p);
  EXPECT_TRUE(drv->capabilities().has_rig);
  EXPECT_DOUBLE_EQ(drv->capabilities().rig_max_deflection_mm, 12.0);
  EXPECT_EQ(drv->capabilities().rig_side, RigSide::kLeft);  // the default
  EXPECT_NE(drv->capabilities().description.find("on the left finger"), std::string::npos);
  p.set("rig_side", "right");
  drv = make_hardware_driver(p);
  EXPECT_EQ(drv->capabilities().rig_side, RigSide::kRight);
  EXPECT_NE(drv->capabilities().description.find("on the right finger"), std::string::npos);
  p.set("rig_side", "middle");
  EXPECT_THROW(make_hardware_driver(p), InvalidArgument);
  p.set("rig_side", "left");
  p.set("rig_force_register", "");
  EXPECT_THROW(make_hardware_driver(p), InvalidArgument);
}

}  // namespace
}  // namespace spg::drivers
