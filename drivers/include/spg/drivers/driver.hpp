#pragma once
// The hardware boundary: one interface for the gripper's pressure regulator, stereo camera and
// (optional) calibration rig. Implementations: mock (physical simulation), replay (recorded
// sweeps).
//
// Lifecycle (modelled on ros2_control's hardware interface):
//
//   kUnconfigured --configure()--> kInactive --activate()--> kActive
//        ^                            ^  |                      |
//        |                            |  +----deactivate()------+   (deactivate vents first)
//        +------------- kError <------+-- any device failure (reason in error_reason())
//                         |
//                         +--configure()--> kInactive   (recovery: configure again)
//
// - configure(): checks parameters, opens devices. Allowed from kUnconfigured and kError.
// - activate(): regulator at 0 kPa, camera streaming. Allowed from kInactive.
// - deactivate(): vents, then stops. Allowed from kActive (and kInactive: no-op).
// Operations (set/read pressure, capture, rig) need kActive; otherwise they fail with reason
// "NOT_ACTIVE" (or the error reason in kError). vent() is accepted in every state and always tries.
//
// Device failures are values (Status / Result), never exceptions. A device that goes away puts the
// driver in kError with a stable reason (e.g. "CAMERA_LOST", "DEVICE_LOST").
//
// Hard pressure limits are enforced here, below every caller: set_pressure_kpa() refuses any
// command outside [limits().min, limits().max] ("PRESSURE_OUT_OF_LIMITS") and nothing is sent to
// the device. Limits start at the device's capability range and can only be narrowed.
//
// Commands that move the hardware (set_pressure_kpa, vent, rig_move_to_mm) take a CommandKey. Only
// the actuation owner of the procedures layer (procedures/, spg::procedures::ActuationOwner) can
// make one, and it hands the commands out only through its Motion object: no code above this layer
// can command pressure any other way. Reads (pressure, frames, load cell, clock) need no key.
//
// Thread safety: every public call is serialised by one mutex inside the base; calls are short
// (capture may take the time of one frame), so a vent() from another thread waits at most that.
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <string>

#include "spg/vision/types.hpp"

namespace spg::procedures {
class ActuationOwner;
}

namespace spg::drivers {

struct TestAccess;  // defined by the test suite only (tests/support): driver unit tests' key

/// Permission to command the hardware; see the header comment. Copyable, but only its friends can
/// make one (the user-provided constructor also rules out aggregate initialisation).
class CommandKey {
 private:
  CommandKey() {}  // NOLINT(modernize-use-equals-default): must stay user-provided
  friend class spg::procedures::ActuationOwner;
  friend struct TestAccess;
};

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum class DriverState { kUnconfigured, kInactive, kActive, kError };
const char* to_string(DriverState state);

/// Result of an operation. ok == true: reason and detail are empty.
struct Status {
  bool ok = true;
  std::string reason;  ///< stable UPPER_SNAKE when !ok
  std::string detail;  ///< human text with the numbers
  static Status success() { return {}; }
  static Status failure(std::string reason, std::string detail) {
    return {false, std::move(reason), std::move(detail)};
  }
  explicit operator bool() const noexcept { return ok; }
};

/// A value or a failure.
template <class T>
struct Result {
  Status status;
  T value{};
  bool ok() const noexcept { return status.ok; }
  explicit operator bool() const noexcept { return status.ok; }
  static Result success(T v) { return {Status::success(), std::move(v)}; }
  static Result failure(Status s) { return {std::move(s), T{}}; }
};

/// The finger a calibration rig blocks (its stage and load cell are on that side only).
enum class RigSide { kLeft, kRight };

struct Capabilities {
  double min_pressure_kpa = 0.0;  ///< device range
  double max_pressure_kpa = 100.0;
  double pressure_resolution_kpa = 0.1;  ///< regulator / sensor resolution
  bool per_side_pressure = false;        ///< false: one regulator feeds both SPAs
  bool has_camera = false;
  bool camera_gives_images = false;  ///< frames carry images (else observations only)
  bool has_rig = false;
  double rig_max_deflection_mm = 0.0;  ///< largest deflection the rig stage can impose
  RigSide rig_side = RigSide::kLeft;   ///< the finger the rig blocks (has_rig only)
  double load_cell_resolution_n = 0.0;
  std::string description;  ///< human: "mock: medium tube, observations"
};

struct PressureLimits {
  double min_kpa = 0.0;
  double max_kpa = 100.0;
};

/// One stereo frame. At least one of images / observation is set when capture() succeeds.
struct Frame {
  /// Time of exposure in the driver's clock (Driver::now_ns()): std::chrono::steady_clock
  /// nanoseconds for real devices; the mock's simulated steady clock (see MockDriver).
  int64_t stamp_ns = 0;
  double pressure_kpa = kNaN;  ///< measured pressure at capture (NaN if unknown)
  std::optional<vision::StereoImages> images;
  std::optional<vision::StereoObservation> observation;
};

class Driver {
 public:
  virtual ~Driver() = default;
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  /// "mock", "replay", ...
  virtual std::string kind() const = 0;
  virtual Capabilities capabilities() const = 0;
  /// The camera's stereo calibration, if the driver has a camera and knows it.
  virtual std::optional<vision::StereoCalibration> calibration() const { return std::nullopt; }
  /// Object width known to the driver (replay recordings may carry it), NaN if unknown.
  virtual double object_width_hint_mm() const { return kNaN; }

  // Lifecycle.
  Status configure();
  Status activate();
  Status deactivate();
  DriverState state() const;
  /// Reason of the last failure that put the driver in kError (empty otherwise).
  std::string error_reason() const;
  std::string error_detail() const;

  /// Narrows the hard limits (intersection with the current ones); can never widen them.
  /// Fails ("INVALID_LIMITS") if min > max or a bound is not finite.
  Status narrow_pressure_limits(double min_kpa, double max_kpa);
  PressureLimits limits() const;

  // Operations.
  /// Commands the regulator. Refused outside limits ("PRESSURE_OUT_OF_LIMITS"), on NaN
  /// ("INVALID_PRESSURE"), when not active ("NOT_ACTIVE").
  Status set_pressure_kpa(CommandKey key, double pressure_kpa);
  /// Measured pressure from the sensor.
  Result<double> read_pressure_kpa();
  /// Commands 0 kPa immediately. Tried in every state.
  Status vent(CommandKey key);
  /// One stereo frame ("NO_CAMERA" if none, "CAMERA_LOST" when it went away).
  Result<Frame> capture();
  /// Moves the rig's stage to impose this tip deflection; returns when there (or failed:
  /// "NO_RIG", "RIG_OUT_OF_RANGE", "RIG_STALLED").
  Status rig_move_to_mm(CommandKey key, double deflection_mm);
  /// Load-cell force (N, >= 0 toward the SPA).
  Result<double> rig_read_force_n();

  // The driver's clock. Procedures (settling, timeouts) use it so that a simulated clock runs
  // them faster than real time through the same code.
  virtual int64_t now_ns() const;
  virtual void sleep_for_s(double seconds) const;

 protected:
  Driver() = default;
  /// For implementations: a device went away. Puts the driver in kError. Call only from do_*.
  Status fail(std::string reason, std::string detail);

  virtual Status do_configure() = 0;
  virtual Status do_activate() = 0;
  virtual Status do_deactivate() = 0;
  virtual Status do_set_pressure_kpa(double pressure_kpa) = 0;
  virtual Result<double> do_read_pressure_kpa() = 0;
  virtual Status do_vent() = 0;
  virtual Result<Frame> do_capture() = 0;
  virtual Status do_rig_move_to_mm(double deflection_mm);  ///< default: "NO_RIG"
  virtual Result<double> do_rig_read_force_n();            ///< default: "NO_RIG"

 private:
  Status check_active_locked() const;

  mutable std::mutex mutex_;
  DriverState state_ = DriverState::kUnconfigured;
  std::string error_reason_;
  std::string error_detail_;
  std::optional<PressureLimits> limits_;  ///< unset: capabilities' range
};

}  // namespace spg::drivers
