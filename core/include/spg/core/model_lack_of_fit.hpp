#pragma once
// The SPA model's errors that its per-line prediction interval does not see
// (docs/sensing.md, "Uncertainty"): the lines' scatter about a smooth pressure dependence and
// their extrapolation beyond the deflections each line was calibrated on.
#include "spg/core/spa_model.hpp"

namespace spg {

/// 1-sigma by which the calibrated lines, evaluated at this deflection, scatter about a smooth
/// dependence on pressure beyond what their own bands explain (a per-pressure systematic of the
/// calibration: the run at that pressure, not the points inside it). Difference-based estimator
/// (pseudo-residuals of consecutive pressure triples, Gasser, Sroka and Jennen-Steinmetz 1986),
/// over the lines whose calibrated span reaches the deflection; 0 with fewer than 3 such lines.
double between_pressure_sigma_n(const SpaModel& model, double deflection_mm);

/// 1-sigma of the lines' extrapolation beyond their calibrated span L (taken as twice the line's
/// mean deflection: the points cover 0..L evenly): if the scatter s about a line were all
/// curvature, a quadratic c x^2 with c = 6 sqrt(5) s / L^2, whose deviation from the line grows
/// by c (L e + e^2) at e = d - L beyond the span. 0 inside the span; interpolated over pressure
/// like the lines.
double extrapolation_sigma_n(const SpaModel& model, double deflection_mm, double pressure_kpa);

}  // namespace spg
