// Step sweep against continuous ramp on the mock (ramp_compare.hpp).
#include "ramp_compare.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "spg/procedures/motion.hpp"
#include "spg/procedures/sweep.hpp"
#include "spg/vision/pipeline.hpp"

namespace spg::accuracy {

ModeRun sense_mode(const Tube& tube, unsigned seed, const procedures::RampPlan* ramp) {
  drivers::MockDriver driver(mock_config(tube, seed));
  driver.configure();
  driver.activate();
  const vision::StereoPipeline pipeline(*driver.calibration());
  procedures::ActuationOwner owner(driver);
  const procedures::SweepResult sweep =
      owner.perform("compare", "op-cmp", {}, [&](procedures::Motion& m) {
        return ramp ? procedures::run_ramp_sweep(m, pipeline, *ramp)
                    : procedures::run_sweep(m, pipeline, procedures::SweepPlan{});
      });
  ModeRun out;
  const GripperModel model{default_srt_m3064_model(), default_srt_m3064_model()};
  const auto t0 = std::chrono::steady_clock::now();
  out.profile = sense_stiffness(sweep.input, model);
  out.sense_wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.duration_s = sweep.duration_s;
  out.points = static_cast<int>(sweep.input.samples.size());
  out.frames = sweep.captured_frames;
  for (const ProfileStep& s : out.profile.steps) {
    out.accepted += s.accepted ? 1 : 0;
  }
  return out;
}

namespace {

/// The accepted curve points (the contact point left out: its stiffness is extrapolated).
std::vector<const CurvePoint*> measured(const StiffnessProfile& p) {
  std::vector<const CurvePoint*> out;
  for (const CurvePoint& c : p.curve) {
    if (std::isfinite(c.pressure_kpa) && std::isfinite(c.stiffness_n_per_mm)) {
      out.push_back(&c);
    }
  }
  return out;
}

double stiffness_at(const std::vector<const CurvePoint*>& pts, double x) {
  if (x <= pts.front()->deformation_mm) {
    return pts.front()->stiffness_n_per_mm;
  }
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (x <= pts[i]->deformation_mm) {
      const double x0 = pts[i - 1]->deformation_mm, x1 = pts[i]->deformation_mm;
      const double t = x1 > x0 ? (x - x0) / (x1 - x0) : 1.0;
      return pts[i - 1]->stiffness_n_per_mm +
             t * (pts[i]->stiffness_n_per_mm - pts[i - 1]->stiffness_n_per_mm);
    }
  }
  return pts.back()->stiffness_n_per_mm;
}

}  // namespace

Range common_range(const StiffnessProfile& a, const StiffnessProfile& b) {
  const auto pa = measured(a), pb = measured(b);
  Range r;
  if (pa.empty() || pb.empty()) {
    return r;
  }
  r.lo_mm = std::max(pa.front()->deformation_mm, pb.front()->deformation_mm);
  r.hi_mm = std::min(pa.back()->deformation_mm, pb.back()->deformation_mm);
  return r;
}

StiffnessError stiffness_error(const Tube& tube, const StiffnessProfile& profile, Range range) {
  const auto pts = measured(profile);
  StiffnessError e;
  if (pts.empty()) {
    return e;
  }
  double se = 0.0, sr = 0.0, mr = 0.0;
  for (double x = range.lo_mm; x <= range.hi_mm + 1e-9; x += 0.05) {
    const double truth = resolved_static_stiffness(tube, x);
    const double err = stiffness_at(pts, x) - truth;
    se += err * err;
    sr += (err / truth) * (err / truth);
    mr += err / truth;
    ++e.n;
  }
  if (e.n > 0) {
    const double n = e.n;
    e.rms_n_per_mm = std::sqrt(se / n);
    e.rms_relative = std::sqrt(sr / n);
    e.mean_relative = mr / n;
  }
  return e;
}

}  // namespace spg::accuracy
