#pragma once
// The domain's settings (from the daemon's configuration: safety.*, sensing.*).
#include <cstdint>
#include <string>

namespace spg::domain {

struct SafetyLimits {
  double min_pressure_kpa = 0.0;    ///< lowest pressure ever commanded
  double max_pressure_kpa = 100.0;  ///< highest pressure ever commanded
  std::uint32_t max_sweep_steps = 50;
  std::uint32_t closed_loop_max_iterations = 10;
  double max_closed_loop_step_kpa = 10.0;
};

struct SensingDefaults {
  std::uint32_t settle_consecutive_reads = 5;
  double settle_tolerance_kpa = 0.5;
  std::uint32_t settle_timeout_ms = 5000;
  std::uint32_t frames_per_step = 1;
};

struct Settings {
  std::string gripper_id = "spg-1";
  SafetyLimits safety;
  SensingDefaults sensing;
  /// Where CalibrateCamera writes its calibration files (stereo-<op id>.yml); empty: none.
  std::string calibration_dir;
};

}  // namespace spg::domain
