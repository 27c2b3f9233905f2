#pragma once
// Modbus devices (libmodbus): a pressure regulator channel and a calibration rig, each described by
// a register map from the driver parameters (docs/hardware.md). The map of a real device comes
// from its manual; nothing here knows a vendor.
//
// Values: a register value is one 16-bit register (uint16 / int16) or two (float32, IEEE 754, in
// the map's word order); the physical value is raw * scale + offset (kPa, mm, N), and a command is
// written as (value - offset) / scale, rounded for 16-bit registers.
//
// Transactions are retried (`retries`) on timeouts, lost connections (TCP: reconnect first) and the
// exception responses "server device failure", "acknowledge" and "server device busy"; the other
// exceptions (illegal function, address, value) fail at once. Failures are values:
// "DEVICE_UNREACHABLE" (connect), "DEVICE_LOST" (no answer after the retries),
// "DEVICE_EXCEPTION" (an exception response, its code named), "VALUE_NOT_REPRESENTABLE".
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "spg/drivers/devices.hpp"
#include "spg/drivers/params.hpp"

namespace spg::drivers {

enum class ModbusTransport { kTcp, kRtu };

/// Where a device is and how patient to be with it.
struct ModbusEndpoint {
  ModbusTransport transport = ModbusTransport::kTcp;
  std::string host = "127.0.0.1";  ///< TCP
  int port = 502;
  std::string device;  ///< RTU: /dev/ttyUSB0
  int baud = 19200;
  char parity = 'N';  ///< N, E, O
  int data_bits = 8;
  int stop_bits = 1;
  int unit_id = 1;       ///< Modbus slave / unit id
  int timeout_ms = 200;  ///< response timeout of one transaction
  int retries = 2;       ///< extra attempts after a failed transaction
  /// Devices with the same link key share one connection (two regulators on one RTU bus).
  std::string link_key() const;
  std::string describe() const;  ///< "tcp 127.0.0.1:502 unit 1"
};

enum class RegisterTable { kHolding, kInput };
enum class ValueType { kUint16, kInt16, kFloat32 };
/// float32: kHighFirst = the register with the high 16 bits first ("ABCD"), kLowFirst ("CDAB").
enum class WordOrder { kHighFirst, kLowFirst };

/// One value in the register map.
struct RegisterValue {
  int address = -1;  ///< 0-based protocol address; -1: not mapped
  RegisterTable table = RegisterTable::kHolding;
  ValueType type = ValueType::kUint16;
  WordOrder word_order = WordOrder::kHighFirst;
  double scale = 1.0;  ///< physical = raw * scale + offset
  double offset = 0.0;
  bool mapped() const { return address >= 0; }
  int count() const { return type == ValueType::kFloat32 ? 2 : 1; }
};

/// Raw registers for a physical value; "VALUE_NOT_REPRESENTABLE" outside a 16-bit type's range.
Result<std::vector<uint16_t>> encode_value(const RegisterValue& map, double value);
/// The physical value of raw registers (count() of them).
double decode_value(const RegisterValue& map, const uint16_t* regs);

struct AlarmBit {
  int bit = 0;  ///< 0 = least significant
  std::string name;
};

struct RegulatorMap {
  RegisterValue setpoint;  ///< holding register(s), kPa
  RegisterValue pressure;  ///< measured pressure, kPa, input or holding
  int vent_coil = -1;      ///< -1: none; else written ON to vent, OFF before the next set-point
  double vent_setpoint_kpa = 0.0;  ///< the set-point written to vent
  RegisterValue status;            ///< optional alarm register (uint16)
  std::vector<AlarmBit> alarm_bits;
  double min_kpa = 0.0;  ///< device range (capabilities)
  double max_kpa = 100.0;
  double resolution_kpa = 0.1;
};

struct ModbusRegulatorConfig {
  std::string name = "regulator";
  ModbusEndpoint endpoint;
  RegulatorMap map;
};

struct RigMap {
  RegisterValue position_setpoint;  ///< holding, mm of imposed tip deflection
  RegisterValue position;           ///< feedback, mm
  RegisterValue force;              ///< load cell, N
  double tolerance_mm = 0.02;       ///< "there" when |feedback - target| <= this
  int move_timeout_ms = 10000;      ///< else RIG_STALLED
  int poll_ms = 20;
  double max_deflection_mm = 10.0;
  double load_cell_resolution_n = 0.001;
};

struct ModbusRigConfig {
  ModbusEndpoint endpoint;
  RigMap map;
};

/// Parses the keys of one regulator channel: `<prefix>_<key>` first, then each fallback prefix
/// in order (connection keys also `modbus_<key>`). Throws InvalidArgument naming the key.
ModbusRegulatorConfig regulator_config_from_params(const DriverParams& params,
                                                   const std::vector<std::string>& prefixes);
ModbusRigConfig rig_config_from_params(const DriverParams& params);
/// Every key the Modbus part of the hardware driver knows (for check_known).
std::vector<std::string> modbus_param_keys();

/// A regulator / rig on its own connection.
std::unique_ptr<RegulatorDevice> make_modbus_regulator(const ModbusRegulatorConfig& config);
std::unique_ptr<RigDevice> make_modbus_rig(const ModbusRigConfig& config);

}  // namespace spg::drivers
