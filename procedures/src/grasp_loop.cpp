// The grasp loop (grasp_loop.hpp).
#include "spg/procedures/grasp_loop.hpp"

#include <algorithm>
#include <cmath>

#include "spg/core/error.hpp"
#include "spg/vision/deflection.hpp"

namespace spg::procedures {
namespace {

using drivers::kNaN;

/// Captures frames until one measures valid (at most `frames`).
vision::FrameMeasurement capture_valid(Motion& motion, const vision::StereoPipeline& pipeline,
                                       int frames) {
  vision::FrameMeasurement last;
  last.reason = "NO_FRAME";
  for (int i = 0; i < frames; ++i) {
    auto f = motion.device().capture();
    throw_if_failed(f.status, "capture");
    if (f.value.observation)
      last = pipeline.measure(*f.value.observation);
    else if (f.value.images)
      last = pipeline.measure(*f.value.images);
    if (last.valid) return last;
  }
  return last;
}

double model_force(const SpaModel& model, double deflection_mm, double pressure_kpa) {
  try {
    return model.extrapolated_force_n(deflection_mm, pressure_kpa);
  } catch (const Error&) {
    return kNaN;
  }
}

/// Where the tips are, against the rest reference.
class Gauge {
 public:
  Gauge(Motion& motion, const vision::StereoPipeline& pipeline,
        const vision::DeflectionEstimator& estimator, const GraspLoopPlan& plan,
        const SpaModel& model)
      : motion_(motion), pipeline_(pipeline), estimator_(estimator), plan_(plan), model_(model) {}

  TipReading measure(double applied_kpa) const {
    const auto frame = capture_valid(motion_, pipeline_, plan_.frames);
    TipReading m;
    if (!frame.valid) {
      m.reason = frame.reason;
      return m;
    }
    const vision::SideDeflection d = estimator_.measure(frame);
    m.deflection_mm = plan_.per_side ? 0.5 * (d.left_mm + d.right_mm) : d.symmetric_mm;
    m.left_mm = d.left_mm;
    m.right_mm = d.right_mm;
    m.valid = std::isfinite(m.deflection_mm);
    if (!m.valid) {
      m.reason = "DEFLECTION_UNKNOWN";
      return m;
    }
    // Below the gap the tips do not touch (an unknown gap counts as no contact, as in sensing).
    m.force_n =
        m.deflection_mm >= plan_.gap_mm ? model_force(model_, m.deflection_mm, applied_kpa) : 0.0;
    m.extrapolated = model_.extrapolates(m.deflection_mm);
    return m;
  }

 private:
  Motion& motion_;
  const vision::StereoPipeline& pipeline_;
  const vision::DeflectionEstimator& estimator_;
  const GraspLoopPlan& plan_;
  const SpaModel& model_;
};

/// Corrects the pressure until converged or out of iterations; returns the outcome.
GraspOutcome close_loop(Motion& motion, const GraspLoopPlan& plan, const LoopTarget& target,
                        const SpaModel& model, const GraspPlanner& planner, const Gauge& gauge,
                        const std::function<void(const TipReading&)>& on_reading,
                        GraspExecution& out) {
  for (std::uint32_t i = 0; out.last.valid; ++i) {
    motion.set_progress(i + 1, target.max_iterations);
    const ClosedLoopStep step =
        closed_loop_step(target.kind, target.value, out.applied_pressure_kpa,
                         out.last.deflection_mm, plan.gap_mm, model, planner, target.options);
    out.iterations.push_back({out.applied_pressure_kpa, out.last.deflection_mm,
                              step.measured_deformation_mm, step.measured_force_n, step.error,
                              step.extrapolated});
    if (step.converged) return GraspOutcome::kConverged;
    if (i + 1 >= target.max_iterations) break;
    out.applied_pressure_kpa =
        std::clamp(step.next_pressure_kpa, plan.min_pressure_kpa, plan.max_pressure_kpa);
    settle_at(motion, out.applied_pressure_kpa, plan.settle);
    out.last = gauge.measure(out.applied_pressure_kpa);
    if (on_reading) on_reading(out.last);
  }
  return GraspOutcome::kNotConverged;
}

}  // namespace

GraspExecution run_grasp(Motion& motion, const GraspLoopPlan& plan, const SpaModel& model,
                         const vision::StereoPipeline* pipeline, const GraspPlanner* planner,
                         const std::function<void(const TipReading&)>& on_reading) {
  check_rule(plan.settle);
  if (plan.closed_loop && pipeline == nullptr)
    throw FailedPrecondition("NO_CAMERA", "closed loop needs the stereo camera");
  if (plan.closed_loop && planner == nullptr)
    throw FailedPrecondition("NO_PROFILE", "closed loop needs a stiffness profile");
  GraspExecution out;
  std::optional<vision::DeflectionEstimator> estimator;
  if (pipeline != nullptr) {  // the rest frame at 0 kPa is the reference of the deflection
    settle_at(motion, 0.0, plan.settle);
    const auto rest = capture_valid(motion, *pipeline, std::max(plan.frames, plan.rest_frames));
    if (rest.valid)
      estimator.emplace(rest);
    else if (plan.closed_loop)
      throw Unavailable("REST_FRAME_INVALID", "no valid rest frame: " + rest.reason);
  }
  out.applied_pressure_kpa =
      std::clamp(plan.pressure_kpa, plan.min_pressure_kpa, plan.max_pressure_kpa);
  settle_at(motion, out.applied_pressure_kpa, plan.settle);
  std::optional<Gauge> gauge;
  if (estimator) {
    gauge.emplace(motion, *pipeline, *estimator, plan, model);
    out.last = gauge->measure(out.applied_pressure_kpa);
    if (on_reading) on_reading(out.last);
  }
  out.outcome = GraspOutcome::kApplied;
  if (plan.closed_loop)
    out.outcome =
        close_loop(motion, plan, *plan.closed_loop, model, *planner, *gauge, on_reading, out);
  if (out.last.valid) {
    out.measured_deformation_mm = std::max(0.0, out.last.deflection_mm - plan.gap_mm);
    if (std::isfinite(plan.gap_mm) && out.last.deflection_mm < plan.gap_mm)
      out.outcome = GraspOutcome::kNoContact;
  }
  motion.hold();
  return out;
}

}  // namespace spg::procedures
