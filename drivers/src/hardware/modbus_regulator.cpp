// A pressure regulator channel over Modbus (modbus.hpp, docs/hardware.md).
#include <cmath>
#include <sstream>

#include "hardware/modbus_link.hpp"

namespace spg::drivers {
namespace {

class ModbusRegulator final : public RegulatorDevice {
 public:
  ModbusRegulator(std::string name, std::shared_ptr<ModbusLink> link, RegulatorMap map, int unit)
      : name_(std::move(name)), link_(std::move(link)), map_(std::move(map)), unit_(unit) {}

  Status connect() override { return link_->connect(); }
  void disconnect() override { link_->disconnect(); }
  bool connected() const override { return link_->connected(); }

  Status write_setpoint_kpa(double pressure_kpa) override {
    if (map_.vent_coil >= 0 && coil_on_) {
      if (Status s = link_->write_coil(unit_, map_.vent_coil, false); !s.ok) {
        return named(s);
      }
      coil_on_ = false;
    }
    return write_setpoint_raw(pressure_kpa);
  }

  Result<double> read_pressure_kpa() override {
    uint16_t regs[2] = {0, 0};
    const RegisterValue& p = map_.pressure;
    if (Status s = link_->read(unit_, p.table, p.address, p.count(), regs); !s.ok) {
      return Result<double>::failure(named(s));
    }
    return Result<double>::success(decode_value(p, regs));
  }

  Status vent() override {
    // Both ways the map offers are tried; the first failure is reported.
    Status first = write_setpoint_raw(map_.vent_setpoint_kpa);
    if (map_.vent_coil >= 0) {
      Status c = link_->write_coil(unit_, map_.vent_coil, true);
      if (c.ok) {
        coil_on_ = true;
      } else if (first.ok) {
        first = named(c);
      }
    }
    return first;
  }

  Status read_alarm() override {
    if (!map_.status.mapped()) {
      return Status::success();
    }
    uint16_t word = 0;
    const RegisterValue& st = map_.status;
    if (Status s = link_->read(unit_, st.table, st.address, 1, &word); !s.ok) {
      return named(s);
    }
    std::string active;
    for (const AlarmBit& b : map_.alarm_bits) {
      if ((word >> b.bit) & 1u) {
        active += (active.empty() ? "" : ", ") + b.name + " (bit " + std::to_string(b.bit) + ")";
      }
    }
    if (active.empty()) {
      return Status::success();
    }
    std::ostringstream s;
    s << name_ << ": alarm " << active << "; status register " << st.address << " = 0x" << std::hex
      << word;
    return Status::failure("REGULATOR_ALARM", s.str());
  }

  double min_pressure_kpa() const override { return map_.min_kpa; }
  double max_pressure_kpa() const override { return map_.max_kpa; }
  std::string describe() const override {
    ModbusEndpoint e = link_->endpoint();
    e.unit_id = unit_;
    return name_ + " " + e.describe();
  }

 private:
  Status write_setpoint_raw(double kpa) {
    const auto regs = encode_value(map_.setpoint, kpa);
    if (!regs.ok()) {
      return Status::failure(regs.status.reason, name_ + ": set-point " + regs.status.detail);
    }
    return named(link_->write(unit_, map_.setpoint.address, regs.value));
  }
  Status named(Status s) const {
    if (!s.ok) {
      s.detail = name_ + ": " + s.detail;
    }
    return s;
  }

  std::string name_;
  std::shared_ptr<ModbusLink> link_;
  RegulatorMap map_;
  int unit_;
  bool coil_on_ = true;  ///< unknown at start: cleared before the first set-point
};

}  // namespace

std::unique_ptr<RegulatorDevice> make_modbus_regulator(std::string name,
                                                       std::shared_ptr<ModbusLink> link,
                                                       const RegulatorMap& map, int unit_id) {
  return std::make_unique<ModbusRegulator>(std::move(name), std::move(link), map, unit_id);
}

std::unique_ptr<RegulatorDevice> make_modbus_regulator(const ModbusRegulatorConfig& config) {
  return make_modbus_regulator(config.name, std::make_shared<ModbusLink>(config.endpoint),
                               config.map, config.endpoint.unit_id);
}

}  // namespace spg::drivers
