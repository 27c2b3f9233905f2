#include <algorithm>
#include <cmath>

#include "mock/physics.hpp"

namespace spg::drivers::mock {

ObjectLaw ObjectLaw::tube(MockObject which, double smooth_mm) {
  ObjectLaw law;
  law.kind_ = which;
  const auto& d = tube_table_deformation_mm();
  const auto& f = tube_table_force_n(which);
  law.d_.push_back(0.0);
  law.f_.push_back(0.0);
  double running_max = 0.0;
  for (size_t i = 0; i < d.size(); ++i) {
    running_max = std::max(running_max, f[i]);  // the table wobbles by a few mN near its end
    law.d_.push_back(d[i]);
    law.f_.push_back(running_max);
  }
  if (smooth_mm > 0.0) law.curve_ = TubeCurve::smoothed(law.d_, law.f_, smooth_mm);
  return law;
}

ObjectLaw ObjectLaw::spring(double stiffness_n_per_mm) {
  ObjectLaw law;
  law.kind_ = MockObject::kSpring;
  law.stiffness_ = stiffness_n_per_mm;
  return law;
}

double ObjectLaw::force_n(double x) const {
  if (kind_ == MockObject::kNone || !(x > 0.0)) {
    return 0.0;
  }
  if (kind_ == MockObject::kSpring) {
    return stiffness_ * x;
  }
  if (!curve_.empty()) return curve_.force_n(x);
  const size_t n = d_.size();
  if (x >= d_.back()) {
    // Linear with the slope of the table's last 1 mm (10 intervals of 0.1 mm).
    const size_t k = n - 11;
    const double slope = (f_[n - 1] - f_[k]) / (d_[n - 1] - d_[k]);
    return f_.back() + slope * (x - d_.back());
  }
  const size_t i = static_cast<size_t>(std::upper_bound(d_.begin(), d_.end(), x) - d_.begin());
  const double t = (x - d_[i - 1]) / (d_[i] - d_[i - 1]);
  return f_[i - 1] + t * (f_[i] - f_[i - 1]);
}

double ObjectLaw::stiffness_n_per_mm(double x) const {
  if (!present()) return 0.0;
  if (!curve_.empty()) return curve_.slope_n_per_mm(std::max(0.0, x));
  const double h = 1e-3;
  const double lo = std::max(0.0, x - h);
  return (force_n(x + h) - force_n(lo)) / (x + h - lo);
}

double ObjectLaw::force_n(double x, const ObjectState* st, const ObjectDynamics& dyn) const {
  const double b = force_n(x);
  if (st == nullptr || !(x > 0.0)) return b;
  double h = b;
  if (x < st->peak_mm && dyn.hysteresis > 0.0)
    h = b * (1.0 - dyn.hysteresis * (1.0 - x / st->peak_mm));
  return std::max(0.0, h + dyn.creep * (b - force_n(st->lag_mm)));
}

void ObjectLaw::advance(ObjectState& st, double x, double dt, const ObjectDynamics& dyn) {
  if (!(x > 0.0)) {
    st.peak_mm = 0.0;
  } else {
    st.peak_mm = std::max(st.peak_mm, x);
  }
  const double target = std::max(x, 0.0);
  st.lag_mm = target + (st.lag_mm - target) * std::exp(-dt / dyn.creep_tau_s);
}

void SpaSide::line(double p, double& a, double& b) const {
  const auto& lines = model->lines();
  const SpaLine& lo = lines.front();
  const SpaLine& hi = lines.back();
  if (p <= lo.pressure_kpa) {
    a = lo.slope_n_per_mm;
    b = lo.pressure_kpa > 0.0 ? lo.intercept_n * p / lo.pressure_kpa : lo.intercept_n;
  } else if (p >= hi.pressure_kpa) {
    if (lines.size() < 2) {
      a = hi.slope_n_per_mm;
      b = hi.intercept_n;
      return;
    }
    const SpaLine& h2 = lines[lines.size() - 2];
    const double t = (p - h2.pressure_kpa) / (hi.pressure_kpa - h2.pressure_kpa);
    a = h2.slope_n_per_mm + t * (hi.slope_n_per_mm - h2.slope_n_per_mm);
    b = h2.intercept_n + t * (hi.intercept_n - h2.intercept_n);
  } else {
    const SpaLine l = model->line_at(p);
    a = l.slope_n_per_mm;
    b = l.intercept_n;
  }
}

double SpaSide::force_n(double d, double p) const {
  const double pmax = model->lines().back().pressure_kpa;
  const double share = pmax > 0.0 ? std::clamp(p / pmax, 0.0, 1.0) : 0.0;
  if (surface != nullptr) return scale * surface->force_n(d, p) + offset_n * share;
  double a = 0.0, b = 0.0;
  line(p, a, b);
  return scale * (a * d + b) + offset_n * share;
}

namespace {

/// Root of a decreasing function on [lo, hi] with h(lo) > 0 >= h(hi).
template <class H>
double bisect(H h, double lo, double hi) {
  for (int i = 0; i < 80 && hi - lo > 1e-10; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (h(mid) > 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

MockSideTruth solve_equilibrium(const SpaSide& spa, const ObjectLaw& object, const SideGeometry& g,
                                double p, double blocked_at_mm, const ObjectState* state,
                                const ObjectDynamics& dyn) {
  MockSideTruth t;
  t.gap_mm = g.gap_mm;
  const double lo = -g.max_opening_mm;
  const double hi = g.midline_mm;
  // Free deflection: F_S(d) = 0. The SPA force decreases with deflection (a < 0).
  const auto fs = [&](double d) { return spa.force_n(d, p); };
  double free_d;
  if (fs(lo) <= 0.0) {
    free_d = lo;
  } else if (fs(hi) >= 0.0) {
    free_d = hi;
  } else {
    free_d = bisect(fs, lo, hi);
  }
  if (std::isfinite(blocked_at_mm)) {
    // Rig: the load cell blocks the tip; the tip leaves it when it would not reach it.
    if (free_d > blocked_at_mm) {
      t.deflection_mm = blocked_at_mm;
      t.force_n = fs(blocked_at_mm);
      t.touching = true;
    } else {
      t.deflection_mm = free_d;
      t.force_n = 0.0;
    }
    return t;
  }
  if (!object.present() || free_d <= g.gap_mm) {
    t.deflection_mm = free_d;
    t.at_midline = free_d >= hi;
    t.force_n = t.at_midline ? fs(hi) : 0.0;  // at the midline the tips press on each other
    return t;
  }
  const auto h = [&](double d) { return fs(d) - object.force_n(d - g.gap_mm, state, dyn); };
  t.touching = true;
  if (h(hi) >= 0.0) {
    t.deflection_mm = hi;
    t.at_midline = true;
  } else {
    t.deflection_mm = bisect(h, g.gap_mm, hi);
  }
  t.deformation_mm = t.deflection_mm - g.gap_mm;
  t.force_n = object.force_n(t.deformation_mm, state, dyn);
  return t;
}

FreeObjectTruth solve_free_object(const SpaSide& left, const SpaSide& right,
                                  const ObjectLaw& object, const SideGeometry& g, double p,
                                  const ObjectState* left_state, const ObjectState* right_state,
                                  const ObjectDynamics& dyn) {
  const auto at = [&](double shift, bool is_left) {
    SideGeometry side = g;
    const double s = is_left ? shift : -shift;
    side.gap_mm += s;
    side.midline_mm += s;
    return solve_equilibrium(is_left ? left : right, object, side, p, kNaN,
                             is_left ? left_state : right_state, dyn);
  };
  FreeObjectTruth f{at(0.0, true), at(0.0, false), 0.0};
  // Moving the object toward the right tip opens the left gap (less left force) and closes the
  // right one (more right force): the imbalance F_left - F_right does not increase with the
  // shift. At 0 it is exactly 0 for symmetric sides, or when neither side touches (the object
  // stays where it was put).
  const double imbalance = f.left.force_n - f.right.force_n;
  if (!object.present() || imbalance == 0.0) return f;
  // Each gap stays above the fingers' largest opening, so a side can always back away.
  const double reach = g.gap_mm + g.max_opening_mm;
  double lo = imbalance > 0.0 ? 0.0 : -reach;
  double hi = imbalance > 0.0 ? reach : 0.0;
  for (int i = 0; i < 60 && hi - lo > 1e-9; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (at(mid, true).force_n - at(mid, false).force_n > 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  f.shift_mm = 0.5 * (lo + hi);
  f.left = at(f.shift_mm, true);
  f.right = at(f.shift_mm, false);
  return f;
}

}  // namespace spg::drivers::mock
