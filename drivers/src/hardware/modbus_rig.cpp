// The calibration rig over Modbus: a stage set-point with position feedback and a load cell.
#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

#include "hardware/modbus_link.hpp"

namespace spg::drivers {
namespace {

std::string mm(double v) {
  std::ostringstream s;
  s << v << " mm";
  return s.str();
}

class ModbusRig final : public RigDevice {
 public:
  ModbusRig(std::shared_ptr<ModbusLink> link, RigMap map, int unit)
      : link_(std::move(link)), map_(map), unit_(unit) {}

  Status connect() override { return link_->connect(); }
  void disconnect() override { link_->disconnect(); }

  Status move_to_mm(double deflection_mm) override {
    if (!(deflection_mm >= 0.0 && deflection_mm <= map_.max_deflection_mm)) {
      return Status::failure("RIG_OUT_OF_RANGE", "deflection " + mm(deflection_mm) +
                                                     " is outside [0, " +
                                                     mm(map_.max_deflection_mm) + "]");
    }
    const auto regs = encode_value(map_.position_setpoint, deflection_mm);
    if (!regs.ok()) {
      return regs.status;
    }
    if (Status s = link_->write(unit_, map_.position_setpoint.address, regs.value); !s.ok) {
      return s;
    }
    using Clock = std::chrono::steady_clock;
    const auto until = Clock::now() + std::chrono::milliseconds(map_.move_timeout_ms);
    double pos = std::nan("");
    for (;;) {
      const auto r = read(map_.position);
      if (!r.ok()) {
        return r.status;
      }
      pos = r.value;
      if (std::abs(pos - deflection_mm) <= map_.tolerance_mm) {
        return Status::success();
      }
      if (Clock::now() >= until) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(map_.poll_ms));
    }
    return Status::failure("RIG_STALLED", "stage at " + mm(pos) + " after " +
                                              std::to_string(map_.move_timeout_ms) +
                                              " ms, commanded " + mm(deflection_mm));
  }

  Result<double> read_force_n() override { return read(map_.force); }
  double max_deflection_mm() const override { return map_.max_deflection_mm; }
  std::string describe() const override {
    ModbusEndpoint e = link_->endpoint();
    e.unit_id = unit_;
    return "rig " + e.describe();
  }

 private:
  Result<double> read(const RegisterValue& v) {
    uint16_t regs[2] = {0, 0};
    if (Status s = link_->read(unit_, v.table, v.address, v.count(), regs); !s.ok) {
      return Result<double>::failure(s);
    }
    return Result<double>::success(decode_value(v, regs));
  }

  std::shared_ptr<ModbusLink> link_;
  RigMap map_;
  int unit_;
};

}  // namespace

std::unique_ptr<RigDevice> make_modbus_rig(std::shared_ptr<ModbusLink> link, const RigMap& map,
                                           int unit_id) {
  return std::make_unique<ModbusRig>(std::move(link), map, unit_id);
}

std::unique_ptr<RigDevice> make_modbus_rig(const ModbusRigConfig& config) {
  return make_modbus_rig(std::make_shared<ModbusLink>(config.endpoint), config.map,
                         config.endpoint.unit_id);
}

}  // namespace spg::drivers
