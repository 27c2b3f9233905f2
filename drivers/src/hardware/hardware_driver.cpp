// The hardware driver: regulators, an optional camera and an optional rig (hardware.hpp).
#include <algorithm>
#include <cmath>

#include "spg/core/error.hpp"
#include "spg/drivers/hardware.hpp"

namespace spg::drivers {

HardwareDriver::HardwareDriver(HardwareDevices devices) : dev_(std::move(devices)) {
  const size_t n = dev_.regulators.size();
  if (n < 1 || n > 2 || !dev_.regulators[0] || !dev_.regulators[n - 1]) {
    throw InvalidArgument("INVALID_PARAMETER", "the hardware driver needs one or two regulators");
  }
}

HardwareDriver::~HardwareDriver() {
  for (auto& r : dev_.regulators) {
    if (r->connected()) {
      r->vent();  // never connect just to vent: a driver that was never configured opened nothing
    }
  }
  disconnect_all();
}

Capabilities HardwareDriver::capabilities() const {
  Capabilities c;
  c.min_pressure_kpa = -1e300;
  c.max_pressure_kpa = 1e300;
  std::string regs;
  for (const auto& r : dev_.regulators) {
    c.min_pressure_kpa = std::max(c.min_pressure_kpa, r->min_pressure_kpa());
    c.max_pressure_kpa = std::min(c.max_pressure_kpa, r->max_pressure_kpa());
    regs += (regs.empty() ? "" : "; ") + r->describe();
  }
  c.pressure_resolution_kpa = dev_.pressure_resolution_kpa;
  c.per_side_pressure = dev_.regulators.size() == 2;
  c.has_camera = dev_.camera != nullptr;
  c.camera_gives_images = c.has_camera;
  c.has_rig = dev_.rig != nullptr;
  c.rig_max_deflection_mm = c.has_rig ? dev_.rig->max_deflection_mm() : 0.0;
  c.load_cell_resolution_n = c.has_rig ? dev_.load_cell_resolution_n : 0.0;
  c.rig_side = dev_.rig_side;
  const char* rig_finger = dev_.rig_side == RigSide::kLeft ? "left" : "right";
  c.description =
      "hardware: " + regs + (c.has_camera ? "; " + dev_.camera->describe() : "; no camera") +
      (c.has_rig ? "; " + dev_.rig->describe() + " on the " + rig_finger + " finger" : "");
  return c;
}

std::optional<vision::StereoCalibration> HardwareDriver::calibration() const {
  return dev_.camera ? dev_.camera->calibration() : std::nullopt;
}

void HardwareDriver::disconnect_all() {
  for (auto& r : dev_.regulators) {
    r->disconnect();
  }
  if (dev_.rig) {
    dev_.rig->disconnect();
  }
  if (dev_.camera) {
    dev_.camera->close();
  }
}

Status HardwareDriver::vent_all() {
  Status first;
  for (auto& r : dev_.regulators) {
    Status s = r->vent();
    if (!s.ok && first.ok) {
      first = s;
    }
  }
  commanded_kpa_ = 0.0;
  return first;
}

Status HardwareDriver::lost(const Status& s) {
  vent_all();  // best effort: the device that failed may still take the vent, the others will
  return fail(s.reason, s.detail);
}

Status HardwareDriver::do_configure() {
  disconnect_all();  // a reconfigure after a failure starts from fresh connections
  for (auto& r : dev_.regulators) {
    if (Status s = r->connect(); !s.ok) {
      disconnect_all();
      return s;
    }
  }
  if (Status s = vent_all(); !s.ok) {
    disconnect_all();
    return s;
  }
  if (dev_.rig) {
    if (Status s = dev_.rig->connect(); !s.ok) {
      disconnect_all();
      return s;
    }
  }
  if (dev_.camera) {
    if (Status s = dev_.camera->open(); !s.ok) {
      disconnect_all();
      return s;
    }
  }
  return Status::success();
}

Status HardwareDriver::do_activate() {
  if (Status s = vent_all(); !s.ok) {
    return lost(s);
  }
  for (auto& r : dev_.regulators) {
    if (Status s = r->read_alarm(); !s.ok) {
      return lost(s);
    }
  }
  return Status::success();
}

Status HardwareDriver::do_deactivate() { return Status::success(); }

Status HardwareDriver::do_set_pressure_kpa(double pressure_kpa) {
  for (auto& r : dev_.regulators) {
    if (Status s = r->write_setpoint_kpa(pressure_kpa); !s.ok) {
      return s.reason == "VALUE_NOT_REPRESENTABLE" ? s : lost(s);
    }
  }
  commanded_kpa_ = pressure_kpa;
  return Status::success();
}

Result<double> HardwareDriver::do_read_pressure_kpa() {
  double worst = kNaN;
  for (auto& r : dev_.regulators) {
    const auto p = r->read_pressure_kpa();
    if (!p.ok()) {
      return Result<double>::failure(lost(p.status));
    }
    if (Status a = r->read_alarm(); !a.ok) {
      return Result<double>::failure(lost(a));
    }
    if (std::isnan(worst) ||
        std::abs(p.value - commanded_kpa_) > std::abs(worst - commanded_kpa_)) {
      worst = p.value;
    }
  }
  return Result<double>::success(worst);
}

Status HardwareDriver::do_vent() {
  Status s = vent_all();
  return s.ok ? s : fail(s.reason, s.detail);
}

Result<Frame> HardwareDriver::do_capture() {
  if (!dev_.camera) {
    return Result<Frame>::failure(
        Status::failure("NO_CAMERA", "the hardware driver has no camera"));
  }
  Result<Frame> f = dev_.camera->grab();
  if (!f.ok()) {
    return Result<Frame>::failure(lost(f.status));
  }
  const auto p = do_read_pressure_kpa();
  if (!p.ok()) {
    return Result<Frame>::failure(p.status);
  }
  f.value.pressure_kpa = p.value;
  return f;
}

Status HardwareDriver::do_rig_move_to_mm(double deflection_mm) {
  if (!dev_.rig) {
    return Driver::do_rig_move_to_mm(deflection_mm);
  }
  Status s = dev_.rig->move_to_mm(deflection_mm);
  if (s.ok || s.reason == "RIG_OUT_OF_RANGE" || s.reason == "RIG_STALLED" ||
      s.reason == "VALUE_NOT_REPRESENTABLE") {
    return s;
  }
  return lost(s);
}

Result<double> HardwareDriver::do_rig_read_force_n() {
  if (!dev_.rig) {
    return Driver::do_rig_read_force_n();
  }
  auto f = dev_.rig->read_force_n();
  if (!f.ok()) {
    return Result<double>::failure(lost(f.status));
  }
  return f;
}

}  // namespace spg::drivers
