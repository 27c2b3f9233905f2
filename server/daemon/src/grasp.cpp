// Grasp: plan on a stored profile, then (unless dry run) apply open or closed loop and measure.
#include <algorithm>
#include <cmath>

#include "controller_impl.hpp"
#include "spg/core/planner.hpp"
#include "spg/drivers/sweep.hpp"
#include "spg/server/convert.hpp"
#include "spg/vision/deflection.hpp"
#include "validate.hpp"

namespace spg::server {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Measured {
  bool valid = false;
  std::string reason;
  double deflection_mm = kNaN;
  double left_mm = kNaN;  ///< per side, for the telemetry snapshot
  double right_mm = kNaN;
};

/// Captures frames until one measures valid (at most `frames`).
vision::FrameMeasurement capture_valid(drivers::Driver& driver,
                                       const vision::StereoPipeline& pipeline, int frames) {
  vision::FrameMeasurement last;
  last.reason = "NO_FRAME";
  for (int i = 0; i < frames; ++i) {
    auto f = driver.capture();
    throw_if_failed(f.status, "capture");
    if (f.value.observation)
      last = pipeline.measure(*f.value.observation);
    else if (f.value.images)
      last = pipeline.measure(*f.value.images);
    if (last.valid) return last;
  }
  return last;
}

/// Everything a grasp execution needs to measure where the tips are.
struct Gauge {
  drivers::Driver& driver;
  const vision::StereoPipeline& pipeline;
  const vision::DeflectionEstimator& estimator;
  bool per_side;
  int frames;

  Measured measure() const {
    const auto frame = capture_valid(driver, pipeline, frames);
    Measured m;
    if (!frame.valid) {
      m.reason = frame.reason;
      return m;
    }
    const vision::SideDeflection d = estimator.measure(frame);
    m.deflection_mm = per_side ? 0.5 * (d.left_mm + d.right_mm) : d.symmetric_mm;
    m.left_mm = d.left_mm;
    m.right_mm = d.right_mm;
    m.valid = std::isfinite(m.deflection_mm);
    if (!m.valid) m.reason = "DEFLECTION_UNKNOWN";
    return m;
  }
};

double model_force(const SpaModel& model, double deflection_mm, double pressure_kpa) {
  try {
    return model.force_n(deflection_mm, pressure_kpa);
  } catch (const Error&) {
    return kNaN;
  }
}

}  // namespace

v1::GraspResponse Controller::grasp(const v1::GraspRequest& request, const CallContext& ctx) {
  return logged("Grasp", ctx, [&](Op& op) {
    using R = v1::GraspRequest;
    const double lo_kpa = std::max(config_.safety.min_pressure_kpa, driver_.limits().min_kpa);
    const double hi_kpa = std::min(config_.safety.max_pressure_kpa, driver_.limits().max_kpa);
    std::string field;
    double target = 0.0;
    switch (request.target_case()) {
      case R::kTargetForceN: field = "target_force_n"; target = request.target_force_n(); break;
      case R::kTargetDeformationMm:
        field = "target_deformation_mm"; target = request.target_deformation_mm(); break;
      case R::kTargetPressureKpa:
        field = "target_pressure_kpa"; target = request.target_pressure_kpa(); break;
      default:
        throw InvalidField("target", "MISSING_TARGET",
                           "give one of target_force_n, target_deformation_mm, target_pressure_kpa");
    }
    require_non_negative(field, target);
    const bool raw = request.target_case() == R::kTargetPressureKpa;
    if (raw) require_in_range(field, target, lo_kpa, hi_kpa, "PRESSURE_OUT_OF_RANGE");
    if (raw && request.closed_loop())
      throw InvalidField("closed_loop", "CLOSED_LOOP_NEEDS_TARGET",
                         "closed loop needs a target force or deformation");
    if (request.tolerance_n() != 0.0) require_positive("tolerance_n", request.tolerance_n());
    if (request.tolerance_mm() != 0.0) require_positive("tolerance_mm", request.tolerance_mm());
    if (request.max_iterations() > config_.safety.closed_loop_max_iterations)
      throw FieldOutOfRange("max_iterations", "TOO_MANY_ITERATIONS", "max_iterations too large", 1,
                            config_.safety.closed_loop_max_iterations);

    // The profile: the requested one, else the latest (a raw pressure needs none).
    std::optional<v1::StiffnessProfile> stored;
    if (!request.profile_id().empty())
      stored = storage_.get_profile(request.profile_id());
    else if (!raw || storage_.latest_profile_id())
      stored = storage_.latest_profile();
    std::optional<GraspPlanner> planner;
    StiffnessProfile profile;
    if (stored) {
      profile = from_proto(*stored);
      planner.emplace(profile);
    }
    GraspPrediction plan{target, kNaN, kNaN};
    if (request.target_case() == R::kTargetForceN)
      plan = with_field(field, [&] { return planner->for_force(target); });
    else if (request.target_case() == R::kTargetDeformationMm)
      plan = with_field(field, [&] { return planner->for_deformation(target); });
    else if (planner && target >= planner->min_pressure_kpa() && target <= planner->max_pressure_kpa())
      plan = planner->predict(target);

    v1::GraspResponse response;
    *response.mutable_plan() = to_proto(plan);
    response.set_profile_id(stored ? stored->id() : "");
    response.set_operation_id(op.id);
    response.set_measured_deformation_mm(kNaN);
    response.set_measured_force_n(kNaN);
    response.set_measured_deflection_mm(kNaN);
    response.set_applied_pressure_kpa(kNaN);
    if (request.dry_run()) {
      response.set_outcome(v1::GRASP_OUTCOME_PLANNED);
      return response;
    }
    if (request.closed_loop() && !pipeline_)
      throw FailedPrecondition("NO_CAMERA", "closed loop needs the stereo camera");
    const SpaModel spa = from_proto(storage_.active_model());

    auto motion = owner_.begin("Grasp", op.id);
    const auto cancelled = [&] { return ctx.cancelled() || motion.stopped(); };
    const drivers::SettleRule rule = configured_settle_rule();
    const int frames = static_cast<int>(config_.sensing.frames_per_step);
    try {
      std::optional<vision::DeflectionEstimator> estimator;
      if (pipeline_) {  // the rest frame at 0 kPa is the reference of the deflection
        drivers::settle_at(driver_, 0.0, rule, cancelled);
        const auto rest = capture_valid(driver_, *pipeline_, std::max(frames, 4));
        if (rest.valid) estimator.emplace(rest);
        else if (request.closed_loop())
          throw Unavailable("REST_FRAME_INVALID", "no valid rest frame: " + rest.reason);
      }
      const double gap = stored ? stored->gap_mm() : kNaN;
      const bool per_side = stored && stored->deflection_source() == v1::DEFLECTION_SOURCE_PER_SIDE;
      double applied = std::clamp(plan.pressure_kpa, lo_kpa, hi_kpa);
      motion.note_commanded(applied);
      drivers::settle_at(driver_, applied, rule, cancelled);
      motion.set_holding(true);
      Measured m;
      const auto note = [&] {
        const double f = !m.valid ? kNaN
                         : m.deflection_mm >= gap ? model_force(spa, m.deflection_mm, applied)
                                                  : 0.0;
        measurement_.set(m.left_mm, m.right_mm, f);
      };
      if (estimator) {
        m = Gauge{driver_, *pipeline_, *estimator, per_side, frames}.measure();
        note();
      }
      v1::GraspOutcome outcome = v1::GRASP_OUTCOME_APPLIED;
      if (request.closed_loop()) {
        const Gauge gauge{driver_, *pipeline_, *estimator, per_side, frames};
        const TargetKind kind = request.target_case() == R::kTargetForceN ? TargetKind::kForce
                                                                          : TargetKind::kDeformation;
        ClosedLoopOptions opt;
        opt.max_step_kpa = config_.safety.max_closed_loop_step_kpa;
        if (request.tolerance_n() > 0) opt.tolerance_n = request.tolerance_n();
        if (request.tolerance_mm() > 0) opt.tolerance_mm = request.tolerance_mm();
        const std::uint32_t max_iter = request.max_iterations() != 0
                                           ? request.max_iterations()
                                           : config_.safety.closed_loop_max_iterations;
        outcome = v1::GRASP_OUTCOME_NOT_CONVERGED;
        for (std::uint32_t i = 0; m.valid; ++i) {
          motion.set_progress(i + 1, max_iter);
          const ClosedLoopStep step =
              closed_loop_step(kind, target, applied, m.deflection_mm, gap, spa, *planner, opt);
          auto* it = response.add_iterations();
          it->set_applied_pressure_kpa(applied);
          it->set_measured_deflection_mm(m.deflection_mm);
          it->set_measured_deformation_mm(step.measured_deformation_mm);
          it->set_measured_force_n(step.measured_force_n);
          it->set_error(step.error);
          if (step.converged) { outcome = v1::GRASP_OUTCOME_CONVERGED; break; }
          if (i + 1 >= max_iter) break;
          applied = std::clamp(step.next_pressure_kpa, lo_kpa, hi_kpa);
          motion.note_commanded(applied);
          drivers::settle_at(driver_, applied, rule, cancelled);
          m = gauge.measure();
          note();
        }
      }
      response.set_applied_pressure_kpa(applied);
      if (m.valid) {
        response.set_measured_deflection_mm(m.deflection_mm);
        response.set_measured_deformation_mm(std::max(0.0, m.deflection_mm - gap));
        response.set_measured_force_n(m.deflection_mm >= gap ? model_force(spa, m.deflection_mm, applied)
                                                              : 0.0);
        if (std::isfinite(gap) && m.deflection_mm < gap) outcome = v1::GRASP_OUTCOME_NO_CONTACT;
      }
      response.set_outcome(outcome);
      return response;
    } catch (const Cancelled&) {
      motion.vent();
      measurement_.clear();
      if (motion.stopped()) throw Aborted("STOPPED", "the grasp was interrupted by Stop");
      throw;
    } catch (...) {
      try {
        motion.vent();
      } catch (const std::exception& e) {
        spdlog::error("vent after a failed grasp failed: {}", e.what());
      }
      measurement_.clear();
      throw;
    }
  });
}

}  // namespace spg::server
