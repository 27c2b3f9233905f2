// Continuous-ramp sensing (ramp.hpp).
#include "spg/procedures/ramp.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <utility>

#include "capture.hpp"
#include "spg/core/error.hpp"
#include "util.hpp"

namespace spg::procedures {

namespace {

using detail::format_double;
using detail::kp;
using drivers::Driver;

/// Frames of one bin.
struct Bin {
  std::vector<vision::FrameMeasurement> valid;
  vision::FrameMeasurement last;
  double read_sum = 0.0, command_sum = 0.0;
  int frames = 0;
  int64_t stamp_ns = 0;
};

/// Least-squares slope of (t, d) pairs; NaN with fewer than two distinct times.
double slope(const std::deque<std::pair<double, double>>& td) {
  if (td.size() < 2) {
    return drivers::kNaN;
  }
  double mt = 0.0, md = 0.0;
  for (const auto& [t, d] : td) {
    mt += t, md += d;
  }
  const double n = static_cast<double>(td.size());
  mt /= n, md /= n;
  double stt = 0.0, std_ = 0.0;
  for (const auto& [t, d] : td) {
    stt += (t - mt) * (t - mt), std_ += (t - mt) * (d - md);
  }
  return stt > 0.0 ? std_ / stt : drivers::kNaN;
}

class Ramp {
 public:
  Ramp(Motion& motion, const vision::StereoPipeline& pipeline, const RampPlan& plan,
       const std::function<void(const SweepProgress&)>& progress)
      : motion_(motion),
        driver_(motion.device()),
        pipeline_(pipeline),
        plan_(plan),
        progress_(progress),
        bins_planned_(static_cast<int>(std::floor(plan.end_kpa / plan.bin_kpa + 0.5)) + 1) {}

  SweepResult run() {
    const int64_t t0 = driver_.now_ns();
    report(-1, 0.0, "rest", nullptr);
    detail::rest_and_gaps(motion_, pipeline_, plan_.settle, plan_.rest_frames,
                          plan_.object_width_mm, out_);
    const vision::DeflectionEstimator estimator(out_.rest);
    ramp(estimator);
    flush(estimator);
    motion_.vent();
    report(bins_planned_, 0.0, "done", nullptr);
    out_.duration_s = seconds_since(t0);
    return std::move(out_);
  }

 private:
  double seconds_since(int64_t t) const { return static_cast<double>(driver_.now_ns() - t) * 1e-9; }
  void report(int step, double p, const char* phase, const SweepFrame* frame) {
    if (progress_) {
      SweepProgress s{step, bins_planned_, p, phase};
      s.frame = frame;
      progress_(s);
    }
  }

  /// The set-point rises by rate x period per accepted frame; the loop ends once the set-point is
  /// at the end and the read-back is within tolerance of it.
  void ramp(const vision::DeflectionEstimator& estimator) {
    const SettleRule& rule = plan_.settle;
    const double step = plan_.rate_kpa_per_s * plan_.frame_period_s;
    double setpoint = 0.0, commanded = -1.0, first_read = drivers::kNaN;
    int identical = 0;
    int64_t next = driver_.now_ns();
    int64_t end_since = 0, held_since = 0;
    std::deque<std::pair<double, double>> window;  // (driver s, symmetric deflection mm)
    for (;;) {
      motion_.check_interrupt("during the ramp at " + kp(setpoint));
      if (setpoint != commanded) {
        motion_.command_pressure_kpa(setpoint);
        commanded = setpoint;
      }
      next += static_cast<int64_t>(plan_.frame_period_s * 1e9);
      const double wait = static_cast<double>(next - driver_.now_ns()) * 1e-9;
      if (wait > 0.0) {
        driver_.sleep_for_s(wait);
      }
      int64_t stamp = 0;
      double read = drivers::kNaN;
      vision::FrameMeasurement m = detail::capture_one(driver_, pipeline_, setpoint, stamp, read);
      ++out_.captured_frames;
      if (!std::isfinite(read)) {
        const drivers::Result<double> r = driver_.read_pressure_kpa();
        if (!r.ok()) {
          throw Unavailable(r.status.reason, "reading the pressure at " + kp(setpoint) +
                                                 " failed: " + r.status.detail);
        }
        read = r.value;
      }
      check_stuck(read, setpoint, first_read, identical);
      // The deflection-based settle test.
      bool settled = true;
      if (m.valid) {
        const double d = estimator.measure(m).symmetric_mm;
        window.emplace_back(static_cast<double>(stamp) * 1e-9, d);
        if (static_cast<int>(window.size()) > plan_.rate_window_frames) {
          window.pop_front();
        }
        const double v = slope(window);
        settled = static_cast<int>(window.size()) < plan_.rate_window_frames ||
                  !(std::abs(v) > plan_.max_deflection_rate_mm_per_s);
      }
      if (settled) {
        add(std::move(m), read, setpoint, stamp, estimator);
        held_since = 0;
      } else {
        ++out_.unsettled_frames;
        if (held_since == 0) {
          held_since = driver_.now_ns();
        } else if (seconds_since(held_since) > rule.timeout_s) {
          throw Unavailable("SETTLE_TIMEOUT",
                            "the deflection did not settle at " + kp(setpoint) + " within " +
                                format_double(rule.timeout_s) + " s (faster than " +
                                format_double(plan_.max_deflection_rate_mm_per_s) + " mm/s)");
        }
      }
      if (setpoint >= plan_.end_kpa) {
        if (end_since == 0) {
          end_since = driver_.now_ns();
        }
        if (settled && std::abs(read - plan_.end_kpa) <= rule.tolerance_kpa) {
          return;
        }
        if (seconds_since(end_since) > rule.timeout_s) {
          throw Unavailable("SETTLE_TIMEOUT", "pressure did not reach " + kp(plan_.end_kpa) +
                                                  " within " + format_double(rule.timeout_s) +
                                                  " s of the ramp's end (last read " + kp(read) +
                                                  ")");
        }
      } else if (settled) {
        setpoint = std::min(plan_.end_kpa, setpoint + step);
      }
    }
  }

  /// The set-point moved by more than 2 tolerances but the sensor kept its first value.
  void check_stuck(double read, double setpoint, double& first, int& identical) const {
    if (!std::isfinite(first)) {
      first = read;
    }
    identical = read == first ? identical + 1 : 0;
    if (identical >= plan_.settle.stuck_reads &&
        std::abs(setpoint - first) > 2.0 * plan_.settle.tolerance_kpa) {
      throw Unavailable("PRESSURE_SENSOR_STUCK",
                        "pressure sensor reads " + kp(first) + " unchanged over " +
                            std::to_string(identical) + " frames while ramping to " + kp(setpoint));
    }
  }

  /// Adds a settled frame to its bin; a bin is closed (measured) once the read-back moved on.
  void add(vision::FrameMeasurement m, double read, double setpoint, int64_t stamp,
           const vision::DeflectionEstimator& estimator) {
    const int key = std::max(0, static_cast<int>(std::floor(read / plan_.bin_kpa + 0.5)));
    Bin& b = bins_[key];
    b.read_sum += read;
    b.command_sum += setpoint;
    b.stamp_ns = stamp;
    ++b.frames;
    if (m.valid) {
      b.valid.push_back(m);
    }
    b.last = std::move(m);
    // Bins more than one below the current one will not get frames any more (the read-back
    // rises; its noise is a tenth of a bin).
    while (!bins_.empty() && bins_.begin()->first < key - 1) {
      close(bins_.begin()->first, bins_.begin()->second, estimator);
      bins_.erase(bins_.begin());
    }
  }

  void flush(const vision::DeflectionEstimator& estimator) {
    for (auto& [key, bin] : bins_) {
      close(key, bin, estimator);
    }
    bins_.clear();
  }

  void close(int key, Bin& b, const vision::DeflectionEstimator& estimator) {
    if (key <= last_closed_) {
      return;  // the read-back fell back into a closed bin: its frames were too late
    }
    last_closed_ = key;
    SweepFrame frame;
    const double n = static_cast<double>(b.frames);
    frame.pressure_kpa = b.command_sum / n;
    frame.measured_pressure_kpa = std::max(0.0, b.read_sum / n);
    frame.stamp_ns = b.stamp_ns;
    frame.frames = b.frames;
    frame.measurement = b.valid.empty() ? b.last : detail::average_valid(pipeline_, b.valid);
    const SweepSample sample =
        detail::measured_sample(frame, estimator, frame.measured_pressure_kpa);
    report(static_cast<int>(out_.frames.size()), frame.measured_pressure_kpa, "measured", &frame);
    out_.input.samples.push_back(sample);
    out_.frames.push_back(std::move(frame));
  }

  Motion& motion_;
  Driver& driver_;
  const vision::StereoPipeline& pipeline_;
  const RampPlan& plan_;
  const std::function<void(const SweepProgress&)>& progress_;
  const int bins_planned_;
  std::map<int, Bin> bins_;
  int last_closed_ = -1;
  SweepResult out_;
};

}  // namespace

void check_ramp_plan(const RampPlan& plan) {
  check_rule(plan.settle);
  const auto bad = [](const std::string& what) { throw InvalidArgument("INVALID_PLAN", what); };
  if (!(plan.rate_kpa_per_s > 0.0) || !(plan.rate_kpa_per_s <= kMaxRampRateKpaPerS)) {
    bad("ramp rate " + format_double(plan.rate_kpa_per_s) + " kPa/s outside (0, " +
        format_double(kMaxRampRateKpaPerS) + "] kPa/s");
  }
  if (!(plan.end_kpa > 0.0) || !std::isfinite(plan.end_kpa)) {
    bad("ramp end " + kp(plan.end_kpa) + " must be above 0 kPa");
  }
  if (!(plan.frame_period_s > 0.0) || !(plan.frame_period_s <= 1.0)) {
    bad("frame period " + format_double(plan.frame_period_s) + " s outside (0, 1] s");
  }
  if (!(plan.bin_kpa > 0.0) || !std::isfinite(plan.bin_kpa)) {
    bad("bin width " + kp(plan.bin_kpa) + " must be above 0 kPa");
  }
  if (plan.end_kpa / plan.bin_kpa + 1.0 > kMaxRampPoints) {
    bad("a ramp to " + kp(plan.end_kpa) + " in bins of " + kp(plan.bin_kpa) + " has more than " +
        std::to_string(kMaxRampPoints) + " points");
  }
  if (std::isnan(plan.max_deflection_rate_mm_per_s) || !(plan.max_deflection_rate_mm_per_s > 0.0)) {
    bad("the settle test's deflection rate must be above 0 mm/s (infinity: off)");
  }
  if (plan.rate_window_frames < 2 || plan.rest_frames < 1) {
    bad("rate_window_frames must be >= 2 and rest_frames >= 1");
  }
}

SweepResult run_ramp_sweep(Motion& motion, const vision::StereoPipeline& pipeline,
                           const RampPlan& plan,
                           const std::function<void(const SweepProgress&)>& progress) {
  const Driver& driver = motion.device();
  check_ramp_plan(plan);
  detail::check_pressures(driver, {0.0, plan.end_kpa});
  detail::check_active(driver);
  if (!driver.capabilities().has_camera) {
    throw FailedPrecondition("NO_CAMERA", driver.kind() + " driver has no camera");
  }
  return Ramp(motion, pipeline, plan, progress).run();
}

}  // namespace spg::procedures
