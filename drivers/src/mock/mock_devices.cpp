// The mock's camera and calibration rig.
#include "file_util.hpp"
#include "mock/mock_impl.hpp"
#include "spg/core/error.hpp"

namespace spg::drivers {

Result<Frame> MockDriver::do_capture() {
  std::lock_guard<std::mutex> lock(impl_->m);
  Impl& s = *impl_;
  if (s.cfg.camera == MockCamera::kNone) {
    return Result<Frame>::failure(Status::failure("NO_CAMERA", "mock configured without camera"));
  }
  s.advance();
  if (s.camera_lost) {
    return Result<Frame>::failure(fail("CAMERA_LOST", "mock stereo camera stopped answering"));
  }
  Frame frame;
  frame.stamp_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(s.t0.time_since_epoch()).count() +
      static_cast<int64_t>(s.sim_s * 1e9);
  frame.pressure_kpa = s.read_sensor();
  const MockTruth t = s.truth_now();
  const sim::Scene scene = s.scene(t);
  try {
    if (s.cfg.camera == MockCamera::kObservations) {
      vision::StereoObservation o = sim::project_scene(s.calib, scene);
      if (s.cfg.pixel_noise_px > 0.0) {
        std::normal_distribution<double> n(0.0, s.cfg.pixel_noise_px);
        for (vision::Correspondence* c : {&o.left_tip, &o.right_tip, &o.left_edge, &o.right_edge}) {
          c->cam1.u += n(s.rng);
          c->cam1.v += n(s.rng);
          c->cam2.u += n(s.rng);
          c->cam2.v += n(s.rng);
        }
      }
      frame.observation = o;
    } else {
      sim::RenderOptions options;
      options.noise_sigma = s.cfg.image_noise;
      options.occlude_beyond_mm = s.cfg.occlusion_deformation_mm;
      frame.images =
          sim::render_stereo(s.calib, scene, options, s.cfg.seed + ++s.frame_seed).images;
    }
  } catch (const Error& e) {
    return Result<Frame>::failure(Status::failure("CAMERA_FAILURE", e.what()));
  }
  return Result<Frame>::success(std::move(frame));
}

Status MockDriver::do_rig_move_to_mm(double target) {
  double travel_s = 0.0;
  Status result;
  {
    std::lock_guard<std::mutex> lock(impl_->m);
    Impl& s = *impl_;
    if (!s.cfg.rig) {
      return Status::failure("NO_RIG", "mock configured without calibration rig");
    }
    if (target < 0.0 || target > s.cfg.rig_max_deflection_mm) {
      return Status::failure("RIG_OUT_OF_RANGE",
                             "deflection " + format_double(target) + " mm outside the rig's [0, " +
                                 format_double(s.cfg.rig_max_deflection_mm) + "] mm");
    }
    s.advance();
    const double start = std::isfinite(s.rig_pos) ? s.rig_pos : 0.0;
    double end = target;
    const double lo = std::min(start, target), hi = std::max(start, target);
    if (std::isfinite(s.rig_stall) && target != start && target != s.rig_stall &&
        s.rig_stall >= lo && s.rig_stall <= hi) {
      end = s.rig_stall;
      result =
          Status::failure("RIG_STALLED", "rig stage stalled at " + format_double(s.rig_stall) +
                                             " mm on its way to " + format_double(target) + " mm");
    }
    travel_s = std::abs(end - start) / s.cfg.rig_speed_mm_per_s;
    s.rig_pos = end;  // the load cell sees the final position once the motion ends
  }
  sleep_for_s(travel_s);
  return result;
}

Result<double> MockDriver::do_rig_read_force_n() {
  std::lock_guard<std::mutex> lock(impl_->m);
  Impl& s = *impl_;
  if (!s.cfg.rig) {
    return Result<double>::failure(
        Status::failure("NO_RIG", "mock configured without calibration rig"));
  }
  s.advance();
  if (!std::isfinite(s.rig_pos)) {
    return Result<double>::success(0.0);
  }
  const auto sides = s.sides(s.pressure, true);
  const MockSideTruth& t = s.rig_left() ? sides.left : sides.right;
  if (!t.touching) {
    return Result<double>::success(0.0);  // the tip does not reach the load cell
  }
  std::normal_distribution<double> n(0.0, s.cfg.load_cell_noise_n);
  const double noisy = t.force_n + (s.cfg.load_cell_noise_n > 0.0 ? n(s.rng) : 0.0);
  return Result<double>::success(std::max(0.0, quantize(noisy, s.cfg.load_cell_resolution_n)));
}

}  // namespace spg::drivers
