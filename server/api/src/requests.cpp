// Wire <-> domain converters (requests.hpp).
#include "spg/api/requests.hpp"

#include <cmath>

#include "spg/core/classify.hpp"
#include "spg/domain/validate.hpp"
#include "spg/wire/convert.hpp"

namespace spg::api {
namespace {

using domain::require_finite;
using domain::require_non_negative;
using domain::require_positive;

std::optional<double> nonzero(double v) {
  return v != 0.0 ? std::optional<double>(v) : std::nullopt;
}
std::optional<std::uint32_t> nonzero(std::uint32_t v) {
  return v != 0 ? std::optional<std::uint32_t>(v) : std::nullopt;
}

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
  if (n > static_cast<double>(kMaxGridValues))
    throw InvalidField(fs, "GRID_TOO_LARGE",
                       "more than " + std::to_string(kMaxGridValues) + " grid values");
  std::vector<double> v;
  for (int i = 0; i < static_cast<int>(n); ++i) v.push_back(start + i * step);
  return v;
}

domain::RigGrid rig_grid(const v1::RigGrid& g) {
  domain::RigGrid out;
  const bool all_zero = g.deflection_start_mm() == 0 && g.deflection_stop_mm() == 0 &&
                        g.deflection_step_mm() == 0 && g.pressure_start_kpa() == 0 &&
                        g.pressure_stop_kpa() == 0 && g.pressure_step_kpa() == 0;
  if (all_zero) return out;  // the study's grid
  out.deflections_mm = grid("rig_grid.deflection", "mm", g.deflection_start_mm(),
                            g.deflection_stop_mm(), g.deflection_step_mm());
  out.pressures_kpa = grid("rig_grid.pressure", "kpa", g.pressure_start_kpa(),
                           g.pressure_stop_kpa(), g.pressure_step_kpa());
  return out;
}

void check_table_text(const std::string& field, const std::string& text) {
  if (text.empty()) throw InvalidField(field, "EMPTY_TABLE", field + " is empty");
  if (text.size() > kMaxTableBytes)
    throw InvalidField(field, "TOO_LARGE",
                       field + " has " + std::to_string(text.size()) + " bytes; at most " +
                           std::to_string(kMaxTableBytes));
  if (text.find('\0') != std::string::npos)
    throw InvalidField(field, "NOT_TEXT", field + " contains a NUL byte: not a CSV text");
}

}  // namespace

const std::string& bounded(const std::string& field, const std::string& value) {
  if (value.size() > kMaxNameBytes)
    throw InvalidField(field, "TOO_LONG",
                       field + " has " + std::to_string(value.size()) + " bytes; at most " +
                           std::to_string(kMaxNameBytes));
  return value;
}

domain::FitCommand to_command(const v1::FitSPAModelRequest& r) {
  domain::FitCommand c;
  c.name = bounded("name", r.name());
  c.activate = r.activate();
  c.outlier_t = nonzero(r.outlier_t());
  c.side = wire::finger_side_from_proto(r.side());
  switch (r.source_case()) {
    case v1::FitSPAModelRequest::kTableCsv:
      check_table_text("table_csv", r.table_csv());
      c.source =
          domain::with_field("table_csv", [&] { return parse_calibration_csv(r.table_csv()); });
      break;
    case v1::FitSPAModelRequest::kTable: {
      if (r.table().points_size() == 0)
        throw InvalidField("table.points", "EMPTY_TABLE", "the table has no points");
      if (static_cast<std::size_t>(r.table().points_size()) > kMaxCalibrationPoints)
        throw InvalidField("table.points", "TOO_LARGE",
                           "at most " + std::to_string(kMaxCalibrationPoints) + " points");
      std::vector<CalibrationPoint> points;
      points.reserve(static_cast<std::size_t>(r.table().points_size()));
      for (const auto& p : r.table().points())
        points.push_back({p.deflection_mm(), p.pressure_kpa(), p.force_n()});
      c.source = std::move(points);
      break;
    }
    case v1::FitSPAModelRequest::kRigGrid:
      c.source = rig_grid(r.rig_grid());
      break;
    default:
      throw InvalidField("source", "MISSING_SOURCE", "give one of table_csv, table or rig_grid");
  }
  return c;
}

domain::SenseCommand to_command(const v1::SenseStiffnessRequest& r) {
  domain::SenseCommand c;
  c.pressures_kpa.assign(r.pressures_kpa().begin(), r.pressures_kpa().end());
  c.settle_consecutive_reads = nonzero(r.settle_consecutive_reads());
  c.settle_tolerance_kpa = nonzero(r.settle_tolerance_kpa());
  c.settle_timeout_ms = nonzero(r.settle_timeout_ms());
  c.frames_per_step = nonzero(r.frames_per_step());
  c.hold_between_steps = r.hold_between_steps();
  c.deflection_source = r.deflection_source() == v1::DEFLECTION_SOURCE_PER_SIDE
                            ? DeflectionSource::kPerSide
                            : DeflectionSource::kSymmetric;
  c.name = bounded("name", r.name());
  c.mode = r.mode() == v1::SENSE_MODE_RAMP ? domain::SenseMode::kRamp : domain::SenseMode::kSteps;
  c.ramp_rate_kpa_per_s = nonzero(r.ramp_rate_kpa_per_s());
  return c;
}

domain::GraspCommand to_command(const v1::GraspRequest& r) {
  domain::GraspCommand c;
  switch (r.target_case()) {
    case v1::GraspRequest::kTargetForceN:
      c.target = domain::ForceTarget{r.target_force_n()};
      break;
    case v1::GraspRequest::kTargetDeformationMm:
      c.target = domain::DeformationTarget{r.target_deformation_mm()};
      break;
    case v1::GraspRequest::kTargetPressureKpa:
      c.target = domain::PressureTarget{r.target_pressure_kpa()};
      break;
    default:
      throw InvalidField("target", "MISSING_TARGET",
                         "give one of target_force_n, target_deformation_mm, target_pressure_kpa");
  }
  c.profile_id = bounded("profile_id", r.profile_id());
  c.dry_run = r.dry_run();
  c.closed_loop = r.closed_loop();
  c.max_iterations = nonzero(r.max_iterations());
  c.tolerance_n = nonzero(r.tolerance_n());
  c.tolerance_mm = nonzero(r.tolerance_mm());
  return c;
}

std::vector<StiffnessTemplate> templates_of(const v1::ImportTemplateRequest& r) {
  check_table_text("table_csv", r.table_csv());
  auto templates =
      domain::with_field("table_csv", [&] { return parse_compression_csv(r.table_csv()); });
  for (const auto& t : templates) bounded("table_csv", t.label);
  return templates;
}

domain::PageRequest page_of(std::uint32_t page_size, const std::string& page_token,
                            std::uint32_t legacy_limit) {
  domain::PageRequest p;
  p.page_size = page_size != 0 ? page_size : legacy_limit;
  p.page_token = bounded("page_token", page_token);
  return p;
}

v1::FitSPAModelResponse to_response(const domain::FitOutcome& o) {
  v1::FitSPAModelResponse r;
  *r.mutable_model() = wire::to_proto(o.model);
  *r.mutable_rejected_points() = r.model().rejected_points();
  r.set_operation_id(o.operation_id);
  return r;
}

v1::SenseStiffnessResponse to_response(const domain::SenseOutcome& o) {
  v1::SenseStiffnessResponse r;
  *r.mutable_profile() = wire::to_proto(o.profile);
  r.set_operation_id(o.operation_id);
  return r;
}

namespace {

v1::GraspOutcome to_proto(procedures::GraspOutcome o) {
  switch (o) {
    case procedures::GraspOutcome::kPlanned:
      return v1::GRASP_OUTCOME_PLANNED;
    case procedures::GraspOutcome::kApplied:
      return v1::GRASP_OUTCOME_APPLIED;
    case procedures::GraspOutcome::kConverged:
      return v1::GRASP_OUTCOME_CONVERGED;
    case procedures::GraspOutcome::kNotConverged:
      return v1::GRASP_OUTCOME_NOT_CONVERGED;
    case procedures::GraspOutcome::kNoContact:
      return v1::GRASP_OUTCOME_NO_CONTACT;
  }
  return v1::GRASP_OUTCOME_UNSPECIFIED;
}

v1::GripperStateKind to_proto(domain::StateKind k) {
  switch (k) {
    case domain::StateKind::kIdle:
      return v1::GRIPPER_STATE_KIND_IDLE;
    case domain::StateKind::kBusy:
      return v1::GRIPPER_STATE_KIND_BUSY;
    case domain::StateKind::kHolding:
      return v1::GRIPPER_STATE_KIND_HOLDING;
    case domain::StateKind::kFault:
      return v1::GRIPPER_STATE_KIND_FAULT;
  }
  return v1::GRIPPER_STATE_KIND_UNSPECIFIED;
}

}  // namespace

v1::GraspResponse to_response(const domain::GraspResult& g) {
  v1::GraspResponse r;
  *r.mutable_plan() = wire::to_proto(g.plan);
  r.set_outcome(to_proto(g.outcome));
  r.set_measured_deformation_mm(g.measured_deformation_mm);
  r.set_measured_force_n(g.measured_force_n);
  r.set_measured_deflection_mm(g.measured_deflection_mm);
  r.set_applied_pressure_kpa(g.applied_pressure_kpa);
  for (const auto& i : g.iterations) {
    auto* it = r.add_iterations();
    it->set_applied_pressure_kpa(i.applied_pressure_kpa);
    it->set_measured_deflection_mm(i.measured_deflection_mm);
    it->set_measured_deformation_mm(i.measured_deformation_mm);
    it->set_measured_force_n(i.measured_force_n);
    it->set_error(i.error);
    it->set_extrapolated(i.extrapolated);
  }
  r.set_profile_id(g.profile_id);
  r.set_operation_id(g.operation_id);
  r.set_revised_profile_id(g.revised_profile_id);
  return r;
}

v1::ReleaseResponse to_response(const domain::ReleaseResult& result) {
  v1::ReleaseResponse r;
  r.set_pressure_kpa(result.pressure_kpa);
  return r;
}

v1::StopResponse to_response(const domain::StopResult& result) {
  v1::StopResponse r;
  r.set_interrupted_operation(result.interrupted_operation);
  r.set_pressure_kpa(result.pressure_kpa);
  return r;
}

v1::GripperState to_proto(const domain::GripperStatus& st) {
  v1::GripperState s;
  s.set_gripper_id(st.gripper_id);
  s.set_kind(to_proto(st.kind));
  s.set_operation(st.operation);
  s.set_operation_id(st.operation_id);
  s.set_pressure_kpa(st.pressure_kpa);
  s.set_commanded_pressure_kpa(st.commanded_pressure_kpa);
  s.set_active_model_id(st.left_active_model_id);  // the field before per-finger models
  s.set_left_active_model_id(st.left_active_model_id);
  s.set_right_active_model_id(st.right_active_model_id);
  s.set_latest_profile_id(st.latest_profile_id);
  s.set_driver_state(st.driver_state);
  s.set_last_error(st.last_error);
  s.set_telemetry_conflict(st.telemetry_conflict);
  s.set_step_index(st.step_index);
  s.set_step_count(st.step_count);
  wire::set_time(s.mutable_time(), st.time_unix_ms);
  if (st.mock_truth) {
    const domain::MockTruthView& t = *st.mock_truth;
    auto* m = s.mutable_mock_truth();
    m->set_true_pressure_kpa(t.true_pressure_kpa);
    m->set_left_deflection_mm(t.left_deflection_mm);
    m->set_right_deflection_mm(t.right_deflection_mm);
    m->set_left_force_n(t.left_force_n);
    m->set_right_force_n(t.right_force_n);
    m->set_left_deformation_mm(t.left_deformation_mm);
    m->set_right_deformation_mm(t.right_deformation_mm);
    m->set_left_touching(t.left_touching);
    m->set_right_touching(t.right_touching);
    m->set_object_width_mm(t.object_width_mm);
    m->set_left_gap_mm(t.left_gap_mm);
    m->set_right_gap_mm(t.right_gap_mm);
  }
  return s;
}

v1::GetInfoResponse to_proto(const domain::DaemonInfo& i) {
  v1::GetInfoResponse r;
  r.set_gripper_id(i.gripper_id);
  r.set_daemon_version(i.daemon_version);
  r.set_api_version("spg.v1");
  r.set_driver_kind(i.driver_kind);
  r.set_driver_description(i.driver_description);
  r.mutable_capabilities()->set_calibration_rig(i.has_rig);
  r.mutable_capabilities()->set_camera(i.has_camera);
  r.mutable_capabilities()->set_pressure_sensor(true);
  r.mutable_capabilities()->set_closed_loop(i.closed_loop);
  auto* l = r.mutable_limits();
  l->set_min_pressure_kpa(i.min_pressure_kpa);
  l->set_max_pressure_kpa(i.max_pressure_kpa);
  l->set_max_deflection_mm(i.max_deflection_mm);
  l->set_closed_loop_max_iterations(i.closed_loop_max_iterations);
  l->set_max_sweep_steps(i.max_sweep_steps);
  wire::set_time(r.mutable_start_time(), i.start_unix_ms);
  return r;
}

}  // namespace spg::api
