#pragma once
// Test-only helpers of tests/hardware: the tests' CommandKey and a regulator register map.
#include "spg/drivers/driver.hpp"
#include "spg/drivers/modbus.hpp"

namespace spg::drivers {

/// The test suite's CommandKey (driver.hpp); nothing outside tests/ defines this.
struct TestAccess {
  static CommandKey key() { return {}; }
};

}  // namespace spg::drivers

namespace spg::test {

inline drivers::CommandKey test_key() { return drivers::TestAccess::key(); }

/// 127.0.0.1:port, unit 1, short timeout.
inline drivers::ModbusEndpoint local_endpoint(int port, int timeout_ms = 100, int retries = 2) {
  drivers::ModbusEndpoint e;
  e.port = port;
  e.timeout_ms = timeout_ms;
  e.retries = retries;
  return e;
}

/// Set-point holding 0 and pressure input 0, uint16 in 0.1 kPa counts; vent coil 0; alarms in
/// input register 5 (bit 0 OVERPRESSURE, bit 2 SUPPLY_LOW).
inline drivers::RegulatorMap counts_map() {
  drivers::RegulatorMap m;
  m.setpoint.address = 0;
  m.setpoint.scale = 0.1;
  m.pressure.address = 0;
  m.pressure.table = drivers::RegisterTable::kInput;
  m.pressure.scale = 0.1;
  m.vent_coil = 0;
  m.status.address = 5;
  m.status.table = drivers::RegisterTable::kInput;
  m.alarm_bits = {{0, "OVERPRESSURE"}, {2, "SUPPLY_LOW"}};
  return m;
}

}  // namespace spg::test
