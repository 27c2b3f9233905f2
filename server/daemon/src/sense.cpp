// SenseStiffness: sweep, sensing, classification, storage.
#include <algorithm>
#include <cmath>

#include "controller_impl.hpp"
#include "spg/core/classify.hpp"
#include "spg/drivers/sweep.hpp"
#include "spg/server/convert.hpp"
#include "validate.hpp"

namespace spg::server {
namespace {

std::vector<double> sweep_pressures(const v1::SenseStiffnessRequest& request,
                                    const SafetyLimits& safety) {
  std::vector<double> p(request.pressures_kpa().begin(), request.pressures_kpa().end());
  if (p.empty()) p = {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100};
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
    throw InvalidField("pressures_kpa", "TOO_FEW_STEPS", "a sweep needs at least two pressures above 0");
  if (p.size() > safety.max_sweep_steps)
    throw InvalidField("pressures_kpa", "TOO_MANY_STEPS",
                       "at most " + std::to_string(safety.max_sweep_steps) + " steps");
  return p;
}

drivers::SettleRule settle_rule(const v1::SenseStiffnessRequest& request, const SensingDefaults& d) {
  drivers::SettleRule rule;
  rule.consecutive_reads = static_cast<int>(request.settle_consecutive_reads() != 0
                                                ? request.settle_consecutive_reads()
                                                : d.settle_consecutive_reads);
  if (request.settle_tolerance_kpa() != 0.0)
    require_positive("settle_tolerance_kpa", request.settle_tolerance_kpa());
  rule.tolerance_kpa =
      request.settle_tolerance_kpa() != 0.0 ? request.settle_tolerance_kpa() : d.settle_tolerance_kpa;
  rule.timeout_s = (request.settle_timeout_ms() != 0 ? request.settle_timeout_ms()
                                                     : d.settle_timeout_ms) / 1000.0;
  return rule;
}

}  // namespace

void Controller::note_frame(const drivers::SweepFrame& frame, const SpaModel& spa) noexcept {
  if (!frame.valid) {
    measurement_.set(kNaN, kNaN, kNaN);
    return;
  }
  const vision::SideDeflection& d = frame.deflection;
  double force = kNaN;
  try {
    if (std::isfinite(d.symmetric_mm)) force = std::max(0.0, spa.force_n(d.symmetric_mm, frame.pressure_kpa));
  } catch (...) {
  }
  measurement_.set(d.left_mm, d.right_mm, force);
}

StiffnessProfile Controller::run_sensing(const v1::SenseStiffnessRequest& request,
                                         const CallContext& ctx, ActuationOwner::Motion& motion,
                                         const GripperModel& model) {
  drivers::SweepPlan plan;
  plan.pressures_kpa = sweep_pressures(request, config_.safety);
  plan.settle = settle_rule(request, config_.sensing);
  plan.release_between_steps = !request.hold_between_steps();
  const std::uint32_t frames =
      request.frames_per_step() != 0 ? request.frames_per_step() : config_.sensing.frames_per_step;
  if (frames > 100) throw InvalidField("frames_per_step", "TOO_MANY_FRAMES", "at most 100 frames");
  plan.frames_per_step = static_cast<int>(frames);
  if (!pipeline_)
    throw FailedPrecondition("NO_CAMERA", "the driver has no usable stereo camera calibration");

  const auto cancelled = [&] { return ctx.cancelled() || motion.stopped(); };
  const auto steps = static_cast<std::uint32_t>(plan.pressures_kpa.size());
  const std::string op_id = motion.id();
  drivers::SweepResult sweep;
  try {
    sweep = drivers::run_sweep(driver_, *pipeline_, plan, cancelled,
                               [&](const drivers::SweepProgress& p) {
                                 const auto k = static_cast<std::uint32_t>(std::max(0, p.step));
                                 motion.set_progress(k, steps);
                                 if (p.frame) note_frame(*p.frame, model.left);
                                 if (sink_ && p.phase == "capture")
                                   sink_->operation(OpEvent::kProgress, op_id, "SenseStiffness",
                                                    ctx.peer, k + 1, steps, "");
                               });
  } catch (const Cancelled&) {
    motion.vent();
    measurement_.clear();
    if (motion.stopped()) throw Aborted("STOPPED", "the sweep was interrupted by Stop");
    throw;
  } catch (...) {
    try {
      motion.vent();
    } catch (const std::exception& e) {
      spdlog::error("vent after a failed sweep failed: {}", e.what());
    }
    measurement_.clear();
    throw;
  }
  motion.vent();
  measurement_.clear();
  SensingOptions options;
  if (request.deflection_source() == v1::DEFLECTION_SOURCE_PER_SIDE)
    options.source = DeflectionSource::kPerSide;
  return sense_stiffness(sweep.input, model, options);
}

v1::SenseStiffnessResponse Controller::sense(const v1::SenseStiffnessRequest& request,
                                             const CallContext& ctx) {
  return logged("SenseStiffness", ctx, [&](Op& op) {
    (void)sweep_pressures(request, config_.safety);  // bad input fails before anything moves
    (void)settle_rule(request, config_.sensing);
    const v1::SpaModel stored = storage_.active_model();
    const SpaModel spa = from_proto(stored);
    const GripperModel model{spa, spa};
    auto motion = owner_.begin("SenseStiffness", op.id);
    const StiffnessProfile profile = run_sensing(request, ctx, motion, model);

    v1::StiffnessProfile out = to_proto(profile);
    const auto templates = from_proto(storage_.list_templates());
    const Classification cls = classify(profile, templates);
    *out.mutable_classification() = to_proto(cls);
    out.set_model_id(stored.id());
    out.set_name(request.name());
    out = storage_.add_profile(std::move(out));
    op.result_id = out.id();
    if (sink_) sink_->profile(profile, out.id(), cls.label);
    v1::SenseStiffnessResponse response;
    *response.mutable_profile() = std::move(out);
    response.set_operation_id(op.id);
    return response;
  });
}

}  // namespace spg::server
