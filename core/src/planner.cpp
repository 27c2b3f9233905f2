// Grasp planning: monotone interpolation over pressure, inversion, closed-loop step
// (docs/method.md, Grasp planning; docs/planning.md).
#include "spg/core/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "spg/core/error.hpp"
#include "text_util.hpp"

namespace spg {
namespace {

std::string num(double v) { return detail::format_brief(v); }

/// Fritsch-Carlson tangents for non-decreasing data y over strictly increasing x.
std::vector<double> monotone_tangents(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> delta(n - 1), m(n);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    delta[i] = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  }
  m[0] = delta[0];
  m[n - 1] = delta[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    m[i] = (delta[i - 1] * delta[i] <= 0.0) ? 0.0 : 0.5 * (delta[i - 1] + delta[i]);
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (delta[i] == 0.0) {
      m[i] = m[i + 1] = 0.0;
      continue;
    }
    const double a = m[i] / delta[i];
    const double b = m[i + 1] / delta[i];
    const double r = a * a + b * b;
    if (r > 9.0) {
      const double t = 3.0 / std::sqrt(r);
      m[i] = t * a * delta[i];
      m[i + 1] = t * b * delta[i];
    }
  }
  return m;
}

double hermite(const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<double>& m, double xq) {
  std::size_t i = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), xq) - x.begin());
  i = std::clamp<std::size_t>(i, 1, x.size() - 1) - 1;
  const double h = x[i + 1] - x[i];
  const double t = (xq - x[i]) / h;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * y[i] + (t3 - 2 * t2 + t) * h * m[i] +
         (-2 * t3 + 3 * t2) * y[i + 1] + (t3 - t2) * h * m[i + 1];
}

/// Smallest x with interpolant(x) = target, for target within [y.front(), y.back()].
double invert(const std::vector<double>& x, const std::vector<double>& y,
              const std::vector<double>& m, double target) {
  if (target <= y.front()) {
    return x.front();
  }
  std::size_t i = 0;
  while (i + 1 < y.size() && y[i + 1] < target) {
    ++i;
  }
  if (i + 1 >= y.size()) {
    return x.back();
  }
  double lo = x[i], hi = x[i + 1];
  for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (hermite(x, y, m, mid) < target) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return hi;
}

void check_target(double v, const char* what) {
  if (!std::isfinite(v) || v < 0.0) {
    throw InvalidArgument("INVALID_TARGET",
                          std::string(what) + " target must be finite and >= 0, got " + num(v));
  }
}

}  // namespace

PlanLimits plan_limits(const SpaModel& model) {
  PlanLimits l;
  l.min_pressure_kpa = model.min_pressure_kpa();
  l.max_pressure_kpa = model.max_pressure_kpa();
  l.calibrated_deflection_mm = model.calibrated_deflection_mm();
  return l;
}

GraspPlanner::GraspPlanner(const StiffnessProfile& profile, const PlanLimits& limits)
    : limits_(limits), gap_mm_(profile.gap_mm) {
  if (!(limits.min_pressure_kpa >= 0.0) || !(limits.max_pressure_kpa > limits.min_pressure_kpa) ||
      !(limits.calibrated_deflection_mm > 0.0)) {
    throw InvalidArgument("INVALID_LIMITS",
                          "plan limits need 0 <= min < max pressure and a "
                          "positive calibrated deflection");
  }
  std::vector<GraspPrediction> pts;
  for (const auto& s : profile.steps) {
    if (!s.accepted) {
      continue;
    }
    if (!std::isfinite(s.pressure_kpa) || !std::isfinite(s.deformation_mm) ||
        !std::isfinite(s.force_n) || s.pressure_kpa < 0.0) {
      throw InvalidArgument("PROFILE_UNUSABLE", "an accepted profile step has non-finite values");
    }
    GraspPrediction q{s.pressure_kpa, s.deformation_mm, s.force_n};
    q.force_ci95_n = s.force_ci95_n;
    q.deformation_ci95_mm = s.deformation_ci95_mm;
    pts.push_back(q);
  }
  std::sort(pts.begin(), pts.end(), [](const GraspPrediction& a, const GraspPrediction& b) {
    return a.pressure_kpa < b.pressure_kpa;
  });
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (pts[i].pressure_kpa == pts[i - 1].pressure_kpa) {
      throw InvalidArgument("PROFILE_UNUSABLE",
                            "two accepted steps at " + num(pts[i].pressure_kpa) + " kPa");
    }
  }
  // The rest point: 0 kPa, no deformation, no force (unless a 0 kPa step was accepted).
  if (pts.empty() || pts.front().pressure_kpa > 0.0) {
    GraspPrediction rest{0.0, 0.0, 0.0};
    rest.force_ci95_n = rest.deformation_ci95_mm = 0.0;
    pts.insert(pts.begin(), rest);
  }
  if (pts.size() < 2) {
    throw FailedPrecondition("PROFILE_UNUSABLE",
                             "the profile needs at least one accepted step to plan a grasp");
  }
  double dmax = -std::numeric_limits<double>::infinity();
  double fmax = dmax;
  for (const auto& q : pts) {
    // Running maximum: deformation and force cannot fall as pressure rises.
    if (q.deformation_mm < dmax || q.force_n < fmax) {
      ++adjustments_;
    }
    dmax = std::max(dmax, std::max(q.deformation_mm, 0.0));
    fmax = std::max(fmax, std::max(q.force_n, 0.0));
    p_.push_back(q.pressure_kpa);
    fci_.push_back(q.force_ci95_n);
    dci_.push_back(q.deformation_ci95_mm);
    d_.push_back(dmax);
    f_.push_back(fmax);
  }
  md_ = monotone_tangents(p_, d_);
  mf_ = monotone_tangents(p_, f_);
}

double GraspPlanner::min_pressure_kpa() const { return p_.front(); }
double GraspPlanner::max_pressure_kpa() const { return p_.back(); }
double GraspPlanner::max_force_n() const { return f_.back(); }
double GraspPlanner::max_deformation_mm() const { return d_.back(); }
double GraspPlanner::plannable_min_pressure_kpa() const {
  return std::min(std::max(p_.front(), limits_.min_pressure_kpa), p_.back());
}
double GraspPlanner::plannable_max_pressure_kpa() const {
  return std::max(std::min(p_.back(), limits_.max_pressure_kpa), plannable_min_pressure_kpa());
}

std::vector<GraspPrediction> GraspPlanner::knots() const {
  std::vector<GraspPrediction> out;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    out.push_back({p_[i], d_[i], f_[i]});
  }
  return out;
}

GraspPrediction GraspPlanner::predict(double pressure_kpa) const {
  if (!std::isfinite(pressure_kpa)) {
    throw InvalidArgument("NON_FINITE", "pressure must be finite, got " + num(pressure_kpa));
  }
  if (pressure_kpa < p_.front() || pressure_kpa > p_.back()) {
    throw OutOfRange("PRESSURE_OUT_OF_RANGE",
                     "pressure " + num(pressure_kpa) + " kPa is outside the swept " +
                         num(p_.front()) + ".." + num(p_.back()) + " kPa",
                     p_.front(), p_.back());
  }
  GraspPrediction g;
  g.pressure_kpa = pressure_kpa;
  g.deformation_mm = hermite(p_, d_, md_, pressure_kpa);
  g.force_n = hermite(p_, f_, mf_, pressure_kpa);
  {
    std::size_t i =
        static_cast<std::size_t>(std::upper_bound(p_.begin(), p_.end(), pressure_kpa) - p_.begin());
    i = std::clamp<std::size_t>(i, 1, p_.size() - 1) - 1;
    const double t = (pressure_kpa - p_[i]) / (p_[i + 1] - p_[i]);
    g.force_ci95_n = fci_[i] + t * (fci_[i + 1] - fci_[i]);
    g.deformation_ci95_mm = dci_[i] + t * (dci_[i + 1] - dci_[i]);
  }
  if (std::isfinite(gap_mm_)) {
    g.deflection_mm = gap_mm_ + g.deformation_mm;
    g.extrapolated = g.deflection_mm > limits_.calibrated_deflection_mm;
  }
  return g;
}

GraspPrediction GraspPlanner::checked(double pressure_kpa, double target, const char* what,
                                      const char* unit) const {
  const double lo_p = plannable_min_pressure_kpa(), hi_p = plannable_max_pressure_kpa();
  if (pressure_kpa >= lo_p && pressure_kpa <= hi_p) {
    return predict(pressure_kpa);
  }
  // Outside the model's pressures the plan could not be executed: refuse it now, with the
  // targets that can be planned (docs/planning.md, "Model range").
  const bool force = std::string(unit) == "N";
  const GraspPrediction lo = predict(lo_p), hi = predict(hi_p);
  const double lo_v = force ? lo.force_n : lo.deformation_mm;
  const double hi_v = force ? hi.force_n : hi.deformation_mm;
  const bool below = pressure_kpa < lo_p;
  throw OutOfRange(below ? "TARGET_BELOW_MODEL_RANGE" : "TARGET_ABOVE_MODEL_RANGE",
                   std::string(what) + " " + num(target) + " " + unit + " needs " +
                       num(pressure_kpa) + " kPa, " + (below ? "below" : "above") +
                       " the SPA model's calibrated " + num(lo_p) + ".." + num(hi_p) +
                       " kPa; plannable " + num(lo_v) + ".." + num(hi_v) + " " + unit,
                   lo_v, hi_v);
}

GraspPrediction GraspPlanner::for_force(double force_n) const {
  check_target(force_n, "force");
  if (force_n > f_.back()) {
    throw OutOfRange("TARGET_UNREACHABLE",
                     "force " + num(force_n) + " N is beyond the profile's reachable " +
                         num(f_.front()) + ".." + num(f_.back()) + " N",
                     f_.front(), f_.back());
  }
  return checked(invert(p_, f_, mf_, force_n), force_n, "force", "N");
}

GraspPrediction GraspPlanner::for_deformation(double deformation_mm) const {
  check_target(deformation_mm, "deformation");
  if (deformation_mm > d_.back()) {
    throw OutOfRange("TARGET_UNREACHABLE",
                     "deformation " + num(deformation_mm) + " mm is beyond the profile's " +
                         "reachable " + num(d_.front()) + ".." + num(d_.back()) + " mm",
                     d_.front(), d_.back());
  }
  return checked(invert(p_, d_, md_, deformation_mm), deformation_mm, "deformation", "mm");
}

double GraspPlanner::inverse_force_kpa(double force_n) const {
  return invert(p_, f_, mf_, std::clamp(force_n, f_.front(), f_.back()));
}

double GraspPlanner::inverse_deformation_kpa(double deformation_mm) const {
  return invert(p_, d_, md_, std::clamp(deformation_mm, d_.front(), d_.back()));
}

ClosedLoopStep closed_loop_step(TargetKind kind, double target, double applied_pressure_kpa,
                                double measured_deflection_mm, double gap_mm, const SpaModel& model,
                                const GraspPlanner& planner, const ClosedLoopOptions& options) {
  if (!(options.max_step_kpa > 0.0) || !(options.tolerance_n > 0.0) ||
      !(options.tolerance_mm > 0.0) || !std::isfinite(options.max_step_kpa)) {
    throw InvalidArgument("INVALID_OPTIONS", "closed-loop options must be positive and finite");
  }
  const bool force = kind == TargetKind::kForce;
  check_target(target, force ? "force" : "deformation");
  if (!std::isfinite(applied_pressure_kpa) || applied_pressure_kpa < 0.0) {
    throw InvalidArgument("INVALID_PRESSURE", "applied pressure must be finite and >= 0");
  }
  if (!std::isfinite(measured_deflection_mm)) {
    throw InvalidArgument("NON_FINITE", "measured deflection must be finite");
  }
  if (!std::isfinite(gap_mm) || gap_mm < 0.0) {
    throw InvalidArgument("INVALID_GAP", "gap must be finite and >= 0");
  }
  // Refuse unreachable targets up front (same error as the open-loop plan).
  const GraspPrediction plan = force ? planner.for_force(target) : planner.for_deformation(target);
  ClosedLoopStep out;
  if (measured_deflection_mm > gap_mm) {
    // Beyond 10 mm the line is extrapolated rather than the loop aborted; the step says so.
    out.measured_force_n = model.extrapolated_force_n(measured_deflection_mm, applied_pressure_kpa);
    out.measured_deformation_mm = measured_deflection_mm - gap_mm;
  }
  out.extrapolated = model.extrapolates(measured_deflection_mm);
  const double measured = force ? out.measured_force_n : out.measured_deformation_mm;
  out.error = target - measured;
  out.converged = std::fabs(out.error) <= (force ? options.tolerance_n : options.tolerance_mm);
  if (out.converged) {
    out.next_pressure_kpa = applied_pressure_kpa;
    return out;
  }
  // 1) Model step: the measured point gives the object's chord stiffness from contact,
  //    k = F / delta_O. Assume the object keeps it: the target needs delta_O* and F* (one of them
  //    is the target, the other follows from k), and the SPA model names the pressure that
  //    delivers F* at deflection G + delta_O*. Exact in one step for a linear object.
  // 2) Fallback (no contact yet, or the model cannot answer): shift in pressure by the
  //    profile's inverse, p + (P(target) - P(measured)), P() clamped to the reachable range.
  double step = 0.0;
  bool have = false;
  if (out.measured_deformation_mm > 1e-9 && out.measured_force_n > 0.0) {
    const double k = out.measured_force_n / out.measured_deformation_mm;
    const double d_t = force ? target / k : target;
    const double f_t = force ? target : k * target;
    if (gap_mm + d_t <= SpaModel::kMaxDeflectionMm) {
      try {
        step = model.pressure_kpa(gap_mm + d_t, f_t) - applied_pressure_kpa;
        have = true;
      } catch (const OutOfRange&) {
        have = false;
      }
    }
  }
  if (!have) {
    const double p_meas =
        force ? planner.inverse_force_kpa(measured) : planner.inverse_deformation_kpa(measured);
    step = plan.pressure_kpa - p_meas;
  }
  if (step == 0.0) {
    // Measured beyond the profile's reach on the same side as the target: nudge by the sign.
    step = out.error > 0 ? options.max_step_kpa : -options.max_step_kpa;
  }
  step = std::clamp(step, -options.max_step_kpa, options.max_step_kpa);
  out.next_pressure_kpa =
      std::clamp(applied_pressure_kpa + step, planner.plannable_min_pressure_kpa(),
                 planner.plannable_max_pressure_kpa());
  return out;
}

}  // namespace spg
