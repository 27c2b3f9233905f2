// Stiffness sensing through pincer grasping (docs/method.md, Stiffness sensing procedure;
// docs/sensing.md).
#include "spg/core/sensing.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>

#include "sensing_detail.hpp"
#include "spg/core/error.hpp"
#include "spg/core/model_lack_of_fit.hpp"
#include "text_util.hpp"

namespace spg {
namespace {

constexpr double kZ95 = 1.959963984540054;  // two-sided 95 % normal quantile

std::string num(double v) { return detail::format_brief(v); }

struct SideForce {
  double force_n = kNaN;
  double model_sigma_n = kNaN;   // the model's prediction error (1-sigma), lack of fit included
  double ci95_n = kNaN;          // first order: prediction interval and a * deflection sigma
  double slope_n_per_mm = kNaN;  // model slope a at this pressure
};

/// Force and its first-order 95 % half width at a deflection: the model's prediction interval
/// and the deflection sigma through the slope (dF = a d_delta), in quadrature.
SideForce side_force(const SpaModel& m, double deflection_mm, double pressure_kpa, double sigma_mm,
                     double pressure_sigma_kpa) {
  SideForce s;
  s.force_n = m.force_n(deflection_mm, pressure_kpa);
  s.slope_n_per_mm = m.line_at(pressure_kpa).slope_n_per_mm;
  double pi = m.force_pi95_n(deflection_mm, pressure_kpa);
  s.model_sigma_n = pi / kZ95;
  // What the line's own interval does not see: the calibration's per-pressure systematic (the
  // lines' scatter about a smooth pressure dependence) and the extrapolation beyond the line's
  // calibrated deflections (docs/sensing.md, "Uncertainty").
  const double between = between_pressure_sigma_n(m, deflection_mm);
  const double beyond = extrapolation_sigma_n(m, deflection_mm, pressure_kpa);
  s.model_sigma_n =
      std::sqrt(s.model_sigma_n * s.model_sigma_n + between * between + beyond * beyond);
  // The applied pressure is known to pressure_sigma: dF/dP times it, in the same sigma.
  const double lo = std::max(m.min_pressure_kpa(), pressure_kpa - 1.0);
  const double hi = std::min(m.max_pressure_kpa(), pressure_kpa + 1.0);
  if (hi > lo && pressure_sigma_kpa > 0.0) {
    const double dfdp = (m.force_n(deflection_mm, hi) - m.force_n(deflection_mm, lo)) / (hi - lo);
    s.model_sigma_n = std::hypot(s.model_sigma_n, dfdp * pressure_sigma_kpa);
  }
  pi = kZ95 * s.model_sigma_n;
  const double from_sigma = kZ95 * s.slope_n_per_mm * sigma_mm;
  s.ci95_n = std::sqrt(pi * pi + from_sigma * from_sigma);
  return s;
}

/// Slope at x0 of a least-squares quadratic (linear with 2 points) through pts, and its 1-sigma
/// from per-point force sigmas (linear propagation of the fit weights).
std::pair<double, double> local_slope(const std::vector<std::pair<double, double>>& pts,
                                      const std::vector<double>& sigma, double x0) {
  const Eigen::Index n = static_cast<Eigen::Index>(pts.size());
  const Eigen::Index cols = n >= 3 ? 3 : 2;
  Eigen::MatrixXd x(n, cols);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double dx = pts[static_cast<std::size_t>(i)].first - x0;
    x(i, 0) = 1.0;
    x(i, 1) = dx;
    if (cols == 3) {
      x(i, 2) = dx * dx;
    }
  }
  // Weights of the slope coefficient: row 1 of the pseudo-inverse (via QR).
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  const Eigen::MatrixXd pinv = qr.solve(Eigen::MatrixXd::Identity(n, n));
  double k = 0.0, var = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = pinv(1, i);
    k += w * pts[static_cast<std::size_t>(i)].second;
    var += w * w * sigma[static_cast<std::size_t>(i)] * sigma[static_cast<std::size_t>(i)];
  }
  return {k, std::sqrt(var)};
}

void check_options(const SensingOptions& o) {
  const VisionSigmas& v = o.vision;
  if (!(o.default_deflection_sigma_mm >= 0.0) || !std::isfinite(o.default_deflection_sigma_mm) ||
      !(o.smoothing_half_width_mm > 0.0) || !std::isfinite(o.smoothing_half_width_mm) ||
      !(v.rest_mm >= 0.0) || !(v.edge_mm >= 0.0) || !(v.scale >= 0.0) ||
      !std::isfinite(v.rest_mm) || !std::isfinite(v.edge_mm) || !(v.scale < 0.5) ||
      !(v.pressure_kpa >= 0.0) || !std::isfinite(v.pressure_kpa) || !(o.relaxation_share >= 0.0) ||
      !(o.relaxation_share < 1.0) || o.replicas < 0 || o.replicas > 100000) {
    throw InvalidArgument("INVALID_OPTIONS",
                          "sensing options need a finite sigma >= 0 and a half width > 0");
  }
}

/// The gaps and the sweep's samples, checked; the samples sorted by pressure.
std::vector<SweepSample> checked_samples(const SensingInput& input, bool per_side) {
  for (double g : {input.left_gap_mm, input.right_gap_mm}) {
    if (std::isfinite(g) && g < 0.0) {
      throw InvalidArgument("NEGATIVE_GAP", "gap " + num(g) + " mm is negative");
    }
    if (std::isinf(g)) {
      throw InvalidArgument("NON_FINITE", "gap must be finite");
    }
  }
  const bool lg = std::isfinite(input.left_gap_mm), rg = std::isfinite(input.right_gap_mm);
  if (per_side ? !(lg && rg) : !(lg || rg)) {
    throw InvalidArgument(
        "GAP_MISSING", per_side ? "per-side sensing needs both gaps" : "sensing needs the gap G");
  }
  std::vector<SweepSample> samples = input.samples;
  for (const auto& s : samples) {
    if (!std::isfinite(s.pressure_kpa)) {
      throw InvalidArgument("NON_FINITE", "a sweep sample has a non-finite pressure");
    }
    if (s.pressure_kpa < 0.0) {
      throw InvalidArgument("NEGATIVE_PRESSURE",
                            "sweep pressure " + num(s.pressure_kpa) + " kPa is negative");
    }
    if (std::isfinite(s.deflection_sigma_mm) ? s.deflection_sigma_mm < 0.0
                                             : std::isinf(s.deflection_sigma_mm)) {
      throw InvalidArgument("INVALID_SIGMA", "deflection sigma must be finite and >= 0");
    }
  }
  std::stable_sort(samples.begin(), samples.end(), [](const SweepSample& a, const SweepSample& b) {
    return a.pressure_kpa < b.pressure_kpa;
  });
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (samples[i].pressure_kpa == samples[i - 1].pressure_kpa) {
      throw InvalidArgument("DUPLICATE_PRESSURE",
                            "two sweep samples at " + num(samples[i].pressure_kpa) + " kPa");
    }
  }
  return samples;
}

/// A point of the force-deformation curve with what its uncertainty needs.
struct Node {
  CurvePoint p;
  double force_sigma = 0.0, slope = 0.0, defl_sigma = 0.0;
  std::size_t step = SIZE_MAX;  ///< index in the profile's steps; SIZE_MAX: the contact point
};

/// Everything one step needs from the sweep and the models.
struct StepRules {
  const SpaModel& left;
  const SpaModel& right;
  bool per_side;
  double left_gap_mm, right_gap_mm, gap_mm;
  double default_sigma_mm;
  double edge_sigma_mm;
  double pressure_sigma_kpa;
};

/// One sweep sample through the method's rules: an accepted step (and its curve node), or a
/// rejected step with its reason.
ProfileStep sense_step(const SweepSample& s, const StepRules& r, std::optional<Node>& node,
                       double model_z = 0.0) {
  ProfileStep st;
  st.pressure_kpa = s.pressure_kpa;
  st.symmetric_deflection_mm = s.symmetric_deflection_mm;
  st.left_deflection_mm = s.left_deflection_mm;
  st.right_deflection_mm = s.right_deflection_mm;
  const double sigma =
      std::isfinite(s.deflection_sigma_mm) ? s.deflection_sigma_mm : r.default_sigma_mm;
  const bool have_sides =
      std::isfinite(s.left_deflection_mm) && std::isfinite(s.right_deflection_mm);
  const auto reject = [&](const std::string& why) {
    st.reason = why;
    return st;
  };
  if (!s.valid) {
    return reject(s.reason.empty() ? "INVALID_FRAME" : s.reason);
  }
  double dl = kNaN, dr = kNaN;
  if (r.per_side) {
    if (!have_sides) {
      return reject("NO_DEFLECTION");
    }
    dl = s.left_deflection_mm;
    dr = s.right_deflection_mm;
    st.deflection_mm = 0.5 * (dl + dr);
  } else {
    st.deflection_mm =
        std::isfinite(s.symmetric_deflection_mm)
            ? s.symmetric_deflection_mm
            : (have_sides ? 0.5 * (s.left_deflection_mm + s.right_deflection_mm) : kNaN);
    if (!std::isfinite(st.deflection_mm)) {
      return reject("NO_DEFLECTION");
    }
    dl = dr = st.deflection_mm;
  }
  // The method's rules: no contact at or below the gap, no model beyond 10 mm. Per side the
  // object is free between the fingers: unequal ones push it toward the weaker, whose tip then
  // touches while still inside its own rest gap, so contact is judged on the two together (the
  // mean deformation). Symmetric, this is exactly delta_S <= G.
  const double gl = r.per_side ? r.left_gap_mm : r.gap_mm;
  const double gr = r.per_side ? r.right_gap_mm : r.gap_mm;
  if ((dl - gl) + (dr - gr) <= 0.0) {
    return reject("NO_CONTACT");
  }
  // A side below 0 mm is bent back past its rest (the free object pushed the weaker finger open):
  // the model, calibrated on 0..10 mm, does not say its force either.
  if (dl < 0.0 || dr < 0.0 || dl > SpaModel::kMaxDeflectionMm || dr > SpaModel::kMaxDeflectionMm) {
    return reject("OUT_OF_MODEL");
  }
  if (s.pressure_kpa < std::max(r.left.min_pressure_kpa(), r.right.min_pressure_kpa()) ||
      s.pressure_kpa > std::min(r.left.max_pressure_kpa(), r.right.max_pressure_kpa())) {
    return reject("PRESSURE_OUT_OF_MODEL");
  }
  const SideForce fl = side_force(r.left, dl, s.pressure_kpa, sigma, r.pressure_sigma_kpa);
  const SideForce fr = side_force(r.right, dr, s.pressure_kpa, sigma, r.pressure_sigma_kpa);
  // Beyond the free deflection the model says the tip cannot push.
  if (fl.force_n <= 0.0 || fr.force_n <= 0.0) {
    return reject("NO_FORCE");
  }
  st.deformation_mm = 0.5 * ((dl - gl) + (dr - gr));
  // model_z: a Monte Carlo replica's draw of the model's prediction error (shared by the sides).
  st.force_n =
      0.5 * (fl.force_n + fr.force_n) + model_z * 0.5 * (fl.model_sigma_n + fr.model_sigma_n);
  // First order (replaced by the Monte Carlo unless options.replicas is 0). The two sides share
  // the calibration: their errors are treated as fully correlated (mean of the half widths).
  st.force_ci95_n = 0.5 * (fl.ci95_n + fr.ci95_n);
  st.deformation_ci95_mm = kZ95 * std::sqrt(sigma * sigma + r.edge_sigma_mm * r.edge_sigma_mm);
  if (r.per_side || have_sides) {
    const auto in_model = [](double d) { return d >= 0 && d <= 10; };
    const double l2 = r.per_side ? fl.force_n
                                 : (in_model(s.left_deflection_mm)
                                        ? r.left.force_n(s.left_deflection_mm, s.pressure_kpa)
                                        : kNaN);
    const double r2 = r.per_side ? fr.force_n
                                 : (in_model(s.right_deflection_mm)
                                        ? r.right.force_n(s.right_deflection_mm, s.pressure_kpa)
                                        : kNaN);
    st.left_force_n = l2;
    st.right_force_n = r2;
    if (std::isfinite(l2) && std::isfinite(r2)) {
      st.force_mismatch_n = std::fabs(l2 - r2);
    }
  }
  st.accepted = true;
  Node n;
  n.p.pressure_kpa = st.pressure_kpa;
  n.p.deformation_mm = st.deformation_mm;
  n.p.force_n = st.force_n;
  n.force_sigma = 0.5 * (fl.model_sigma_n + fr.model_sigma_n);  // the model's share only
  n.slope = 0.5 * (fl.slope_n_per_mm + fr.slope_n_per_mm);
  n.defl_sigma = sigma;
  node = n;
  return st;
}

/// Local stiffness: backward difference to the nearest point of smaller deformation (the
/// contact point takes the first segment's slope). Nodes are sorted by deformation, node 0 is the
/// contact point at 0.
std::vector<double> local_stiffness(const std::vector<Node>& nodes) {
  std::vector<double> k_local(nodes.size(), kNaN);
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    std::size_t m = i - 1;
    while (nodes[m].p.deformation_mm >= nodes[i].p.deformation_mm) {
      --m;  // node 0 is at 0 < d
    }
    k_local[i] = (nodes[i].p.force_n - nodes[m].p.force_n) /
                 (nodes[i].p.deformation_mm - nodes[m].p.deformation_mm);
  }
  k_local[0] = k_local[1];
  return k_local;
}

/// Smoothed stiffness: local quadratic LS fit in a window of +-h (at least the 3 nearest
/// points). Effective force sigma per point: the model's prediction error and the deflection
/// sigma moving the point along x and y together, i.e. (a - k) * sigma_delta (the a sigma term
/// counted once, here, not also in the force's sigma).
void smooth_stiffness(std::vector<Node>& nodes, const std::vector<double>& k_local,
                      double half_width_mm) {
  for (auto& node : nodes) {
    const double x0 = node.p.deformation_mm;
    std::vector<std::size_t> idx(nodes.size());
    for (std::size_t q = 0; q < idx.size(); ++q) {
      idx[q] = q;
    }
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
      return std::fabs(nodes[a].p.deformation_mm - x0) < std::fabs(nodes[b].p.deformation_mm - x0);
    });
    std::vector<std::pair<double, double>> pts;
    std::vector<double> sig;
    for (std::size_t q = 0; q < idx.size(); ++q) {
      const Node& n = nodes[idx[q]];
      if (q >= 3 && std::fabs(n.p.deformation_mm - x0) > half_width_mm) {
        break;
      }
      pts.emplace_back(n.p.deformation_mm, n.p.force_n);
      const double along = (n.slope - k_local[idx[q]]) * n.defl_sigma;
      sig.push_back(idx[q] == 0 ? 0.0 : std::sqrt(n.force_sigma * n.force_sigma + along * along));
    }
    const auto [k, ks] = local_slope(pts, sig, x0);
    node.p.stiffness_n_per_mm = k;
    node.p.stiffness_sigma_n_per_mm = ks;
  }
}

}  // namespace

namespace detail {

StiffnessProfile sense_sorted(const std::vector<SweepSample>& samples, double left_gap_mm,
                              double right_gap_mm, const GripperModel& model,
                              const SensingOptions& options, const std::vector<double>* model_z) {
  const bool per_side = options.source == DeflectionSource::kPerSide;
  StiffnessProfile prof;
  prof.source = options.source;
  prof.left_gap_mm = left_gap_mm;
  prof.right_gap_mm = right_gap_mm;
  prof.gap_mm = 0.5 * (prof.left_gap_mm + prof.right_gap_mm);
  const StepRules rules{model.left,
                        model.right.empty() ? model.left : model.right,
                        per_side,
                        prof.left_gap_mm,
                        prof.right_gap_mm,
                        prof.gap_mm,
                        options.default_deflection_sigma_mm,
                        options.vision.edge_mm,
                        options.vision.pressure_kpa};
  std::vector<Node> nodes(1);  // the contact point first
  for (const auto& s : samples) {
    std::optional<Node> node;
    const double z = model_z ? (*model_z)[prof.steps.size()] : 0.0;
    prof.steps.push_back(sense_step(s, rules, node, z));
    if (node) {
      node->step = prof.steps.size() - 1;
      nodes.push_back(*node);
    }
    const double mismatch = prof.steps.back().force_mismatch_n;
    if (std::isfinite(mismatch)) {
      prof.max_force_mismatch_n = std::isfinite(prof.max_force_mismatch_n)
                                      ? std::max(prof.max_force_mismatch_n, mismatch)
                                      : mismatch;
    }
  }
  if (nodes.size() == 1) {
    throw FailedPrecondition("NO_CONTACT", "no step of the sweep touched the object (all " +
                                               std::to_string(prof.steps.size()) +
                                               " steps rejected)");
  }
  // The curve: contact point plus accepted steps, sorted by deformation.
  std::stable_sort(nodes.begin() + 1, nodes.end(), [](const Node& a, const Node& b) {
    return a.p.deformation_mm < b.p.deformation_mm;
  });
  const std::vector<double> k_local = local_stiffness(nodes);
  smooth_stiffness(nodes, k_local, options.smoothing_half_width_mm);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    nodes[i].p.local_stiffness_n_per_mm = k_local[i];
    prof.curve.push_back(nodes[i].p);
    if (nodes[i].step != SIZE_MAX) {
      auto& st = prof.steps[nodes[i].step];
      st.stiffness_n_per_mm = k_local[i];
      st.smoothed_stiffness_n_per_mm = nodes[i].p.stiffness_n_per_mm;
      st.stiffness_sigma_n_per_mm = nodes[i].p.stiffness_sigma_n_per_mm;
    }
  }
  return prof;
}

}  // namespace detail

StiffnessProfile sense_stiffness(const SensingInput& input, const GripperModel& model,
                                 const SensingOptions& options) {
  check_options(options);
  if (input.samples.empty()) {
    throw InvalidArgument("EMPTY_SWEEP", "the sweep has no samples");
  }
  if (model.left.empty()) {
    throw FailedPrecondition("NO_MODEL", "no SPA model for the left side");
  }
  const bool per_side = options.source == DeflectionSource::kPerSide;
  const std::vector<SweepSample> samples = checked_samples(input, per_side);
  const bool lg = std::isfinite(input.left_gap_mm), rg = std::isfinite(input.right_gap_mm);
  const double left_gap = lg ? input.left_gap_mm : input.right_gap_mm;
  const double right_gap = rg ? input.right_gap_mm : input.left_gap_mm;
  StiffnessProfile prof =
      detail::sense_sorted(samples, left_gap, right_gap, model, options, nullptr);
  prof.object_width_mm = input.object_width_mm;
  detail::monte_carlo_intervals(prof, samples, model, options);
  return prof;
}

}  // namespace spg
