// make_hardware_driver: the hardware driver's devices from the driver parameters.
#include "hardware/modbus_link.hpp"
#include "spg/core/error.hpp"
#include "spg/drivers/hardware.hpp"

namespace spg::drivers {
namespace {
bool is_camera_key(const std::string& key) {
  return key == "camera" || key.rfind("camera.", 0) == 0;
}
}  // namespace

std::unique_ptr<Driver> make_hardware_driver(const DriverParams& params) {
  DriverParams own, camera;
  for (const auto& kv : params.values()) {
    (is_camera_key(kv.first) ? camera : own).set(kv.first, kv.second);
  }
  std::vector<std::string> known = modbus_param_keys();
  known.push_back("pressure_channels");
  known.push_back("rig");
  known.push_back("rig_side");
  own.check_known("hardware", known);

  HardwareDevices dev;
  ModbusLinkPool links;
  const long channels = own.get_int("pressure_channels", 1, 1, 2);
  std::vector<std::vector<std::string>> scopes;
  if (channels == 1) {
    scopes = {{"regulator_"}};
  } else {
    scopes = {{"left_regulator_", "regulator_"}, {"right_regulator_", "regulator_"}};
  }
  double resolution = 0.0;
  for (const auto& scope : scopes) {
    const ModbusRegulatorConfig cfg = regulator_config_from_params(own, scope);
    resolution = std::max(resolution, cfg.map.resolution_kpa);
    dev.regulators.push_back(
        make_modbus_regulator(cfg.name, links.get(cfg.endpoint), cfg.map, cfg.endpoint.unit_id));
  }
  dev.pressure_resolution_kpa = resolution;
  if (own.get_choice("rig", "none", {"none", "modbus"}) == "modbus") {
    const ModbusRigConfig rig = rig_config_from_params(own);
    dev.load_cell_resolution_n = rig.map.load_cell_resolution_n;
    dev.rig = make_modbus_rig(links.get(rig.endpoint), rig.map, rig.endpoint.unit_id);
  }
  // Where the rig is mounted, not how it is reached: the finger it blocks.
  dev.rig_side = own.get_choice("rig_side", "left", {"left", "right"}) == "left" ? RigSide::kLeft
                                                                                 : RigSide::kRight;
  dev.camera = make_camera_device(camera);
  return std::make_unique<HardwareDriver>(std::move(dev));
}

}  // namespace spg::drivers
