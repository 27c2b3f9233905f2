#pragma once
// The devices a real gripper cell is built from, each behind its own small interface, so that the
// hardware driver (drivers/src/hardware) composes them and each is tested on its own against a peer
// (a Modbus server, a video file). These classes do not enforce limits, states or locking: the
// Driver base above them does (driver.hpp). Failures are values (Status / Result) with stable
// reasons; a device never throws across this interface.
#include <cstdint>
#include <optional>
#include <string>

#include "spg/drivers/driver.hpp"

namespace spg::drivers {

/// A stereo camera: one side-by-side device (split into two views), two devices, or a video file
/// / image sequence read through the same capture code.
class CameraDevice {
 public:
  virtual ~CameraDevice() = default;
  /// Opens (or reopens) the device. Failure reason "CAMERA_OPEN_FAILED" with the device named.
  virtual Status open() = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  /// The next stereo pair; Frame::images set, Frame::stamp_ns in steady_clock nanoseconds,
  /// Frame::pressure_kpa NaN (the driver fills it). "CAMERA_LOST" when a read fails or no frame
  /// arrives within the frame timeout (detail says which).
  virtual Result<Frame> grab() = 0;
  /// The stereo calibration loaded from the configured file, if any.
  virtual std::optional<vision::StereoCalibration> calibration() const = 0;
  /// Human: "uvc /dev/video2 2560x720 side-by-side MJPG 30 fps".
  virtual std::string describe() const = 0;
};

/// A pressure regulator channel (set-point out, measured pressure in, optional vent and alarm).
class RegulatorDevice {
 public:
  virtual ~RegulatorDevice() = default;
  /// Connects (or reconnects). "DEVICE_UNREACHABLE" with the address named.
  virtual Status connect() = 0;
  virtual void disconnect() = 0;
  virtual bool connected() const = 0;
  virtual Status write_setpoint_kpa(double pressure_kpa) = 0;
  virtual Result<double> read_pressure_kpa() = 0;
  /// Vent coil or a 0 kPa set-point, whichever the register map provides.
  virtual Status vent() = 0;
  /// ok, or "REGULATOR_ALARM" with the active alarm bits named.
  virtual Status read_alarm() = 0;
  virtual double min_pressure_kpa() const = 0;
  virtual double max_pressure_kpa() const = 0;
  virtual std::string describe() const = 0;
};

/// A calibration rig: a linear stage that imposes a tip deflection and a load cell.
class RigDevice {
 public:
  virtual ~RigDevice() = default;
  virtual Status connect() = 0;
  virtual void disconnect() = 0;
  /// Returns when the stage is there: "RIG_OUT_OF_RANGE", "RIG_STALLED", "DEVICE_LOST".
  virtual Status move_to_mm(double deflection_mm) = 0;
  virtual Result<double> read_force_n() = 0;
  virtual double max_deflection_mm() const = 0;
  virtual std::string describe() const = 0;
};

}  // namespace spg::drivers
