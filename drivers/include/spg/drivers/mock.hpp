#pragma once
// The mock gripper: a physical simulation with ground truth (docs/drivers.md).
//
// - Two SPAs whose tip force follows an SpaModel line F = a(P) * d + b(P) (per side scaled and
//   offset for asymmetry). Outside the model's calibrated 0..10 mm the line is extended; below the
//   lowest calibrated pressure b is scaled toward 0 at 0 kPa (a kept), so 0 kPa rests at d = 0.
// - A regulator with first-order pressure dynamics (time constant, Gaussian sensor noise, sensor
//   resolution). Integrated analytically over simulated time.
// - An object between the tips: one of the study's four tubes (compression test table embedded in
//   drivers/src/mock/tubes.cpp), a linear spring, or none. Each side's static equilibrium:
//   free tip: F_S(d, P) = 0; touching: F_S(d, P) = F_O(d - G). Tips cannot pass the midline
//   (half the rest tip distance): there the motion is bounded. The object is free (default): with
//   unequal fingers it slides by s until both contact forces are equal (gaps G + s and G - s).
// - A stereo camera: scene built from the true geometry (tips on the x axis of camera 1, at
//   depth_mm, moving toward each other), returned as projected observations (exact + pixel noise)
//   or images rendered by the synthetic renderer.
// - A calibration rig on one side: a stage blocks that tip at an imposed deflection; a load cell
//   reads max(0, F_S) with noise and resolution (the tip leaves the load cell when F_S < 0).
// - Faults by configuration (fault_* keys) or at run time (inject()).
// - Simulated time. clock = scaled (default): real time since construction * time_scale; every call
//   advances it, whoever sleeps (the daemon and the demo). clock = stepped: simulated time advances
//   only by Driver::sleep_for_s (and rig travel), exactly by the requested amount, while the real
//   sleep lasts seconds / time_scale: deterministic and immune to a loaded machine (the tests).
//   The dynamics are the same code in both modes.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "spg/core/classify.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/drivers/driver.hpp"
#include "spg/drivers/params.hpp"
#include "spg/vision/types.hpp"

namespace spg::drivers {

enum class MockObject { kNone, kThin, kSlim, kMedium, kThick, kSpring };
enum class MockCamera { kNone, kObservations, kImages };
enum class MockClockMode { kScaled, kStepped };

/// Every field is a parameter key of the same name (docs/drivers.md lists them with defaults).
struct MockConfig {
  double time_scale = 1.0;  ///< simulated seconds per real second
  MockClockMode clock = MockClockMode::kScaled;
  unsigned seed = 1;
  // Regulator.
  double min_pressure_kpa = 0.0;
  double max_pressure_kpa = 100.0;
  double pressure_resolution_kpa = 0.1;
  double pressure_tau_s = 0.3;      ///< first-order time constant
  double pressure_noise_kpa = 0.1;  ///< 1-sigma sensor noise
  // SPAs.
  /// "surface": a smooth surface fitted to the study's raw calibration (Table 4), independent of
  /// the lines that sensing inverts; "lines": the SpaModel's own lines (model_file or default).
  std::string finger_truth = "surface";
  std::string model_file;         ///< SpaModel text file; empty: default_srt_m3064_model()
  double left_force_scale = 1.0;  ///< F_left = scale * F_model + offset
  double left_force_offset_n = 0.0;
  double right_force_scale = 1.0;
  double right_force_offset_n = 0.0;
  // Object.
  MockObject object = MockObject::kMedium;
  double object_width_mm = 20.9;
  double gap_mm = 1.4;  ///< rest gap G per side (same both sides)
  double spring_stiffness_n_per_mm = 0.5;
  /// A tube's static curve is its compression table smoothed over +- this many mm (its 0.1 mm
  /// detail is the load cell's noise, not the tube's); 0: the table interpolated linearly.
  double tube_smoothing_mm = 0.2;
  double rest_tip_distance_mm = 23.7;  ///< used only when object = none
  double object_creep = 0.15;          ///< extra force share of a sudden loading, relaxing
  double object_creep_tau_s = 2.0;     ///< creep (relaxation) time constant
  double object_hysteresis = 0.1;      ///< unloading loses this share of the force near 0 mm
  /// The object is free along the squeeze axis: with unequal fingers it slides until the two
  /// contact forces balance (false: held at the centre, each side squeezes it on its own).
  bool object_free = true;
  // Camera.
  MockCamera camera = MockCamera::kObservations;
  double depth_mm = 190.0;      ///< tips' depth in camera 1
  double pixel_noise_px = 0.3;  ///< 1-sigma, observations and rendered images
  /// Scale of the error of the calibration the pipeline gets (calibration()) against the one the
  /// camera renders with: per seed, focal lengths 1-sigma 0.3 %, principal points 1.5 px (the
  /// vertical ones together, so rows stay consistent), baseline 0.3 %, times this (0: the
  /// pipeline gets the exact calibration).
  double calibration_error = 1.0;
  double image_noise = 2.0;               ///< grey-level noise of rendered images (1-sigma)
  double occlusion_deformation_mm = 4.0;  ///< tips sink into the object beyond this deformation
  std::string calibration_file;           ///< empty: vision::study_calibration()
  // Rig.
  bool rig = true;
  std::string rig_side = "left";
  double rig_max_deflection_mm = 10.0;
  double rig_speed_mm_per_s = 2.0;
  double load_cell_noise_n = 0.002;  ///< 1-sigma
  double load_cell_resolution_n = 0.001;
  // Faults present from the start.
  bool fault_camera_lost = false;
  bool fault_sensor_stuck = false;
  double fault_leak_kpa_per_s = 0.0;  ///< pressure sags at this rate after reaching the command
  double fault_slow_settling = 1.0;   ///< factor on the time constant
  double fault_rig_stall_mm = kNaN;   ///< the stage stalls at this deflection

  /// Throws InvalidArgument ("UNKNOWN_PARAMETER", "INVALID_PARAMETER") naming the key.
  static MockConfig from_params(const DriverParams& params);
  static std::vector<std::string> keys();
};

enum class MockFault { kCameraLost, kSensorStuck, kLeak, kSlowSettling, kRigStall };

/// One side's truth.
struct MockSideTruth {
  double deflection_mm = 0.0;   ///< tip deflection toward the object
  double force_n = 0.0;         ///< SPA tip force (= object force when touching)
  double deformation_mm = 0.0;  ///< delta_O = deflection - gap when touching, else 0
  bool touching = false;
  bool at_midline = false;  ///< motion bounded by the midline
  double gap_mm = 0.0;
  double stiffness_n_per_mm = 0.0;  ///< the object's static stiffness at deformation_mm
  cv::Vec3d tip_mm;                 ///< in camera 1's frame
  cv::Vec3d edge_mm;                ///< object's outer edge on this side (deformed)
};

struct MockTruth {
  double sim_time_s = 0.0;
  double commanded_kpa = 0.0;
  double true_pressure_kpa = 0.0;
  double object_width_mm = kNaN;  ///< NaN without object
  double rest_tip_distance_mm = 0.0;
  double tip_distance_mm = 0.0;
  MockSideTruth left;
  MockSideTruth right;
  double rig_position_mm = kNaN;  ///< NaN: stage not engaged
  double object_shift_mm = 0.0;   ///< a free object's slide toward the right tip (object_free)
};

/// A stepwise compression test as a load-cell stage would run it (the study's: 0.1..6 mm).
struct CompressionTestPlan {
  double step_mm = 0.1;
  int steps = 60;
  double speed_mm_per_s = 0.1;  ///< stage speed between steps
  double hold_s = 1.0;          ///< hold before each reading
  unsigned seed = 1;            ///< load cell noise
};

/// The mock's object (config.object, with its creep and hysteresis) measured by a simulated
/// compression test with the config's load cell noise and resolution: a template derived from
/// the mock, independent of the table that defines it. Label: "thin", ..., "spring".
StiffnessTemplate simulated_compression_test(const MockConfig& config,
                                             const CompressionTestPlan& plan = {});

/// The static force (N) of the config's object as a function of its deformation (mm), built once:
/// the backbone B its truth follows, relaxed and freshly loaded (no creep, no hysteresis); 0
/// without an object.
std::function<double(double)> mock_static_curve(const MockConfig& config);

/// The mock's four tubes (thin, slim, medium, thick), each measured by
/// simulated_compression_test() with the config's creep, hysteresis and load cell (the config's
/// object is ignored; plan.seed is the config's seed): the templates the daemon seeds on the mock.
std::vector<StiffnessTemplate> mock_tube_templates(const MockConfig& config);

class MockDriver final : public Driver {
 public:
  explicit MockDriver(MockConfig config);
  ~MockDriver() override;

  std::string kind() const override { return "mock"; }
  Capabilities capabilities() const override;
  /// The calibration the pipeline gets: the camera's own, perturbed (calibration_error).
  std::optional<vision::StereoCalibration> calibration() const override;
  /// The calibration the camera renders with (the truth).
  const vision::StereoCalibration& true_calibration() const;

  /// Simulated steady clock: steady_clock at construction + simulated time (see clock).
  int64_t now_ns() const override;
  /// Sleeps seconds / time_scale of real time; seconds of simulated time pass.
  void sleep_for_s(double seconds) const override;

  // Test hooks (thread safe).
  MockTruth truth() const;
  const MockConfig& config() const noexcept;
  /// The SPA model the mock's left / right actuators follow (before per-side scale and offset).
  const SpaModel& model() const;
  /// Turns a fault on at run time. value: leak rate (kPa/s), settling factor, stall
  /// deflection (mm); ignored for camera lost / sensor stuck.
  void inject(MockFault fault, double value = 0.0);
  void clear_faults();
  /// True equilibrium for one side at a pressure (no dynamics, no noise): for hand checks.
  MockSideTruth solve_side(bool left, double pressure_kpa) const;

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
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spg::drivers
