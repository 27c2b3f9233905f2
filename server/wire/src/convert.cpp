#include "spg/wire/convert.hpp"

#include <algorithm>

#include "spg/core/error.hpp"

namespace spg::wire {

v1::SpaLine to_proto(const SpaLine& l) {
  v1::SpaLine p;
  p.set_pressure_kpa(l.pressure_kpa);
  p.set_slope_n_per_mm(l.slope_n_per_mm);
  p.set_intercept_n(l.intercept_n);
  p.set_slope_ci95_n_per_mm(l.slope_ci95_n_per_mm);
  p.set_intercept_ci95_n(l.intercept_ci95_n);
  p.set_rmse_n(l.rmse_n);
  p.set_points_used(l.points_used);
  p.set_mean_deflection_mm(l.mean_deflection_mm);
  return p;
}

v1::RejectedPoint to_proto(const RejectedPoint& r) {
  v1::RejectedPoint p;
  p.set_deflection_mm(r.point.deflection_mm);
  p.set_pressure_kpa(r.point.pressure_kpa);
  p.set_force_n(r.point.force_n);
  p.set_reason(r.reason);
  p.set_detail(r.detail);
  return p;
}

v1::SpaModel to_proto(const SpaModel& m) {
  v1::SpaModel p;
  p.set_name(m.name());
  for (const auto& l : m.lines()) *p.add_lines() = to_proto(l);
  if (m.calibrated_deflection_mm() < SpaModel::kMaxDeflectionMm)
    p.set_calibrated_deflection_mm(m.calibrated_deflection_mm());
  return p;
}

SpaModel from_proto(const v1::SpaModel& p) {
  std::vector<SpaLine> lines;
  for (const auto& l : p.lines()) {
    SpaLine s;
    s.pressure_kpa = l.pressure_kpa();
    s.slope_n_per_mm = l.slope_n_per_mm();
    s.intercept_n = l.intercept_n();
    s.slope_ci95_n_per_mm = l.slope_ci95_n_per_mm();
    s.intercept_ci95_n = l.intercept_ci95_n();
    s.rmse_n = l.rmse_n();
    s.points_used = l.points_used();
    s.mean_deflection_mm = l.mean_deflection_mm();
    lines.push_back(s);
  }
  SpaModel m(std::move(lines), p.name());
  if (p.calibrated_deflection_mm() > 0.0)
    m.set_calibrated_deflection_mm(p.calibrated_deflection_mm());
  return m;
}

namespace {

v1::DeflectionSource to_proto(DeflectionSource s) {
  return s == DeflectionSource::kPerSide ? v1::DEFLECTION_SOURCE_PER_SIDE
                                         : v1::DEFLECTION_SOURCE_SYMMETRIC;
}

}  // namespace

v1::StiffnessProfile to_proto(const StiffnessProfile& s) {
  v1::StiffnessProfile p;
  for (const auto& st : s.steps) {
    auto* q = p.add_steps();
    q->set_pressure_kpa(st.pressure_kpa);
    q->set_deflection_mm(st.deflection_mm);
    q->set_symmetric_deflection_mm(st.symmetric_deflection_mm);
    q->set_left_deflection_mm(st.left_deflection_mm);
    q->set_right_deflection_mm(st.right_deflection_mm);
    q->set_force_n(st.force_n);
    q->set_deformation_mm(st.deformation_mm);
    q->set_stiffness_n_per_mm(st.stiffness_n_per_mm);
    q->set_accepted(st.accepted);
    q->set_reason(st.reason);
    q->set_force_ci95_n(st.force_ci95_n);
    q->set_deformation_ci95_mm(st.deformation_ci95_mm);
    q->set_left_force_n(st.left_force_n);
    q->set_right_force_n(st.right_force_n);
    q->set_force_mismatch_n(st.force_mismatch_n);
    q->set_smoothed_stiffness_n_per_mm(st.smoothed_stiffness_n_per_mm);
    q->set_stiffness_sigma_n_per_mm(st.stiffness_sigma_n_per_mm);
  }
  for (const auto& c : s.curve) {
    auto* q = p.add_curve();
    q->set_pressure_kpa(c.pressure_kpa);
    q->set_deformation_mm(c.deformation_mm);
    q->set_force_n(c.force_n);
    q->set_stiffness_n_per_mm(c.stiffness_n_per_mm);
    q->set_stiffness_sigma_n_per_mm(c.stiffness_sigma_n_per_mm);
  }
  p.set_gap_mm(s.gap_mm);
  p.set_left_gap_mm(s.left_gap_mm);
  p.set_right_gap_mm(s.right_gap_mm);
  p.set_object_width_mm(s.object_width_mm);
  p.set_max_force_mismatch_n(s.max_force_mismatch_n);
  p.set_deflection_source(to_proto(s.source));
  return p;
}

StiffnessProfile from_proto(const v1::StiffnessProfile& p) {
  StiffnessProfile s;
  for (const auto& q : p.steps()) {
    ProfileStep st;
    st.pressure_kpa = q.pressure_kpa();
    st.deflection_mm = q.deflection_mm();
    st.symmetric_deflection_mm = q.symmetric_deflection_mm();
    st.left_deflection_mm = q.left_deflection_mm();
    st.right_deflection_mm = q.right_deflection_mm();
    st.force_n = q.force_n();
    st.deformation_mm = q.deformation_mm();
    st.stiffness_n_per_mm = q.stiffness_n_per_mm();
    st.accepted = q.accepted();
    st.reason = q.reason();
    st.force_ci95_n = q.force_ci95_n();
    st.deformation_ci95_mm = q.deformation_ci95_mm();
    st.left_force_n = q.left_force_n();
    st.right_force_n = q.right_force_n();
    st.force_mismatch_n = q.force_mismatch_n();
    st.smoothed_stiffness_n_per_mm = q.smoothed_stiffness_n_per_mm();
    st.stiffness_sigma_n_per_mm = q.stiffness_sigma_n_per_mm();
    s.steps.push_back(st);
  }
  for (const auto& q : p.curve()) {
    CurvePoint c;
    c.pressure_kpa = q.pressure_kpa();
    c.deformation_mm = q.deformation_mm();
    c.force_n = q.force_n();
    c.stiffness_n_per_mm = q.stiffness_n_per_mm();
    c.stiffness_sigma_n_per_mm = q.stiffness_sigma_n_per_mm();
    s.curve.push_back(c);
  }
  s.gap_mm = p.gap_mm();
  s.left_gap_mm = p.left_gap_mm();
  s.right_gap_mm = p.right_gap_mm();
  s.object_width_mm = p.object_width_mm();
  s.max_force_mismatch_n = p.max_force_mismatch_n();
  s.source = p.deflection_source() == v1::DEFLECTION_SOURCE_PER_SIDE ? DeflectionSource::kPerSide
                                                                     : DeflectionSource::kSymmetric;
  return s;
}

v1::Classification to_proto(const Classification& c) {
  v1::Classification p;
  p.set_label(c.label);
  p.set_score(c.score);
  p.set_margin(c.margin);
  p.set_probability(c.probability);
  p.set_probability_steps(static_cast<std::uint32_t>(std::max(0, c.probability_steps)));
  for (const auto& r : c.ranking) {
    auto* q = p.add_ranking();
    q->set_label(r.label);
    q->set_score(r.score);
    q->set_distance(r.distance);
    q->set_rms_force_n(r.rms_force_n);
    q->set_probability(r.probability);
  }
  return p;
}

v1::StiffnessTemplate to_proto(const StiffnessTemplate& t) {
  v1::StiffnessTemplate p;
  p.set_label(t.label);
  for (const auto& pt : t.points) {
    auto* q = p.add_points();
    q->set_deformation_mm(pt.deformation_mm);
    q->set_force_n(pt.force_n);
  }
  return p;
}

StiffnessTemplate from_proto(const v1::StiffnessTemplate& p) {
  StiffnessTemplate t;
  t.label = p.label();
  for (const auto& q : p.points()) t.points.push_back({q.deformation_mm(), q.force_n()});
  return t;
}

std::vector<StiffnessTemplate> from_proto(const std::vector<v1::StiffnessTemplate>& templates) {
  std::vector<StiffnessTemplate> out;
  out.reserve(templates.size());
  for (const auto& t : templates) out.push_back(from_proto(t));
  return out;
}

v1::GraspPlan to_proto(const GraspPrediction& g) {
  v1::GraspPlan p;
  p.set_pressure_kpa(g.pressure_kpa);
  p.set_predicted_deformation_mm(g.deformation_mm);
  p.set_predicted_force_n(g.force_n);
  p.set_predicted_deflection_mm(g.deflection_mm);
  p.set_extrapolated(g.extrapolated);
  p.set_predicted_force_ci95_n(g.force_ci95_n);
  p.set_predicted_deformation_ci95_mm(g.deformation_ci95_mm);
  return p;
}

RejectedPoint from_proto(const v1::RejectedPoint& p) {
  RejectedPoint r;
  r.point = {p.deflection_mm(), p.pressure_kpa(), p.force_n()};
  r.reason = p.reason();
  r.detail = p.detail();
  return r;
}

Classification from_proto(const v1::Classification& p) {
  Classification c;
  c.label = p.label();
  c.score = p.score();
  c.margin = p.margin();
  // Profiles stored before issue 11 carry neither: unknown, not 0.
  c.probability = p.has_probability() ? p.probability() : kNaN;
  c.probability_steps = static_cast<int>(p.probability_steps());
  for (const auto& r : p.ranking()) {
    c.ranking.push_back({r.label(), r.score(), r.distance(),
                         r.has_rms_force_n() ? r.rms_force_n() : kNaN,
                         r.has_probability() ? r.probability() : kNaN});
  }
  return c;
}

void set_time(google::protobuf::Timestamp* t, std::int64_t ms) {
  t->set_seconds(ms / 1000);
  t->set_nanos(static_cast<std::int32_t>((ms % 1000) * 1000000));
}

std::int64_t unix_ms(const google::protobuf::Timestamp& t) {
  return t.seconds() * 1000 + t.nanos() / 1000000;
}

v1::SpaModel to_proto(const domain::StoredModel& m) {
  v1::SpaModel p = to_proto(m.model);
  p.set_id(m.id);
  p.set_name(m.name);
  p.set_source(m.source);
  p.set_active(m.active);
  set_time(p.mutable_create_time(), m.created_unix_ms);
  for (const auto& r : m.rejected) *p.add_rejected_points() = to_proto(r);
  p.set_rejected_points_omitted(m.rejected_omitted);
  return p;
}

domain::StoredModel stored_model_from_proto(const v1::SpaModel& p) {
  domain::StoredModel m;
  m.id = p.id();
  m.name = p.name();
  m.source = p.source();
  m.model = from_proto(p);
  m.active = p.active();
  m.created_unix_ms = unix_ms(p.create_time());
  for (const auto& r : p.rejected_points()) m.rejected.push_back(from_proto(r));
  m.rejected_omitted = p.rejected_points_omitted();
  return m;
}

v1::StiffnessProfile to_proto(const domain::StoredProfile& s) {
  v1::StiffnessProfile p = to_proto(s.profile);
  p.set_id(s.id);
  p.set_name(s.name);
  p.set_model_id(s.model_id);
  *p.mutable_classification() = to_proto(s.classification);
  set_time(p.mutable_create_time(), s.created_unix_ms);
  p.set_revision(s.revision);
  p.set_revised_from(s.revised_from);
  p.set_revised_by_operation(s.revised_by_operation);
  p.set_estimator_updates(s.estimator_updates);
  return p;
}

domain::StoredProfile stored_profile_from_proto(const v1::StiffnessProfile& p) {
  domain::StoredProfile s;
  s.id = p.id();
  s.name = p.name();
  s.model_id = p.model_id();
  s.profile = from_proto(p);
  s.classification = from_proto(p.classification());
  s.created_unix_ms = unix_ms(p.create_time());
  s.revision = p.revision();
  s.revised_from = p.revised_from();
  s.revised_by_operation = p.revised_by_operation();
  s.estimator_updates = p.estimator_updates();
  return s;
}

v1::StiffnessTemplate to_proto(const domain::StoredTemplate& t) {
  v1::StiffnessTemplate p = to_proto(t.tmpl);
  p.set_source(t.source);
  set_time(p.mutable_create_time(), t.created_unix_ms);
  return p;
}

domain::StoredTemplate stored_template_from_proto(const v1::StiffnessTemplate& p) {
  return {from_proto(p), p.source(), unix_ms(p.create_time())};
}

v1::Operation to_proto(const domain::OperationRecord& o) {
  v1::Operation p;
  p.set_id(o.id);
  p.set_name(o.name);
  set_time(p.mutable_start_time(), o.start_unix_ms);
  if (o.end_unix_ms) set_time(p.mutable_end_time(), *o.end_unix_ms);
  p.set_status_code(o.status_code);
  p.set_reason(o.reason);
  p.set_message(o.message);
  p.set_result_id(o.result_id);
  return p;
}

domain::FingerSide finger_side_from_proto(int side, const std::string& field) {
  switch (side) {
    case v1::FINGER_SIDE_UNSPECIFIED:
      return domain::FingerSide::kBoth;
    case v1::FINGER_SIDE_LEFT:
      return domain::FingerSide::kLeft;
    case v1::FINGER_SIDE_RIGHT:
      return domain::FingerSide::kRight;
    default:
      throw InvalidField(
          field, "INVALID_SIDE",
          field + " " + std::to_string(side) + " is not a FingerSide (0 both, 1 left, 2 right)");
  }
}

v1::FingerSide to_proto(domain::FingerSide side) {
  switch (side) {
    case domain::FingerSide::kLeft:
      return v1::FINGER_SIDE_LEFT;
    case domain::FingerSide::kRight:
      return v1::FINGER_SIDE_RIGHT;
    case domain::FingerSide::kBoth:
      break;
  }
  return v1::FINGER_SIDE_UNSPECIFIED;
}

}  // namespace spg::wire
