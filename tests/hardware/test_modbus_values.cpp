// Register encodings against hand-computed raw words, and the register map's parameters.
#include <gtest/gtest.h>

#include "spg/core/error.hpp"
#include "spg/drivers/factory.hpp"
#include "spg/drivers/hardware.hpp"
#include "spg/drivers/modbus.hpp"

namespace spg::drivers {
namespace {

RegisterValue reg(ValueType type, double scale, double offset = 0.0,
                  WordOrder order = WordOrder::kHighFirst) {
  RegisterValue v;
  v.address = 0;
  v.type = type;
  v.scale = scale;
  v.offset = offset;
  v.word_order = order;
  return v;
}

TEST(ModbusValues, Uint16CountsOfATenthKpa) {
  const auto r = encode_value(reg(ValueType::kUint16, 0.1), 42.5);
  ASSERT_TRUE(r.ok()) << r.status.detail;
  EXPECT_EQ(r.value, std::vector<uint16_t>{425});
  const uint16_t raw = 1000;
  EXPECT_DOUBLE_EQ(decode_value(reg(ValueType::kUint16, 0.1), &raw), 100.0);
}

TEST(ModbusValues, Int16WithOffsetIsTwosComplement) {
  // kPa = raw * 0.01 - 50: -70 kPa is raw -2000 = 0xF830.
  const auto r = encode_value(reg(ValueType::kInt16, 0.01, -50.0), -70.0);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value, std::vector<uint16_t>{0xF830});
  const uint16_t raw = 0xF830;
  EXPECT_NEAR(decode_value(reg(ValueType::kInt16, 0.01, -50.0), &raw), -70.0, 1e-12);
}

TEST(ModbusValues, Float32InBothWordOrders) {
  // 42.5f = 0x422A0000, -12.25f = 0xC1440000 (IEEE 754 by hand).
  const auto hi = encode_value(reg(ValueType::kFloat32, 1.0), 42.5);
  EXPECT_EQ(hi.value, (std::vector<uint16_t>{0x422A, 0x0000}));
  const auto lo = encode_value(reg(ValueType::kFloat32, 1.0, 0.0, WordOrder::kLowFirst), 42.5);
  EXPECT_EQ(lo.value, (std::vector<uint16_t>{0x0000, 0x422A}));
  const uint16_t words[2] = {0x0000, 0xC144};
  EXPECT_DOUBLE_EQ(decode_value(reg(ValueType::kFloat32, 1.0, 0.0, WordOrder::kLowFirst), words),
                   -12.25);
  // A float32 in bar (scale 100 kPa per unit): 0.425 bar is 42.5 kPa.
  const auto bar = encode_value(reg(ValueType::kFloat32, 100.0), 42.5);
  const uint16_t back[2] = {bar.value[0], bar.value[1]};
  EXPECT_NEAR(decode_value(reg(ValueType::kFloat32, 100.0), back), 42.5, 1e-5);
}

TEST(ModbusValues, OutOfTheRegisterRangeIsRefused) {
  EXPECT_EQ(encode_value(reg(ValueType::kUint16, 0.1), 7000.0).status.reason,
            "VALUE_NOT_REPRESENTABLE");
  EXPECT_EQ(encode_value(reg(ValueType::kUint16, 1.0), -1.0).status.reason,
            "VALUE_NOT_REPRESENTABLE");
  EXPECT_EQ(encode_value(reg(ValueType::kInt16, 1.0), 32768.0).status.reason,
            "VALUE_NOT_REPRESENTABLE");
}

DriverParams minimal() {
  return {{"regulator_setpoint_register", "0"}, {"regulator_pressure_register", "0"}};
}

TEST(HardwareParams, ParsesARegulatorMapWithFallbacks) {
  DriverParams p = minimal();
  p.set("modbus_host", "127.0.0.2");
  p.set("modbus_timeout_ms", "150");
  p.set("regulator_port", "1502");
  p.set("regulator_setpoint_type", "float32");
  p.set("regulator_word_order", "low_first");
  p.set("regulator_pressure_table", "holding");
  p.set("regulator_alarm_bits", "0:OVERPRESSURE, 3:SENSOR_FAULT");
  const auto c = regulator_config_from_params(p, {"regulator_"});
  EXPECT_EQ(c.endpoint.host, "127.0.0.2");
  EXPECT_EQ(c.endpoint.port, 1502);
  EXPECT_EQ(c.endpoint.timeout_ms, 150);
  EXPECT_EQ(c.map.setpoint.type, ValueType::kFloat32);
  EXPECT_EQ(c.map.setpoint.word_order, WordOrder::kLowFirst);
  EXPECT_EQ(c.map.pressure.table, RegisterTable::kHolding);
  ASSERT_EQ(c.map.alarm_bits.size(), 2u);
  EXPECT_EQ(c.map.alarm_bits[1].bit, 3);
  EXPECT_EQ(c.map.alarm_bits[1].name, "SENSOR_FAULT");
  EXPECT_FALSE(c.map.status.mapped());
}

TEST(HardwareParams, PerSideChannelsOverrideTheSharedKeys) {
  DriverParams p = minimal();
  p.set("left_regulator_unit_id", "3");
  p.set("right_regulator_unit_id", "4");
  const auto l = regulator_config_from_params(p, {"left_regulator_", "regulator_"});
  const auto r = regulator_config_from_params(p, {"right_regulator_", "regulator_"});
  EXPECT_EQ(l.endpoint.unit_id, 3);
  EXPECT_EQ(r.endpoint.unit_id, 4);
  EXPECT_EQ(l.endpoint.link_key(), r.endpoint.link_key());  // one connection for both
  EXPECT_EQ(l.name, "left_regulator");
}

void expect_refused(const DriverParams& p, const std::string& reason, const std::string& key) {
  try {
    make_driver("hardware", p);
    ADD_FAILURE() << "accepted; expected " << reason;
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.reason(), reason);
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(HardwareParams, FactoryRefusesBadMapsNamingTheKey) {
  expect_refused({{"regulator_pressure_register", "0"}}, "MISSING_PARAMETER",
                 "regulator_setpoint_register");
  DriverParams p = minimal();
  p.set("regulator_setpont_type", "float32");
  expect_refused(p, "UNKNOWN_PARAMETER", "regulator_setpont_type");
  p = minimal();
  p.set("regulator_word_order", "middle");
  expect_refused(p, "INVALID_PARAMETER", "regulator_word_order");
  p = minimal();
  p.set("regulator_alarm_bits", "16:X");
  expect_refused(p, "INVALID_PARAMETER", "regulator_alarm_bits");
  p = minimal();
  p.set("modbus_transport", "rtu");
  expect_refused(p, "MISSING_PARAMETER", "regulator_device");
  p = minimal();
  p.set("camera", "uvc");
  expect_refused(p, "INVALID_PARAMETER", "camera");
}

TEST(HardwareParams, FactoryBuildsAnUnconfiguredDriverWithoutTouchingTheDevice) {
  DriverParams p = minimal();
  p.set("regulator_port", "1");  // nothing listens there: construction must not connect
  p.set("regulator_max_kpa", "60");
  p.set("limit_max_kpa", "50");
  auto d = make_driver("hardware", p);
  EXPECT_EQ(d->kind(), "hardware");
  EXPECT_EQ(d->state(), DriverState::kUnconfigured);
  EXPECT_FALSE(d->capabilities().has_camera);
  EXPECT_FALSE(d->capabilities().has_rig);
  EXPECT_DOUBLE_EQ(d->capabilities().max_pressure_kpa, 60.0);
  EXPECT_DOUBLE_EQ(d->limits().max_kpa, 50.0);
  const Status s = d->configure();
  EXPECT_EQ(s.reason, "DEVICE_UNREACHABLE");
  EXPECT_NE(s.detail.find("127.0.0.1:1"), std::string::npos) << s.detail;
}

}  // namespace
}  // namespace spg::drivers
