// SenseStiffness: sweep (procedures), sensing (core), classification, storage.
#include <algorithm>
#include <cmath>

#include "oplog.hpp"
#include "spg/core/classify.hpp"
#include "spg/domain/validate.hpp"
#include "spg/procedures/ramp.hpp"
#include "spg/procedures/sweep.hpp"

namespace spg::domain {
namespace {

/// Settle parameters a request may set (docs/api.md, "Limits").
constexpr std::uint32_t kMaxSettleTimeoutMs = 60000;
constexpr std::uint32_t kMaxSettleReads = 1000;
constexpr std::uint32_t kMaxFramesPerStep = 100;

std::vector<double> sweep_pressures(const SenseCommand& command, const SafetyLimits& safety) {
  std::vector<double> p = command.pressures_kpa;
  if (p.empty()) p = {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100};
  if (p.size() > safety.max_sweep_steps + 1)
    throw InvalidField("pressures_kpa", "TOO_MANY_STEPS",
                       "at most " + std::to_string(safety.max_sweep_steps) + " steps");
  for (double v : p) {
    require_non_negative("pressures_kpa", v);
    require_in_range("pressures_kpa", v, std::max(0.0, safety.min_pressure_kpa),
                     safety.max_pressure_kpa, "PRESSURE_OUT_OF_RANGE");
  }
  std::sort(p.begin(), p.end());
  if (std::adjacent_find(p.begin(), p.end()) != p.end())
    throw InvalidField("pressures_kpa", "DUPLICATE_PRESSURE", "pressures_kpa has a duplicate");
  if (p.front() != 0.0) p.insert(p.begin(), 0.0);
  if (p.size() < 3)
    throw InvalidField("pressures_kpa", "TOO_FEW_STEPS",
                       "a sweep needs at least two pressures above 0");
  if (p.size() > safety.max_sweep_steps)
    throw InvalidField("pressures_kpa", "TOO_MANY_STEPS",
                       "at most " + std::to_string(safety.max_sweep_steps) + " steps");
  return p;
}

procedures::SettleRule settle_rule(const SenseCommand& command, const SensingDefaults& d) {
  procedures::SettleRule rule;
  const std::uint32_t reads = command.settle_consecutive_reads.value_or(d.settle_consecutive_reads);
  require_in_range("settle_consecutive_reads", reads, 1, kMaxSettleReads, "SETTLE_OUT_OF_RANGE");
  rule.consecutive_reads = static_cast<int>(reads);
  if (command.settle_tolerance_kpa)
    require_positive("settle_tolerance_kpa", *command.settle_tolerance_kpa);
  rule.tolerance_kpa = command.settle_tolerance_kpa.value_or(d.settle_tolerance_kpa);
  const std::uint32_t timeout_ms = command.settle_timeout_ms.value_or(d.settle_timeout_ms);
  require_in_range("settle_timeout_ms", timeout_ms, 1, kMaxSettleTimeoutMs, "SETTLE_OUT_OF_RANGE");
  rule.timeout_s = timeout_ms / 1000.0;
  return rule;
}

int frames_per_step(const SenseCommand& command, const SensingDefaults& d) {
  const std::uint32_t frames = command.frames_per_step.value_or(d.frames_per_step);
  if (frames > kMaxFramesPerStep)
    throw InvalidField("frames_per_step", "TOO_MANY_FRAMES",
                       "at most " + std::to_string(kMaxFramesPerStep) + " frames");
  return static_cast<int>(std::max<std::uint32_t>(1, frames));
}

/// The ramp of a kRamp command (to the largest sweep pressure); the rate is checked here so that
/// bad input fails before anything moves.
procedures::RampPlan ramp_plan(const SenseCommand& command, const std::vector<double>& pressures,
                               const procedures::SettleRule& rule) {
  procedures::RampPlan plan;
  plan.end_kpa = pressures.back();
  plan.settle = rule;
  if (command.ramp_rate_kpa_per_s) plan.rate_kpa_per_s = *command.ramp_rate_kpa_per_s;
  with_field("ramp_rate_kpa_per_s", [&] { procedures::check_ramp_plan(plan); });
  return plan;
}

/// A sweep callback as progress: step k is 1-based (the rest frame is step 0, "done" is the
/// last); "measured" carries the frame's deflection and the force note_frame just recorded.
Progress sweep_progress(const procedures::SweepProgress& p, const std::string& op_id,
                        std::uint32_t steps, const TipMeasurement& latest) {
  Progress out;
  out.operation_id = op_id;
  out.operation = "SenseStiffness";
  out.phase = p.phase;
  out.step = p.step < 0 ? 0u : std::min(static_cast<std::uint32_t>(p.step) + 1, steps);
  out.steps = steps;
  out.pressure_kpa = p.pressure_kpa;
  if (p.frame && p.frame->valid) {
    out.deflection_mm = p.frame->deflection.symmetric_mm;
    out.force_n = latest.force_n;
  }
  return out;
}

}  // namespace

void Controller::note_frame(const procedures::SweepFrame& frame, const SpaModel& spa) noexcept {
  if (!frame.valid) {
    measurement_.set(drivers::kNaN, drivers::kNaN, drivers::kNaN);
    return;
  }
  const vision::SideDeflection& d = frame.deflection;
  double force = drivers::kNaN;
  try {
    if (std::isfinite(d.symmetric_mm))
      force = std::max(0.0, spa.force_n(d.symmetric_mm, std::isfinite(frame.measured_pressure_kpa)
                                                            ? frame.measured_pressure_kpa
                                                            : frame.pressure_kpa));
  } catch (...) {
  }
  measurement_.set(d.left_mm, d.right_mm, force);
}

StiffnessProfile Controller::run_sensing(const SenseCommand& command, const CallContext& ctx,
                                         const Op& op, const GripperModel& model) {
  procedures::SweepPlan plan;
  plan.pressures_kpa = sweep_pressures(command, settings_.safety);
  plan.settle = settle_rule(command, settings_.sensing);
  plan.release_between_steps = !command.hold_between_steps;
  plan.frames_per_step = frames_per_step(command, settings_.sensing);
  const auto pipeline = this->pipeline();  // a CalibrateCamera meanwhile does not change it
  if (!pipeline)
    throw FailedPrecondition("NO_CAMERA", "the driver has no usable stereo camera calibration");

  const bool ramp = command.mode == SenseMode::kRamp;
  // The live force note (one force for both tips) uses the fingers' mean model; with models
  // that share no pressure (sensing then rejects the steps) the left one.
  SpaModel mean = model.left;
  try {
    mean = mean_model(model.left, model.right);
  } catch (const InvalidArgument&) {
  }
  procedures::RampPlan ramp_run;
  if (ramp) ramp_run = ramp_plan(command, plan.pressures_kpa, plan.settle);
  const procedures::SweepResult sweep =
      owner_.perform("SenseStiffness", op.id, ctx.cancelled, [&](procedures::Motion& motion) {
        const auto on_progress = [&](const procedures::SweepProgress& p) {
          const auto steps = static_cast<std::uint32_t>(p.steps);
          const auto k = static_cast<std::uint32_t>(std::max(0, p.step));
          motion.set_progress(k, steps);
          if (p.frame) note_frame(*p.frame, mean);
          if (ctx.progress) ctx.report(sweep_progress(p, op.id, steps, latest_measurement()));
          if (sink_ && (p.phase == "capture" || (ramp && p.phase == "measured")))
            sink_->operation(OpEvent::kProgress, op.id, "SenseStiffness", ctx.peer, k + 1, steps,
                             "");
        };
        return ramp ? procedures::run_ramp_sweep(motion, *pipeline, ramp_run, on_progress)
                    : procedures::run_sweep(motion, *pipeline, plan, on_progress);
      });
  measurement_.clear();
  SensingOptions options;
  options.source = command.deflection_source;
  return sense_stiffness(sweep.input, model, options);
}

SenseOutcome Controller::sense(const SenseCommand& command, const CallContext& ctx) {
  return logged("SenseStiffness", ctx, [&](Op& op) {
    // Bad input fails before anything moves.
    (void)sweep_pressures(command, settings_.safety);
    (void)settle_rule(command, settings_.sensing);
    (void)frames_per_step(command, settings_.sensing);
    if (command.mode == SenseMode::kRamp)
      (void)ramp_plan(command, sweep_pressures(command, settings_.safety),
                      settle_rule(command, settings_.sensing));
    // Each finger's active model (issue 11); the profile names the left one's id, and the
    // right one's too when they differ ("<left>,<right>").
    const StoredModel left = storage_.active_model(FingerSide::kLeft);
    const StoredModel right = storage_.active_model(FingerSide::kRight);
    const GripperModel model{left.model, right.model};
    StiffnessProfile profile;
    try {
      profile = run_sensing(command, ctx, op, model);
    } catch (...) {
      measurement_.clear();
      throw;
    }
    std::vector<StiffnessTemplate> templates;
    for (auto& t : storage_.all_templates()) templates.push_back(std::move(t.tmpl));
    StoredProfile out;
    out.classification = classify(profile, templates);
    out.profile = std::move(profile);
    out.model_id = left.id == right.id ? left.id : left.id + "," + right.id;
    out.name = command.name;
    check_caller(ctx, "the profile");
    out = storage_.add_profile(std::move(out), op.id);
    op.result_id = out.id;
    op.closed = true;
    if (sink_) sink_->profile(out.profile, out.id, out.classification.label);
    return SenseOutcome{std::move(out), op.id};
  });
}

}  // namespace spg::domain
