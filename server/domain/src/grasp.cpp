// Grasp: validate, plan on a stored profile, then (unless dry run) execute through the grasp loop.
#include <algorithm>
#include <cmath>

#include "oplog.hpp"
#include "spg/core/classify.hpp"
#include "spg/core/planner.hpp"
#include "spg/core/profile_estimator.hpp"
#include "spg/domain/validate.hpp"
#include "spg/procedures/grasp_loop.hpp"

namespace spg::domain {
namespace {

/// The target as the planner and the loop see it.
struct Target {
  std::string field;
  double value = 0.0;
  bool raw = false;  ///< a pressure, not a force or deformation
  TargetKind kind = TargetKind::kForce;
};

Target target_of(const GraspCommand& c) {
  if (const auto* f = std::get_if<ForceTarget>(&c.target))
    return {"target_force_n", f->force_n, false, TargetKind::kForce};
  if (const auto* d = std::get_if<DeformationTarget>(&c.target))
    return {"target_deformation_mm", d->deformation_mm, false, TargetKind::kDeformation};
  return {"target_pressure_kpa", std::get<PressureTarget>(c.target).pressure_kpa, true,
          TargetKind::kForce};
}

void validate(const GraspCommand& c, const Target& t, double lo_kpa, double hi_kpa,
              std::uint32_t max_iterations) {
  require_non_negative(t.field, t.value);
  if (t.raw) require_in_range(t.field, t.value, lo_kpa, hi_kpa, "PRESSURE_OUT_OF_RANGE");
  if (t.raw && c.closed_loop)
    throw InvalidField("closed_loop", "CLOSED_LOOP_NEEDS_TARGET",
                       "closed loop needs a target force or deformation");
  if (c.tolerance_n) require_positive("tolerance_n", *c.tolerance_n);
  if (c.tolerance_mm) require_positive("tolerance_mm", *c.tolerance_mm);
  if (c.max_iterations && *c.max_iterations > max_iterations)
    throw FieldOutOfRange("max_iterations", "TOO_MANY_ITERATIONS", "max_iterations too large", 1,
                          max_iterations);
}

/// The plan: pressure and predictions for the target on the profile's curve.
GraspPrediction plan_for(const Target& t, const GraspPlanner* planner) {
  if (!t.raw) {
    return with_field(t.field, [&] {
      return t.kind == TargetKind::kForce ? planner->for_force(t.value)
                                          : planner->for_deformation(t.value);
    });
  }
  if (planner && t.value >= planner->min_pressure_kpa() && t.value <= planner->max_pressure_kpa())
    return planner->predict(t.value);
  return GraspPrediction{t.value, drivers::kNaN, drivers::kNaN};
}

/// The n-th measurement of a grasp as progress (in closed loop, iteration n of the bound).
Progress reading_progress(const procedures::TipReading& m, const std::string& op_id,
                          std::uint32_t n, const procedures::GraspLoopPlan& loop,
                          double commanded_kpa) {
  Progress out;
  out.operation_id = op_id;
  out.operation = "Grasp";
  out.phase = "measured";
  out.step = n;
  out.steps = loop.closed_loop ? loop.closed_loop->max_iterations : 1;
  out.pressure_kpa = commanded_kpa;
  if (m.valid) {
    out.deflection_mm = m.deflection_mm;
    out.force_n = m.force_n;
  }
  return out;
}

}  // namespace

std::optional<StoredProfile> Controller::revise_profile(
    const StoredProfile& stored, const SpaModel& model,
    const std::vector<GraspIteration>& iterations, const std::string& op_id) const {
  // The closed loop's measurements refine the profile it planned on (docs/planning.md, "Online
  // estimate"); a profile the estimator cannot use is simply not revised.
  std::optional<ProfileEstimator> estimator;
  try {
    estimator.emplace(stored.profile, model);
  } catch (const Error&) {
    return std::nullopt;
  }
  for (const auto& it : iterations) {
    if (std::isfinite(it.applied_pressure_kpa) && std::isfinite(it.measured_deflection_mm))
      (void)estimator->update(it.applied_pressure_kpa, it.measured_deflection_mm);
  }
  if (estimator->updates() == 0) return std::nullopt;
  StoredProfile out;
  out.profile = estimator->revised();
  out.name = stored.name;
  out.model_id = stored.model_id;
  out.revision = stored.revision + 1;
  out.revised_from = stored.id;
  out.revised_by_operation = op_id;
  out.estimator_updates = static_cast<std::uint32_t>(estimator->updates());
  std::vector<StiffnessTemplate> templates;
  for (auto& t : storage_.all_templates()) templates.push_back(std::move(t.tmpl));
  if (!templates.empty()) out.classification = classify(out.profile, templates);
  return out;
}

SpaModel Controller::fingers_mean_model() const {
  const StoredModel left = storage_.active_model(FingerSide::kLeft);
  const StoredModel right = storage_.active_model(FingerSide::kRight);
  try {
    return mean_model(left.model, right.model);
  } catch (const InvalidArgument& e) {
    throw FailedPrecondition(e.reason(), "the fingers' active models " + left.id + " and " +
                                             right.id +
                                             " cannot be averaged for one pressure: " + e.what());
  }
}

GraspResult Controller::grasp(const GraspCommand& command, const CallContext& ctx) {
  // A plan stores nothing: its log row is written once, at its end.
  return logged("Grasp", ctx, command.dry_run, [&](Op& op) {
    const Target target = target_of(command);
    const double lo = min_pressure_kpa(), hi = max_pressure_kpa();
    validate(command, target, lo, hi, settings_.safety.closed_loop_max_iterations);

    // The profile: the requested one, else the latest (a raw pressure needs none).
    std::optional<StoredProfile> stored;
    if (!command.profile_id.empty())
      stored = storage_.get_profile(command.profile_id);
    else if (!target.raw || storage_.latest_profile_id())
      stored = storage_.latest_profile();
    // The plan stays inside the pressures the active model (the closed loop's) can evaluate, so
    // that every plan can be executed (docs/planning.md, "Model range"). One pressure drives both
    // fingers: the loop uses the mean of the two fingers' active models.
    const SpaModel spa = fingers_mean_model();
    std::optional<GraspPlanner> planner;
    if (stored) planner.emplace(stored->profile, plan_limits(spa));

    GraspResult result;
    result.plan = plan_for(target, planner ? &*planner : nullptr);
    result.profile_id = stored ? stored->id : "";
    result.operation_id = op.id;
    if (command.dry_run) {
      result.outcome = GraspOutcome::kPlanned;
      return result;
    }
    const auto pipeline = this->pipeline();
    if (command.closed_loop && !pipeline)
      throw FailedPrecondition("NO_CAMERA", "closed loop needs the stereo camera");
    procedures::GraspLoopPlan loop;
    loop.pressure_kpa = result.plan.pressure_kpa;
    loop.min_pressure_kpa = lo;
    loop.max_pressure_kpa = hi;
    loop.settle = configured_settle_rule();
    loop.frames = static_cast<int>(std::max<std::uint32_t>(1, settings_.sensing.frames_per_step));
    loop.gap_mm = stored ? stored->profile.gap_mm : drivers::kNaN;
    loop.per_side = stored && stored->profile.source == DeflectionSource::kPerSide;
    if (command.closed_loop) {
      procedures::LoopTarget t;
      t.kind = target.kind;
      t.value = target.value;
      t.options.max_step_kpa = settings_.safety.max_closed_loop_step_kpa;
      if (command.tolerance_n) t.options.tolerance_n = *command.tolerance_n;
      if (command.tolerance_mm) t.options.tolerance_mm = *command.tolerance_mm;
      t.max_iterations =
          command.max_iterations.value_or(settings_.safety.closed_loop_max_iterations);
      loop.closed_loop = t;
    }
    std::uint32_t readings = 0;
    const procedures::GraspExecution run = [&] {
      try {
        return owner_.perform("Grasp", op.id, ctx.cancelled, [&](procedures::Motion& motion) {
          return procedures::run_grasp(
              motion, loop, spa, pipeline.get(), planner ? &*planner : nullptr,
              [&](const procedures::TipReading& m) {
                measurement_.set(m.left_mm, m.right_mm, m.valid ? m.force_n : drivers::kNaN);
                if (ctx.progress)
                  ctx.report(reading_progress(m, op.id, ++readings, loop,
                                              owner_.snapshot().commanded_pressure_kpa));
              });
        });
      } catch (...) {
        measurement_.clear();
        throw;
      }
    }();
    result.outcome = run.outcome;
    result.iterations = run.iterations;
    result.applied_pressure_kpa = run.applied_pressure_kpa;
    if (run.last.valid) {
      result.measured_deflection_mm = run.last.deflection_mm;
      result.measured_deformation_mm = run.measured_deformation_mm;
      result.measured_force_n = run.last.force_n;
    }
    if (command.closed_loop && stored) {
      if (auto revised = revise_profile(*stored, spa, run.iterations, op.id)) {
        check_caller(ctx, "the revised profile");
        *revised = storage_.add_profile(std::move(*revised), op.id);
        op.result_id = revised->id;
        op.closed = true;
        result.revised_profile_id = revised->id;
        if (sink_) sink_->profile(revised->profile, revised->id, revised->classification.label);
      }
    }
    return result;
  });
}

}  // namespace spg::domain
