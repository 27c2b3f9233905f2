// FitSPAModel: from a calibration table, or by running the driver's calibration rig.
#include "oplog.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/domain/validate.hpp"
#include "spg/procedures/rig.hpp"

namespace spg::domain {

FitOutcome Controller::fit_model(const FitCommand& command, const CallContext& ctx) {
  return logged("FitSPAModel", ctx, [&](Op& op) {
    FitOptions options;
    if (command.outlier_t) {
      require_positive("outlier_t", *command.outlier_t);
      options.outlier_t = *command.outlier_t;
    }
    options.cancelled = ctx.cancelled;
    const auto* grid = std::get_if<RigGrid>(&command.source);
    if (grid) require_rig_reaches(command.side);
    const auto points =
        grid ? rig_points(*grid, ctx, op) : std::get<std::vector<CalibrationPoint>>(command.source);
    const char* field = grid ? "rig_grid" : "table";
    if (points.empty()) throw InvalidField(field, "EMPTY_TABLE", "the table has no points");
    const FitResult fit = with_field(field, [&] { return fit_spa_model(points, options); });
    StoredModel model;
    model.model = fit.model;
    model.rejected = fit.rejected;
    if (model.rejected.size() > kMaxStoredRejected) {
      model.rejected_omitted =
          static_cast<std::uint32_t>(model.rejected.size() - kMaxStoredRejected);
      model.rejected.resize(kMaxStoredRejected);
    }
    model.source = grid ? "rig" : "table";
    model.name = command.name.empty() ? "fit " + op.id : command.name;
    check_caller(ctx, "the fitted model");
    model = storage_.add_model(std::move(model), command.activate, op.id, command.side);
    op.result_id = model.id;
    op.closed = true;
    return FitOutcome{std::move(model), op.id};
  });
}

void Controller::require_rig_reaches(FingerSide side) const {
  const drivers::Capabilities caps = driver_.capabilities();
  if (!caps.has_rig) return;  // rig_points refuses it (NO_RIG), after checking the grid
  const FingerSide rig =
      caps.rig_side == drivers::RigSide::kLeft ? FingerSide::kLeft : FingerSide::kRight;
  if (side != FingerSide::kBoth && side != rig)
    throw FailedPrecondition("RIG_SIDE_UNREACHABLE",
                             std::string("the calibration rig blocks the ") + to_string(rig) +
                                 " finger, not the " + to_string(side) +
                                 " one: fit that finger from a table, or move the rig");
}

std::vector<CalibrationPoint> Controller::rig_points(const RigGrid& grid, const CallContext& ctx,
                                                     const Op& op) {
  procedures::RigCalibrationPlan plan;
  if (!grid.pressures_kpa.empty()) {
    plan.pressures_kpa = grid.pressures_kpa;
    for (double p : plan.pressures_kpa)
      require_in_range("rig_grid.pressure_stop_kpa", p, settings_.safety.min_pressure_kpa,
                       settings_.safety.max_pressure_kpa, "PRESSURE_OUT_OF_RANGE");
  }
  if (!grid.deflections_mm.empty()) plan.deflections_mm = grid.deflections_mm;
  plan.settle = configured_settle_rule();
  if (!driver_.capabilities().has_rig)
    throw FailedPrecondition("NO_RIG", "the driver has no calibration rig");
  return owner_.perform("FitSPAModel", op.id, ctx.cancelled, [&](procedures::Motion& motion) {
    return procedures::run_rig_calibration(motion, plan, [&](const procedures::RigProgress& p) {
      motion.set_progress(static_cast<std::uint32_t>(p.point),
                          static_cast<std::uint32_t>(p.points));
      if (!ctx.progress) return;
      Progress out;
      out.operation_id = op.id;
      out.operation = "FitSPAModel";
      out.phase = "rig_point";
      out.step = static_cast<std::uint32_t>(p.point) + 1;  // the point about to be measured
      out.steps = static_cast<std::uint32_t>(p.points);
      out.pressure_kpa = p.pressure_kpa;
      out.deflection_mm = p.deflection_mm;
      ctx.report(out);
    });
  });
}

}  // namespace spg::domain
