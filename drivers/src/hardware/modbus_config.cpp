// Register maps and endpoints from the driver parameters (docs/hardware.md lists the keys).
#include <sstream>

#include "spg/core/error.hpp"
#include "spg/drivers/modbus.hpp"

namespace spg::drivers {
namespace {

const std::vector<std::string> kConnectionKeys = {
    "transport", "host",      "port",    "device",     "baud",   "parity",
    "data_bits", "stop_bits", "unit_id", "timeout_ms", "retries"};
const std::vector<std::string> kRegulatorKeys = {
    "setpoint_register", "setpoint_type",  "setpoint_scale", "setpoint_offset",
    "pressure_register", "pressure_table", "pressure_type",  "pressure_scale",
    "pressure_offset",   "word_order",     "vent_coil",      "vent_setpoint_kpa",
    "status_register",   "status_table",   "alarm_bits",     "min_kpa",
    "max_kpa",           "resolution_kpa"};
const std::vector<std::string> kRigKeys = {"position_setpoint_register",
                                           "position_setpoint_type",
                                           "position_setpoint_scale",
                                           "position_setpoint_offset",
                                           "position_register",
                                           "position_table",
                                           "position_type",
                                           "position_scale",
                                           "position_offset",
                                           "force_register",
                                           "force_table",
                                           "force_type",
                                           "force_scale",
                                           "force_offset",
                                           "word_order",
                                           "tolerance_mm",
                                           "move_timeout_ms",
                                           "poll_ms",
                                           "max_deflection_mm",
                                           "load_cell_resolution_n"};

/// A key looked up under prefixes in order; errors name the first prefix's spelling when absent.
class Scope {
 public:
  Scope(const DriverParams& p, std::vector<std::string> prefixes)
      : p_(p), prefixes_(std::move(prefixes)) {}
  std::string key(const std::string& k) const {
    for (const auto& pre : prefixes_) {
      if (p_.has(pre + k)) {
        return pre + k;
      }
    }
    return prefixes_.front() + k;
  }
  double num(const std::string& k, double fallback, double lo, double hi) const {
    return p_.get_double(key(k), fallback, lo, hi);
  }
  int integer(const std::string& k, long fallback, long lo, long hi) const {
    return static_cast<int>(p_.get_int(key(k), fallback, lo, hi));
  }
  std::string choice(const std::string& k, const std::string& fallback,
                     const std::vector<std::string>& choices) const {
    return p_.get_choice(key(k), fallback, choices);
  }
  std::string text(const std::string& k, const std::string& fallback) const {
    return p_.get_string(key(k), fallback);
  }
  const DriverParams& params() const { return p_; }

 private:
  const DriverParams& p_;
  std::vector<std::string> prefixes_;
};

ModbusEndpoint endpoint_of(const Scope& s) {
  ModbusEndpoint e;
  e.transport = s.choice("transport", "tcp", {"tcp", "rtu"}) == "tcp" ? ModbusTransport::kTcp
                                                                      : ModbusTransport::kRtu;
  e.host = s.text("host", e.host);
  e.port = s.integer("port", e.port, 1, 65535);
  e.device = s.text("device", e.device);
  if (e.transport == ModbusTransport::kRtu && e.device.empty()) {
    throw InvalidArgument("MISSING_PARAMETER",
                          "required parameter '" + s.key("device") + "' is missing (rtu)");
  }
  e.baud = s.integer("baud", e.baud, 300, 4000000);
  e.parity = s.choice("parity", "N", {"N", "E", "O"})[0];
  e.data_bits = s.integer("data_bits", e.data_bits, 5, 8);
  e.stop_bits = s.integer("stop_bits", e.stop_bits, 1, 2);
  e.unit_id = s.integer("unit_id", e.unit_id, 0, 247);
  e.timeout_ms = s.integer("timeout_ms", e.timeout_ms, 1, 60000);
  e.retries = s.integer("retries", e.retries, 0, 10);
  return e;
}

RegisterValue value_of(const Scope& s, const std::string& name, bool required,
                       RegisterTable default_table, bool table_choice) {
  RegisterValue v;
  const std::string reg = name + "_register";
  if (required && !s.params().has(s.key(reg))) {
    throw InvalidArgument("MISSING_PARAMETER",
                          "required parameter '" + s.key(reg) + "' is missing");
  }
  v.address = s.integer(reg, -1, -1, 65535);
  v.table = default_table;
  if (table_choice) {
    const std::string fallback = default_table == RegisterTable::kInput ? "input" : "holding";
    v.table = s.choice(name + "_table", fallback, {"input", "holding"}) == "input"
                  ? RegisterTable::kInput
                  : RegisterTable::kHolding;
  }
  const std::string type = s.choice(name + "_type", "uint16", {"uint16", "int16", "float32"});
  v.type = type == "uint16"  ? ValueType::kUint16
           : type == "int16" ? ValueType::kInt16
                             : ValueType::kFloat32;
  v.word_order = s.choice("word_order", "high_first", {"high_first", "low_first"}) == "high_first"
                     ? WordOrder::kHighFirst
                     : WordOrder::kLowFirst;
  v.scale = s.num(name + "_scale", 1.0, -1e9, 1e9);
  if (v.scale == 0.0) {
    throw InvalidArgument("INVALID_PARAMETER",
                          "parameter '" + s.key(name + "_scale") + "' must not be 0");
  }
  v.offset = s.num(name + "_offset", 0.0, -1e9, 1e9);
  return v;
}

std::vector<AlarmBit> alarm_bits_of(const Scope& s) {
  std::vector<AlarmBit> bits;
  const std::string key = s.key("alarm_bits");
  std::stringstream in(s.text("alarm_bits", ""));
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto colon = item.find(':');
    const std::string num = item.substr(0, colon);
    const std::string name = colon == std::string::npos ? "" : item.substr(colon + 1);
    const auto b = num.find_first_not_of(' ');
    const bool digits =
        b != std::string::npos && num.find_first_not_of("0123456789 ", b) == std::string::npos;
    if (!digits || name.empty() || std::stoi(num) > 15) {
      throw InvalidArgument("INVALID_PARAMETER", "parameter '" + key + "': item '" + item +
                                                     "' is not BIT:NAME with BIT 0..15");
    }
    bits.push_back({std::stoi(num), name});
  }
  return bits;
}

}  // namespace

ModbusRegulatorConfig regulator_config_from_params(const DriverParams& params,
                                                   const std::vector<std::string>& prefixes) {
  std::vector<std::string> conn = prefixes;
  conn.push_back("modbus_");
  const Scope c(params, conn), m(params, prefixes);
  ModbusRegulatorConfig cfg;
  cfg.name = prefixes.front().substr(0, prefixes.front().size() - 1);
  cfg.endpoint = endpoint_of(c);
  RegulatorMap& r = cfg.map;
  r.setpoint = value_of(m, "setpoint", true, RegisterTable::kHolding, false);
  r.pressure = value_of(m, "pressure", true, RegisterTable::kInput, true);
  r.vent_coil = m.integer("vent_coil", -1, -1, 65535);
  r.status = value_of(m, "status", false, RegisterTable::kInput, true);
  r.status.type = ValueType::kUint16;
  r.status.scale = 1.0;
  r.status.offset = 0.0;
  r.alarm_bits = alarm_bits_of(m);
  r.min_kpa = m.num("min_kpa", r.min_kpa, -100.0, 1000.0);
  r.max_kpa = m.num("max_kpa", r.max_kpa, -100.0, 1000.0);
  if (r.min_kpa >= r.max_kpa) {
    throw InvalidArgument("INVALID_PARAMETER", "parameter '" + m.key("min_kpa") +
                                                   "' must be below '" + m.key("max_kpa") + "'");
  }
  r.vent_setpoint_kpa = m.num("vent_setpoint_kpa", 0.0, r.min_kpa, r.max_kpa);
  r.resolution_kpa = m.num("resolution_kpa", r.resolution_kpa, 0.0, 100.0);
  return cfg;
}

ModbusRigConfig rig_config_from_params(const DriverParams& params) {
  const Scope c(params, {"rig_", "modbus_"}), m(params, {"rig_"});
  ModbusRigConfig cfg;
  cfg.endpoint = endpoint_of(c);
  RigMap& r = cfg.map;
  r.position_setpoint = value_of(m, "position_setpoint", true, RegisterTable::kHolding, false);
  r.position = value_of(m, "position", true, RegisterTable::kInput, true);
  r.force = value_of(m, "force", true, RegisterTable::kInput, true);
  r.tolerance_mm = m.num("tolerance_mm", r.tolerance_mm, 1e-6, 10.0);
  r.move_timeout_ms = m.integer("move_timeout_ms", r.move_timeout_ms, 1, 600000);
  r.poll_ms = m.integer("poll_ms", r.poll_ms, 1, 10000);
  r.max_deflection_mm = m.num("max_deflection_mm", r.max_deflection_mm, 0.1, 40.0);
  r.load_cell_resolution_n = m.num("load_cell_resolution_n", r.load_cell_resolution_n, 0.0, 10.0);
  return cfg;
}

std::vector<std::string> modbus_param_keys() {
  std::vector<std::string> keys;
  for (const auto& k : kConnectionKeys) {
    keys.push_back("modbus_" + k);
  }
  for (const char* pre : {"regulator_", "left_regulator_", "right_regulator_"}) {
    for (const auto& k : kConnectionKeys) {
      keys.push_back(pre + k);
    }
    for (const auto& k : kRegulatorKeys) {
      keys.push_back(pre + k);
    }
  }
  for (const auto& k : kConnectionKeys) {
    keys.push_back("rig_" + k);
  }
  for (const auto& k : kRigKeys) {
    keys.push_back("rig_" + k);
  }
  return keys;
}

}  // namespace spg::drivers
