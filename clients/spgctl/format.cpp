#include "format.hpp"

#include <algorithm>
#include <ctime>
#include <map>

#include "output.hpp"

namespace spg::ctl {

std::string time_text(const google::protobuf::Timestamp& time) {
  if (time.seconds() == 0 && time.nanos() == 0) return "-";
  const std::time_t t = static_cast<std::time_t>(time.seconds());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::string state_kind_text(v1::GripperStateKind kind) {
  switch (kind) {
    case v1::GRIPPER_STATE_KIND_IDLE:
      return "idle";
    case v1::GRIPPER_STATE_KIND_BUSY:
      return "busy";
    case v1::GRIPPER_STATE_KIND_HOLDING:
      return "holding";
    case v1::GRIPPER_STATE_KIND_FAULT:
      return "fault";
    default:
      return "unspecified";
  }
}

std::string outcome_text(v1::GraspOutcome outcome) {
  switch (outcome) {
    case v1::GRASP_OUTCOME_PLANNED:
      return "planned (dry run)";
    case v1::GRASP_OUTCOME_APPLIED:
      return "applied (open loop)";
    case v1::GRASP_OUTCOME_CONVERGED:
      return "converged (closed loop)";
    case v1::GRASP_OUTCOME_NOT_CONVERGED:
      return "not converged (closed loop)";
    case v1::GRASP_OUTCOME_NO_CONTACT:
      return "no contact";
    default:
      return "unspecified";
  }
}

void print_model(std::ostream& out, const v1::SpaModel& model) {
  Fields fields;
  fields.add("model", model.id() + (model.active() ? " (active)" : ""));
  fields.add("name", model.name().empty() ? "-" : model.name());
  fields.add("source", model.source());
  fields.add("created", time_text(model.create_time()));
  fields.print(out);
  Table table(
      {"pressure_kpa", "slope_n_per_mm", "+-95%", "intercept_n", "+-95%", "rmse_n", "points"});
  for (const auto& line : model.lines()) {
    table.add({num(line.pressure_kpa(), 1), num(line.slope_n_per_mm(), 4),
               num(line.slope_ci95_n_per_mm(), 4), num(line.intercept_n(), 4),
               num(line.intercept_ci95_n(), 4), num(line.rmse_n(), 4),
               std::to_string(line.points_used())});
  }
  table.print(out);
  if (!model.rejected_points().empty()) print_rejected(out, model.rejected_points());
}

void print_rejected(std::ostream& out,
                    const google::protobuf::RepeatedPtrField<v1::RejectedPoint>& points) {
  out << "rejected points: " << points.size() << '\n';
  if (points.empty()) return;
  // Zero forces (the actuator no longer reaches the load cell) are many: one line per pressure.
  std::map<double, std::pair<double, double>> no_contact;  // pressure -> deflection range
  for (const auto& p : points) {
    if (p.reason() != "NO_CONTACT") continue;
    auto it = no_contact.find(p.pressure_kpa());
    if (it == no_contact.end()) {
      no_contact[p.pressure_kpa()] = {p.deflection_mm(), p.deflection_mm()};
    } else {
      it->second.first = std::min(it->second.first, p.deflection_mm());
      it->second.second = std::max(it->second.second, p.deflection_mm());
    }
  }
  for (const auto& [pressure, range] : no_contact) {
    out << "  NO_CONTACT at " << num(pressure, 1) << " kPa: zero force over " << num(range.first, 2)
        << ".." << num(range.second, 2) << " mm\n";
  }
  Table table({"deflection_mm", "pressure_kpa", "force_n", "reason", "detail"});
  for (const auto& p : points) {
    if (p.reason() == "NO_CONTACT") continue;
    table.add({num(p.deflection_mm(), 2), num(p.pressure_kpa(), 1), num(p.force_n(), 3), p.reason(),
               p.detail()});
  }
  if (!table.empty()) table.print(out);
}

void print_profile(std::ostream& out, const v1::StiffnessProfile& profile) {
  Fields fields;
  fields.add("profile", profile.id());
  if (!profile.name().empty()) fields.add("name", profile.name());
  fields.add("model", profile.model_id());
  fields.add("created", time_text(profile.create_time()));
  if (profile.revision() > 0) {
    fields.add("revision", std::to_string(profile.revision()) + " of " + profile.revised_from() +
                               " by " + profile.revised_by_operation() + " (" +
                               std::to_string(profile.estimator_updates()) + " measurements)");
  }
  fields.add("gap_mm", num(profile.gap_mm()) + "  (left " + num(profile.left_gap_mm()) +
                           ", right " + num(profile.right_gap_mm()) + ")");
  fields.add("object_width_mm", num(profile.object_width_mm()));
  fields.print(out);
  Table table({"pressure_kpa", "deflection_mm", "left_mm", "right_mm", "deformation_mm", "force_n",
               "+-95%", "stiffness_n_per_mm", "smoothed", "accepted"});
  for (const auto& s : profile.steps()) {
    table.add({num(s.pressure_kpa(), 1), num(s.deflection_mm()), num(s.left_deflection_mm()),
               num(s.right_deflection_mm()), num(s.deformation_mm()), num(s.force_n()),
               num(s.force_ci95_n()), num(s.stiffness_n_per_mm()),
               num(s.smoothed_stiffness_n_per_mm()), s.accepted() ? "yes" : "no " + s.reason()});
  }
  table.print(out);
  print_classification(out, profile.classification());
}

void print_classification(std::ostream& out, const v1::Classification& c) {
  out << "classification: " << (c.label().empty() ? "(none)" : c.label()) << "  score "
      << num(c.score()) << "  margin " << num(c.margin());
  if (c.has_probability()) {
    out << "  probability " << num(c.probability()) << " (" << c.probability_steps() << " steps)";
  }
  out << '\n';
  if (c.ranking().empty()) return;
  Table table({"rank", "template", "probability", "score", "distance", "rms_force_n"});
  int rank = 0;
  for (const auto& r : c.ranking()) {
    table.add({std::to_string(++rank), r.label(), r.has_probability() ? num(r.probability()) : "-",
               num(r.score()), num(r.distance(), 4),
               r.has_rms_force_n() ? num(r.rms_force_n(), 4) : "-"});
  }
  table.print(out);
}

void print_template(std::ostream& out, const v1::StiffnessTemplate& t) {
  out << "template: " << t.label() << "  source " << t.source() << "  created "
      << time_text(t.create_time()) << '\n';
  Table table({"deformation_mm", "force_n"});
  for (const auto& p : t.points()) table.add({num(p.deformation_mm(), 2), num(p.force_n(), 3)});
  table.print(out);
}

}  // namespace spg::ctl
