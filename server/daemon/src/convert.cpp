#include "spg/server/convert.hpp"

namespace spg::server {

v1::SpaLine to_proto(const SpaLine& l) {
  v1::SpaLine p;
  p.set_pressure_kpa(l.pressure_kpa);
  p.set_slope_n_per_mm(l.slope_n_per_mm);
  p.set_intercept_n(l.intercept_n);
  p.set_slope_ci95_n_per_mm(l.slope_ci95_n_per_mm);
  p.set_intercept_ci95_n(l.intercept_ci95_n);
  p.set_rmse_n(l.rmse_n);
  p.set_points_used(l.points_used);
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
    lines.push_back(s);
  }
  return SpaModel(std::move(lines), p.name());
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
  for (const auto& r : c.ranking) {
    auto* q = p.add_ranking();
    q->set_label(r.label);
    q->set_score(r.score);
    q->set_distance(r.distance);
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
  return p;
}

}  // namespace spg::server
