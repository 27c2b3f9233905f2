#pragma once
// The mock's physics, free of clocks and devices: object force laws, the SPA line extended over
// pressure and deflection, and each side's static equilibrium.
#include <vector>

#include "mock/finger_surface.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/drivers/mock.hpp"

namespace spg::drivers::mock {

/// The object's memory at one contact: the deformation reached since contact was last lost
/// (loading/unloading hysteresis) and the lagging deformation of its creep (first order).
struct ObjectState {
  double peak_mm = 0.0;
  double lag_mm = 0.0;
};

/// Rate and history effects of the object (docs/drivers.md, "Object truth").
struct ObjectDynamics {
  double creep = 0.0;        ///< rho: extra force share of a sudden loading, relaxing away
  double creep_tau_s = 2.0;  ///< relaxation time constant
  double hysteresis = 0.0;   ///< eta: unloading force share lost at zero deformation
};

/// A tube's static curve, smooth: the compression table (deformations d, forces f, from (0, 0)
/// and non-decreasing, as ObjectLaw::tube builds it) smoothed at each table deformation by a
/// tricube-weighted local quadratic over 2 * half_window_mm (shifted, not shrunk, near 0; the table
/// continued by its tail line beyond its end), then a monotone cubic Hermite (Fritsch-Carlson)
/// through those values and slopes: C1, non-decreasing, 0 at 0. Beyond the table: linear,
/// continuing the last knot's slope (the table's last 1 mm slope, unless the monotone limit lowered
/// it).
class TubeCurve {
 public:
  TubeCurve() = default;
  static TubeCurve smoothed(const std::vector<double>& d, const std::vector<double>& f,
                            double half_window_mm);
  double force_n(double deformation_mm) const;
  double slope_n_per_mm(double deformation_mm) const;
  bool empty() const noexcept { return x_.empty(); }

 private:
  std::vector<double> x_, f_, s_;  ///< knots, values, slopes
  double tail_slope_ = 0.0;
};

/// Force-deformation law of the object (per side: each tip deforms it by delta_O and feels F_O).
/// Static (backbone) law B: the compression curve. With history and creep:
///   H(x) = B(x) on loading (x >= peak), B(x) (1 - eta (1 - x / peak)) on unloading,
///   F(x)  = H(x) + rho (B(x) - B(lag)), d lag / dt = (x - lag) / tau.
/// Relaxed (lag = x) and freshly loaded it is B: a slow compression test measures the table.
class ObjectLaw {
 public:
  ObjectLaw() = default;  ///< no object
  /// A study tube: `smooth_mm` > 0 its table smoothed (TubeCurve, half window smooth_mm), 0 the
  /// table interpolated linearly (with a running maximum).
  static ObjectLaw tube(MockObject which, double smooth_mm);
  static ObjectLaw spring(double stiffness_n_per_mm);
  bool present() const noexcept { return kind_ != MockObject::kNone; }
  /// Backbone B(delta_O) >= 0, non-decreasing, 0 at 0. Beyond the table: linear with the last
  /// 1 mm slope.
  double force_n(double deformation_mm) const;
  /// dB/d delta_O: the object's static stiffness (the truth sensing estimates).
  double stiffness_n_per_mm(double deformation_mm) const;
  /// F with history (state) and creep; state null: the static backbone.
  double force_n(double deformation_mm, const ObjectState* state,
                 const ObjectDynamics& dynamics) const;
  /// Advances the state by dt at deformation x (contact lost at x <= 0 resets the peak).
  static void advance(ObjectState& state, double deformation_mm, double dt_s,
                      const ObjectDynamics& dynamics);

 private:
  MockObject kind_ = MockObject::kNone;
  double stiffness_ = 0.0;
  std::vector<double> d_, f_;  ///< tube table with (0, 0) prepended, running maximum applied
  TubeCurve curve_;            ///< the smoothed tube (empty: the table, linearly)
};

/// The study's compression tests (drivers/src/mock/tubes.cpp): deformation 0.1..6 mm (0.1 steps)
/// and force of the given tube, as published (no running maximum).
const std::vector<double>& tube_table_deformation_mm();
const std::vector<double>& tube_table_force_n(MockObject which);

/// One SPA: F = scale * F0(d, P) + offset * clamp(P / P_max_model, 0, 1), F0 the finger surface
/// when one is set (finger_truth = surface), else the model's lines a(P) d + b(P).
struct SpaSide {
  const SpaModel* model = nullptr;
  const FingerSurface* surface = nullptr;
  double scale = 1.0;
  double offset_n = 0.0;
  /// The line at P: inside the calibrated range the model's; below its lowest pressure the lowest
  /// line with b scaled by P / P_min (0 kPa: F = a d, rest at d = 0); above the highest the last
  /// two lines extrapolated.
  void line(double pressure_kpa, double& a, double& b) const;
  double force_n(double deflection_mm, double pressure_kpa) const;
};

struct SideGeometry {
  double gap_mm = 0.0;
  double midline_mm = 0.0;       ///< largest deflection: half the rest tip distance
  double max_opening_mm = 10.0;  ///< largest negative deflection (vacuum)
};

/// Static equilibrium of one tip (fills deflection, force, deformation, touching, at_midline).
/// blocked_at_mm: a rig stage blocks the tip there (NaN: no stage; the object is then ignored).
/// state: the object's history (null: its static backbone).
MockSideTruth solve_equilibrium(const SpaSide& spa, const ObjectLaw& object,
                                const SideGeometry& geometry, double pressure_kpa,
                                double blocked_at_mm, const ObjectState* state = nullptr,
                                const ObjectDynamics& dynamics = {});

/// Both tips on a free object (issue 11, section 1): nothing holds the object along the squeeze
/// axis, so it slides by shift_mm (toward the right tip: positive) until the two contact forces
/// balance. The left tip's gap and midline grow by the shift, the right's shrink by it; each side
/// is then solve_equilibrium() with its gap, and |F_left - F_right| vanishes (to the bisection's
/// resolution) whenever either side touches. Symmetric sides balance at shift 0, bit for bit the
/// fixed object's solution. No rig stage: with a stage the object is not held by two fingers.
struct FreeObjectTruth {
  MockSideTruth left, right;
  double shift_mm = 0.0;
};
FreeObjectTruth solve_free_object(const SpaSide& left, const SpaSide& right,
                                  const ObjectLaw& object, const SideGeometry& geometry,
                                  double pressure_kpa, const ObjectState* left_state = nullptr,
                                  const ObjectState* right_state = nullptr,
                                  const ObjectDynamics& dynamics = {});

}  // namespace spg::drivers::mock
