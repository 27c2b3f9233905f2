#include <cmath>

#include "spg/core/error.hpp"
#include "spg/drivers/mock.hpp"

namespace spg::drivers {

std::vector<std::string> MockConfig::keys() {
  return {"time_scale",
          "clock",
          "seed",
          "min_pressure_kpa",
          "max_pressure_kpa",
          "pressure_resolution_kpa",
          "pressure_tau_s",
          "pressure_noise_kpa",
          "finger_truth",
          "model_file",
          "left_force_scale",
          "left_force_offset_n",
          "right_force_scale",
          "right_force_offset_n",
          "object",
          "object_width_mm",
          "gap_mm",
          "spring_stiffness_n_per_mm",
          "tube_smoothing_mm",
          "rest_tip_distance_mm",
          "object_creep",
          "object_creep_tau_s",
          "object_hysteresis",
          "object_free",
          "camera",
          "depth_mm",
          "pixel_noise_px",
          "image_noise",
          "occlusion_deformation_mm",
          "calibration_file",
          "calibration_error",
          "rig",
          "rig_side",
          "rig_max_deflection_mm",
          "rig_speed_mm_per_s",
          "load_cell_noise_n",
          "load_cell_resolution_n",
          "fault_camera_lost",
          "fault_sensor_stuck",
          "fault_leak_kpa_per_s",
          "fault_slow_settling",
          "fault_rig_stall_mm"};
}

MockConfig MockConfig::from_params(const DriverParams& p) {
  p.check_known("mock", keys());
  MockConfig c;
  constexpr double kBig = 1e9;
  c.time_scale = p.get_double("time_scale", c.time_scale, 1e-3, 1e4);
  c.clock = p.get_choice("clock", "scaled", {"scaled", "stepped"}) == "scaled"
                ? MockClockMode::kScaled
                : MockClockMode::kStepped;
  c.seed = static_cast<unsigned>(p.get_int("seed", c.seed, 0, 4294967295L));
  c.min_pressure_kpa = p.get_double("min_pressure_kpa", c.min_pressure_kpa, -100.0, 200.0);
  c.max_pressure_kpa = p.get_double("max_pressure_kpa", c.max_pressure_kpa, -100.0, 200.0);
  if (c.min_pressure_kpa >= c.max_pressure_kpa) {
    throw InvalidArgument("INVALID_PARAMETER",
                          "parameter 'min_pressure_kpa' must be below 'max_pressure_kpa'");
  }
  c.pressure_resolution_kpa =
      p.get_double("pressure_resolution_kpa", c.pressure_resolution_kpa, 0.0, 10.0);
  c.pressure_tau_s = p.get_double("pressure_tau_s", c.pressure_tau_s, 1e-4, 100.0);
  c.pressure_noise_kpa = p.get_double("pressure_noise_kpa", c.pressure_noise_kpa, 0.0, 10.0);
  c.finger_truth = p.get_choice("finger_truth", c.finger_truth, {"surface", "lines"});
  c.model_file = p.get_string("model_file", c.model_file);
  c.left_force_scale = p.get_double("left_force_scale", c.left_force_scale, 0.1, 10.0);
  c.left_force_offset_n = p.get_double("left_force_offset_n", c.left_force_offset_n, -5.0, 5.0);
  c.right_force_scale = p.get_double("right_force_scale", c.right_force_scale, 0.1, 10.0);
  c.right_force_offset_n = p.get_double("right_force_offset_n", c.right_force_offset_n, -5.0, 5.0);
  const std::string object =
      p.get_choice("object", "medium", {"none", "thin", "slim", "medium", "thick", "spring"});
  c.object = object == "none"     ? MockObject::kNone
             : object == "thin"   ? MockObject::kThin
             : object == "slim"   ? MockObject::kSlim
             : object == "medium" ? MockObject::kMedium
             : object == "thick"  ? MockObject::kThick
                                  : MockObject::kSpring;
  c.object_width_mm = p.get_double("object_width_mm", c.object_width_mm, 1.0, 60.0);
  c.gap_mm = p.get_double("gap_mm", c.gap_mm, 0.0, 10.0);
  c.spring_stiffness_n_per_mm =
      p.get_double("spring_stiffness_n_per_mm", c.spring_stiffness_n_per_mm, 1e-4, 1e3);
  c.tube_smoothing_mm = p.get_double("tube_smoothing_mm", c.tube_smoothing_mm, 0.0, 1.0);
  c.rest_tip_distance_mm = p.get_double("rest_tip_distance_mm", c.rest_tip_distance_mm, 2.0, 80.0);
  c.object_creep = p.get_double("object_creep", c.object_creep, 0.0, 1.0);
  c.object_creep_tau_s = p.get_double("object_creep_tau_s", c.object_creep_tau_s, 0.01, 1000.0);
  c.object_hysteresis = p.get_double("object_hysteresis", c.object_hysteresis, 0.0, 0.9);
  c.object_free = p.get_bool("object_free", c.object_free);
  const std::string camera =
      p.get_choice("camera", "observations", {"none", "observations", "images"});
  c.camera = camera == "none"           ? MockCamera::kNone
             : camera == "observations" ? MockCamera::kObservations
                                        : MockCamera::kImages;
  c.depth_mm = p.get_double("depth_mm", c.depth_mm, 50.0, 2000.0);
  c.pixel_noise_px = p.get_double("pixel_noise_px", c.pixel_noise_px, 0.0, 20.0);
  c.image_noise = p.get_double("image_noise", c.image_noise, 0.0, 100.0);
  c.occlusion_deformation_mm =
      p.get_double("occlusion_deformation_mm", c.occlusion_deformation_mm, 0.0, kBig);
  c.calibration_file = p.get_string("calibration_file", c.calibration_file);
  c.calibration_error = p.get_double("calibration_error", c.calibration_error, 0.0, 10.0);
  c.rig = p.get_bool("rig", c.rig);
  c.rig_side = p.get_choice("rig_side", c.rig_side, {"left", "right"});
  c.rig_max_deflection_mm =
      p.get_double("rig_max_deflection_mm", c.rig_max_deflection_mm, 0.1, 40.0);
  c.rig_speed_mm_per_s = p.get_double("rig_speed_mm_per_s", c.rig_speed_mm_per_s, 1e-3, 1e3);
  c.load_cell_noise_n = p.get_double("load_cell_noise_n", c.load_cell_noise_n, 0.0, 1.0);
  c.load_cell_resolution_n =
      p.get_double("load_cell_resolution_n", c.load_cell_resolution_n, 0.0, 1.0);
  c.fault_camera_lost = p.get_bool("fault_camera_lost", c.fault_camera_lost);
  c.fault_sensor_stuck = p.get_bool("fault_sensor_stuck", c.fault_sensor_stuck);
  c.fault_leak_kpa_per_s = p.get_double("fault_leak_kpa_per_s", c.fault_leak_kpa_per_s, 0.0, 1e4);
  c.fault_slow_settling = p.get_double("fault_slow_settling", c.fault_slow_settling, 1.0, 1e6);
  c.fault_rig_stall_mm = p.get_double("fault_rig_stall_mm", c.fault_rig_stall_mm, 0.0, 40.0);
  if (!p.has("fault_rig_stall_mm")) {
    c.fault_rig_stall_mm = kNaN;
  }
  return c;
}

}  // namespace spg::drivers
