#pragma once
// The hardware driver (kind "hardware"): a real gripper cell composed of devices (devices.hpp):
// one regulator shared by both SPAs or one per SPA, an optional stereo camera and an optional
// calibration rig. Limits, states and locking stay in the Driver base.
//
// - configure(): connects the regulators (and the rig, opens the camera) and vents.
//   "DEVICE_UNREACHABLE" (or "CAMERA_OPEN_FAILED") naming the device; nothing is left half open.
// - activate(): vents, checks the alarm register; deactivate() (after the base's vent) keeps the
//   connections; the destructor vents what it can and disconnects.
// - Any failed transaction during an operation puts the driver in kError (DEVICE_LOST,
//   DEVICE_EXCEPTION, REGULATOR_ALARM, CAMERA_LOST with the device's detail), after it tried to
//   vent every regulator. Recovery is configure() + activate() (the daemon's supervisor does it
//   with a back-off).
// - Two channels: both are commanded the same pressure (the Driver interface has one pressure);
//   read_pressure_kpa() reports the channel farthest from the command, so that a settle rule waits
//   for both.
#include <memory>
#include <string>
#include <vector>

#include "spg/drivers/devices.hpp"
#include "spg/drivers/driver.hpp"
#include "spg/drivers/params.hpp"

namespace spg::drivers {

/// The camera hook: builds the video camera (camera.hpp) from the driver parameters named
/// `camera.*` (passed unchanged), or returns nullptr for `camera: none` or no camera key at all.
/// Throws InvalidArgument for a bad camera parameter (drivers/src/hardware/camera_factory.cpp).
std::unique_ptr<CameraDevice> make_camera_device(const DriverParams& camera_params);

struct HardwareDevices {
  std::vector<std::unique_ptr<RegulatorDevice>> regulators;  ///< 1 (shared) or 2 (left, right)
  std::unique_ptr<CameraDevice> camera;                      ///< may be null
  std::unique_ptr<RigDevice> rig;                            ///< may be null
  double pressure_resolution_kpa = 0.1;
  double load_cell_resolution_n = 0.001;
  RigSide rig_side = RigSide::kLeft;  ///< the finger the rig blocks (key `rig_side`)
};

class HardwareDriver final : public Driver {
 public:
  /// Throws InvalidArgument("INVALID_PARAMETER") unless there are one or two regulators.
  explicit HardwareDriver(HardwareDevices devices);
  ~HardwareDriver() override;

  std::string kind() const override { return "hardware"; }
  Capabilities capabilities() const override;
  std::optional<vision::StereoCalibration> calibration() const override;

 protected:
  Status do_configure() override;
  Status do_activate() override;
  Status do_deactivate() override;
  Status do_set_pressure_kpa(double pressure_kpa) override;
  Result<double> do_read_pressure_kpa() override;
  Status do_vent() override;
  Result<Frame> do_capture() override;
  Status do_rig_move_to_mm(double deflection_mm) override;
  Result<double> do_rig_read_force_n() override;

 private:
  Status vent_all();
  Status lost(const Status& s);  ///< vents (best effort) and fail()s with s
  void disconnect_all();

  HardwareDevices dev_;
  double commanded_kpa_ = 0.0;
};

/// Keys: `pressure_channels` (1 | 2), the Modbus keys (modbus.hpp, docs/hardware.md), `rig`
/// (none | modbus), `camera` / `camera.*` (to make_camera_device). Throws InvalidArgument.
std::unique_ptr<Driver> make_hardware_driver(const DriverParams& params);

}  // namespace spg::drivers
