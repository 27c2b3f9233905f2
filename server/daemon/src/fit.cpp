// FitSPAModel: from a table in the request, or by running the driver's calibration rig.
#include <cmath>

#include "controller_impl.hpp"
#include "spg/drivers/sweep.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/server/convert.hpp"
#include "validate.hpp"

namespace spg::server {
namespace {

std::vector<CalibrationPoint> points_of(const v1::FitSPAModelRequest& request) {
  if (request.source_case() == v1::FitSPAModelRequest::kTableCsv) {
    if (request.table_csv().empty())
      throw InvalidField("table_csv", "EMPTY_TABLE", "table_csv is empty");
    return with_field("table_csv", [&] { return parse_calibration_csv(request.table_csv()); });
  }
  std::vector<CalibrationPoint> points;
  for (const auto& p : request.table().points()) points.push_back({p.deflection_mm(), p.pressure_kpa(), p.force_n()});
  if (points.empty()) throw InvalidField("table.points", "EMPTY_TABLE", "the table has no points");
  return points;
}

}  // namespace

v1::FitSPAModelResponse Controller::fit_model(const v1::FitSPAModelRequest& request,
                                              const CallContext& ctx) {
  return logged("FitSPAModel", ctx, [&](Op& op) {
    FitOptions options;
    if (request.outlier_t() != 0.0) {
      require_positive("outlier_t", request.outlier_t());
      options.outlier_t = request.outlier_t();
    }
    const auto source = request.source_case();
    if (source == v1::FitSPAModelRequest::SOURCE_NOT_SET)
      throw InvalidField("source", "MISSING_SOURCE", "give one of table_csv, table or rig_grid");
    const bool rig = source == v1::FitSPAModelRequest::kRigGrid;
    const auto points = rig ? rig_points(request.rig_grid(), ctx, op) : points_of(request);
    const char* field = rig ? "rig_grid" : source == v1::FitSPAModelRequest::kTableCsv ? "table_csv" : "table";
    const FitResult fit = with_field(field, [&] { return fit_spa_model(points, options); });
    v1::SpaModel model = to_proto(fit.model);
    model.set_source(rig ? "rig" : "table");
    for (const auto& r : fit.rejected) *model.add_rejected_points() = to_proto(r);
    model.set_name(request.name().empty() ? "fit " + op.id : request.name());
    model = storage_.add_model(std::move(model), request.activate());
    op.result_id = model.id();
    v1::FitSPAModelResponse response;
    *response.mutable_rejected_points() = model.rejected_points();
    *response.mutable_model() = std::move(model);
    response.set_operation_id(op.id);
    return response;
  });
}

}  // namespace spg::server

namespace spg::server {
namespace {

/// Inclusive grid; `name` is the field prefix, `unit` its unit suffix ("mm", "kpa").
std::vector<double> grid(const std::string& name, const std::string& unit, double start,
                         double stop, double step) {
  const std::string f0 = name + "_start_" + unit, f1 = name + "_stop_" + unit,
                    fs = name + "_step_" + unit;
  require_non_negative(f0, start);
  require_finite(f1, stop);
  require_positive(fs, step);
  if (stop < start) throw InvalidField(f1, "EMPTY_GRID", f1 + " is below " + f0);
  const double n = std::floor((stop - start) / step + 1e-9) + 1;
  if (n > 1000) throw InvalidField(fs, "GRID_TOO_LARGE", "more than 1000 grid values");
  std::vector<double> v;
  for (int i = 0; i < static_cast<int>(n); ++i) v.push_back(start + i * step);
  return v;
}

bool all_zero(const v1::RigGrid& g) {
  return g.deflection_start_mm() == 0 && g.deflection_stop_mm() == 0 &&
         g.deflection_step_mm() == 0 && g.pressure_start_kpa() == 0 &&
         g.pressure_stop_kpa() == 0 && g.pressure_step_kpa() == 0;
}

}  // namespace

std::vector<CalibrationPoint> Controller::rig_points(const v1::RigGrid& g, const CallContext& ctx,
                                                     const Op& op) {
  drivers::RigCalibrationPlan plan;
  if (!all_zero(g)) {
    plan.deflections_mm = grid("rig_grid.deflection", "mm", g.deflection_start_mm(),
                               g.deflection_stop_mm(), g.deflection_step_mm());
    plan.pressures_kpa = grid("rig_grid.pressure", "kpa", g.pressure_start_kpa(),
                              g.pressure_stop_kpa(), g.pressure_step_kpa());
    for (double p : plan.pressures_kpa)
      require_in_range("rig_grid.pressure_stop_kpa", p, config_.safety.min_pressure_kpa,
                       config_.safety.max_pressure_kpa, "PRESSURE_OUT_OF_RANGE");
  }
  plan.settle = configured_settle_rule();
  if (!driver_.capabilities().has_rig)
    throw FailedPrecondition("NO_RIG", "the driver has no calibration rig");

  auto motion = owner_.begin("FitSPAModel", op.id);
  const auto cancelled = [&] { return ctx.cancelled() || motion.stopped(); };
  std::vector<CalibrationPoint> points;
  try {
    points = drivers::run_rig_calibration(driver_, plan, cancelled,
                                          [&](const drivers::RigProgress& p) {
                                            motion.set_progress(static_cast<std::uint32_t>(p.point),
                                                                static_cast<std::uint32_t>(p.points));
                                          });
  } catch (const Cancelled&) {
    motion.vent();
    if (motion.stopped()) throw Aborted("STOPPED", "the calibration was interrupted by Stop");
    throw;
  }
  motion.vent();
  return points;
}

}  // namespace spg::server
