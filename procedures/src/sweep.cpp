// The stiffness-sensing sweep (sweep.hpp).
#include "spg/procedures/sweep.hpp"

#include <cmath>

#include "capture.hpp"
#include "spg/core/error.hpp"
#include "util.hpp"

namespace spg::procedures {

namespace {

using detail::capture_measure;
using detail::kp;
using drivers::Driver;
using drivers::Result;

/// After the capture: the pressure must still be there (a leak lets it sag).
void hold_check(Driver& driver, double p, const SettleRule& rule, double frame_pressure) {
  driver.sleep_for_s(rule.hold_check_s);
  Result<double> r = driver.read_pressure_kpa();
  if (!r.ok()) {
    throw Unavailable(r.status.reason, r.status.detail);
  }
  for (double v : {frame_pressure, r.value}) {
    if (std::isfinite(v) && v < p - 2.0 * rule.tolerance_kpa) {
      throw Unavailable("PRESSURE_SAG",
                        "pressure sagged to " + kp(v) + " while holding " + kp(p) + " (leak?)");
    }
  }
}

SweepResult sweep_body(Motion& motion, const vision::StereoPipeline& pipeline,
                       const SweepPlan& plan,
                       const std::function<void(const SweepProgress&)>& progress) {
  Driver& driver = motion.device();
  const int64_t t0 = driver.now_ns();
  const int steps = static_cast<int>(plan.pressures_kpa.size());
  const auto report = [&](int step, double p, const char* phase) {
    if (progress) {
      progress({step, steps, p, phase});
    }
  };
  SweepResult out;
  // Rest frame at 0 kPa.
  report(-1, 0.0, "rest");
  detail::rest_and_gaps(motion, pipeline, plan.settle, plan.rest_frames, plan.object_width_mm, out);
  const vision::DeflectionEstimator estimator(out.rest);
  double frame_p = kNaN;
  for (int i = 0; i < steps; ++i) {
    const double p = plan.pressures_kpa[i];
    SweepFrame frame;
    frame.pressure_kpa = p;
    report(i, p, "settle");
    frame.measured_pressure_kpa = settle_at(motion, p, plan.settle, &frame.settle_time_s);
    report(i, p, "capture");
    frame.measurement =
        capture_measure(driver, pipeline, plan.frames_per_step, p, frame.stamp_ns, frame_p);
    hold_check(driver, p, plan.settle, frame_p);
    out.captured_frames += plan.frames_per_step;
    frame.frames = plan.frames_per_step;
    const SweepSample sample = detail::measured_sample(frame, estimator, p);
    if (progress) {
      SweepProgress measured{i, steps, p, "measured"};
      measured.frame = &frame;
      progress(measured);
    }
    out.input.samples.push_back(sample);
    out.frames.push_back(std::move(frame));
    if (plan.release_between_steps && i + 1 < steps) {
      report(i, p, "release");
      settle_at(motion, 0.0, plan.settle);
    }
  }
  motion.vent();
  report(steps, 0.0, "done");
  out.duration_s = static_cast<double>(driver.now_ns() - t0) * 1e-9;
  return out;
}

}  // namespace

SweepResult run_sweep(Motion& motion, const vision::StereoPipeline& pipeline, const SweepPlan& plan,
                      const std::function<void(const SweepProgress&)>& progress) {
  const Driver& driver = motion.device();
  check_rule(plan.settle);
  if (plan.pressures_kpa.empty()) {
    throw InvalidArgument("INVALID_PLAN", "no pressure to sweep");
  }
  if (plan.rest_frames < 1 || plan.frames_per_step < 1) {
    throw InvalidArgument("INVALID_PLAN", "rest_frames and frames_per_step must be >= 1");
  }
  for (size_t i = 0; i < plan.pressures_kpa.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (plan.pressures_kpa[i] == plan.pressures_kpa[j]) {
        throw InvalidArgument("INVALID_PLAN",
                              "pressure " + kp(plan.pressures_kpa[i]) + " planned twice");
      }
    }
  }
  detail::check_pressures(driver, plan.pressures_kpa);
  detail::check_active(driver);
  if (!driver.capabilities().has_camera) {
    throw FailedPrecondition("NO_CAMERA", driver.kind() + " driver has no camera");
  }
  return sweep_body(motion, pipeline, plan, progress);
}

}  // namespace spg::procedures
