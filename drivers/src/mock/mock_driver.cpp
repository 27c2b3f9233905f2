#include <thread>

#include "file_util.hpp"
#include "mock/mock_impl.hpp"
#include "spg/core/error.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/sim/renderer.hpp"
#include "spg/vision/calibration.hpp"

namespace spg::drivers {
namespace {

/// The calibration a pipeline would have from a real chessboard calibration of this camera:
/// focal lengths (1-sigma 0.3 %), principal points (1.5 px; rows kept consistent) and
/// baseline (0.3 %) off by
/// seeded normal draws times `scale` (docs/drivers.md, "Camera").
vision::StereoCalibration perturbed_calibration(const vision::StereoCalibration& truth,
                                                double scale, unsigned seed) {
  vision::StereoCalibration c = truth;
  if (!(scale > 0.0)) return c;
  std::mt19937_64 rng(0x5eedca1bULL ^ seed);
  std::normal_distribution<double> n(0.0, 1.0);
  // A real stereo calibration keeps the pair's rows consistent (its epipolar error is a fraction
  // of a pixel): the vertical principal point moves by a common amount (+0.1 px each), the
  // horizontal ones and each camera's focal length independently.
  const double cy = 1.5 * scale * n(rng);
  for (cv::Matx33d* k : {&c.K1, &c.K2}) {
    const double f = 1.0 + 0.003 * scale * n(rng);
    (*k)(0, 0) *= f;
    (*k)(1, 1) *= f;
    (*k)(0, 2) += 1.5 * scale * n(rng);
    (*k)(1, 2) += cy + 0.1 * scale * n(rng);
  }
  c.T = c.T * (1.0 + 0.003 * scale * n(rng));
  return c;
}

}  // namespace

MockDriver::MockDriver(MockConfig config) : impl_(std::make_unique<Impl>()) {
  impl_->cfg = std::move(config);
  impl_->rng.seed(impl_->cfg.seed);
}

MockDriver::~MockDriver() = default;

const MockConfig& MockDriver::config() const noexcept { return impl_->cfg; }

const SpaModel& MockDriver::model() const { return impl_->model; }

Capabilities MockDriver::capabilities() const {
  const MockConfig& c = impl_->cfg;
  Capabilities caps;
  caps.min_pressure_kpa = c.min_pressure_kpa;
  caps.max_pressure_kpa = c.max_pressure_kpa;
  caps.pressure_resolution_kpa = c.pressure_resolution_kpa;
  caps.per_side_pressure = false;
  caps.has_camera = c.camera != MockCamera::kNone;
  caps.camera_gives_images = c.camera == MockCamera::kImages;
  caps.has_rig = c.rig;
  caps.rig_max_deflection_mm = c.rig ? c.rig_max_deflection_mm : 0.0;
  caps.rig_side = impl_->rig_left() ? RigSide::kLeft : RigSide::kRight;
  caps.load_cell_resolution_n = c.rig ? c.load_cell_resolution_n : 0.0;
  static const char* kObjects[] = {"no object",   "thin tube",  "slim tube",
                                   "medium tube", "thick tube", "spring"};
  caps.description = std::string("mock gripper: ") + kObjects[static_cast<int>(c.object)] +
                     (c.camera == MockCamera::kImages         ? ", rendered images"
                      : c.camera == MockCamera::kObservations ? ", projected observations"
                                                              : ", no camera");
  return caps;
}

std::optional<vision::StereoCalibration> MockDriver::calibration() const {
  if (impl_->cfg.camera == MockCamera::kNone) {
    return std::nullopt;
  }
  return impl_->pipeline_calib;
}

int64_t MockDriver::now_ns() const {
  const auto origin =
      std::chrono::duration_cast<std::chrono::nanoseconds>(impl_->t0.time_since_epoch()).count();
  return origin + static_cast<int64_t>(impl_->sim_now() * 1e9);
}

void MockDriver::sleep_for_s(double seconds) const {
  if (seconds > 0.0) {
    if (impl_->cfg.clock == MockClockMode::kStepped) {
      impl_->stepped_ns += static_cast<int64_t>(seconds * 1e9);
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds / impl_->cfg.time_scale));
  }
}

MockTruth MockDriver::truth() const {
  std::lock_guard<std::mutex> lock(impl_->m);
  const_cast<Impl&>(*impl_).advance();
  return impl_->truth_now();
}

MockSideTruth MockDriver::solve_side(bool left, double pressure_kpa) const {
  std::lock_guard<std::mutex> lock(impl_->m);
  const auto sides = impl_->sides(pressure_kpa, false, false);
  return left ? sides.left : sides.right;
}

const vision::StereoCalibration& MockDriver::true_calibration() const { return impl_->calib; }

void MockDriver::inject(MockFault fault, double value) {
  std::lock_guard<std::mutex> lock(impl_->m);
  Impl& s = *impl_;
  s.advance();
  switch (fault) {
    case MockFault::kCameraLost:
      s.camera_lost = true;
      break;
    case MockFault::kSensorStuck:
      s.stuck = true;
      s.stuck_value = s.last_read;
      break;
    case MockFault::kLeak:
      s.leak = value > 0.0 ? value : 5.0;
      s.leak_since_s = s.sim_s;
      break;
    case MockFault::kSlowSettling:
      s.slow = value > 1.0 ? value : 50.0;
      break;
    case MockFault::kRigStall:
      s.rig_stall = value;
      break;
  }
}

void MockDriver::clear_faults() {
  std::lock_guard<std::mutex> lock(impl_->m);
  impl_->advance();
  impl_->camera_lost = impl_->stuck = false;
  impl_->leak = 0.0;
  impl_->slow = 1.0;
  impl_->rig_stall = kNaN;
}

Status MockDriver::do_configure() {
  std::lock_guard<std::mutex> lock(impl_->m);
  Impl& s = *impl_;
  const MockConfig& c = s.cfg;
  s.step_memo = {};  // what the solve depends on is (re)set below
  try {
    if (!c.model_file.empty()) {
      std::string text;
      if (!read_text_file(c.model_file, text)) {
        return Status::failure("MODEL_FILE_UNREADABLE", "cannot read model file " + c.model_file);
      }
      s.model = SpaModel::from_text(text);
      if (s.model.empty()) {
        return Status::failure("MODEL_INVALID", c.model_file + " is empty");
      }
    }
    if (!c.calibration_file.empty()) {
      std::string text;
      if (!read_text_file(c.calibration_file, text)) {
        return Status::failure("CALIBRATION_FILE_UNREADABLE",
                               "cannot read calibration file " + c.calibration_file);
      }
      s.calib = vision::calibration_from_string(text);
    }
  } catch (const Error& e) {
    return Status::failure(e.reason(), e.what());
  }
  const mock::FingerSurface* surface =
      c.finger_truth == "lines" ? nullptr : &mock::FingerSurface::study();
  s.left_spa = {&s.model, surface, c.left_force_scale, c.left_force_offset_n};
  s.right_spa = {&s.model, surface, c.right_force_scale, c.right_force_offset_n};
  s.dynamics = {c.object_creep, c.object_creep_tau_s, c.object_hysteresis};
  s.left_state = s.right_state = {};
  s.pipeline_calib = perturbed_calibration(s.calib, c.calibration_error, c.seed);
  switch (c.object) {
    case MockObject::kNone:
      s.object = mock::ObjectLaw();
      break;
    case MockObject::kSpring:
      s.object = mock::ObjectLaw::spring(c.spring_stiffness_n_per_mm);
      break;
    default:
      s.object = mock::ObjectLaw::tube(c.object, c.tube_smoothing_mm);
      break;
  }
  s.geometry.gap_mm = c.gap_mm;
  s.geometry.midline_mm = s.rest_distance() / 2.0;
  const sim::Scene& b = s.base_scene;
  s.centre_mm = (b.left.position_mm + b.right.position_mm) * 0.5;
  s.centre_mm[2] = c.depth_mm;
  s.axis = cv::normalize(b.right.position_mm - b.left.position_mm);
  s.camera_lost = c.fault_camera_lost;
  s.stuck = c.fault_sensor_stuck;
  s.leak = c.fault_leak_kpa_per_s;
  s.slow = c.fault_slow_settling;
  s.rig_stall = c.fault_rig_stall_mm;
  return Status::success();
}

Status MockDriver::do_activate() {
  std::lock_guard<std::mutex> lock(impl_->m);
  impl_->advance();
  impl_->commanded = 0.0;
  impl_->reached = false;
  return Status::success();
}

Status MockDriver::do_deactivate() {
  std::lock_guard<std::mutex> lock(impl_->m);
  impl_->rig_pos = kNaN;
  return Status::success();
}

Status MockDriver::do_set_pressure_kpa(double pressure_kpa) {
  std::lock_guard<std::mutex> lock(impl_->m);
  impl_->advance();
  impl_->commanded = pressure_kpa;
  impl_->reached = false;
  return Status::success();
}

Result<double> MockDriver::do_read_pressure_kpa() {
  std::lock_guard<std::mutex> lock(impl_->m);
  impl_->advance();
  return Result<double>::success(impl_->read_sensor());
}

Status MockDriver::do_vent() {
  std::lock_guard<std::mutex> lock(impl_->m);
  impl_->advance();
  impl_->commanded = 0.0;
  impl_->reached = false;
  return Status::success();
}

}  // namespace spg::drivers
