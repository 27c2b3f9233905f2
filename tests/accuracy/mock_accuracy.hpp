#pragma once
// Honest accuracy on the mock (issue 11): seeded sweeps of the study's tubes through the product's
// path (procedures sweep -> vision -> sensing, closed-loop grasp), each step compared with the
// mock's truth at the moment of its capture. Used by the accuracy test and the bench.
#include <string>
#include <vector>

#include "spg/core/classify.hpp"
#include "spg/core/sensing.hpp"
#include "spg/drivers/mock.hpp"

namespace spg::accuracy {

struct Tube {
  std::string name;
  drivers::MockObject object;
  double width_mm, gap_mm;  ///< the study's sample (samples.csv)
};
/// The four tubes with the study's widths and gaps.
std::vector<Tube> study_tubes();

/// The mock as the accuracy runs use it: defaults (surface truth, creep, 0.3 px, perturbed
/// calibration) with the tube, the seed and a stepped clock.
drivers::MockConfig mock_config(const Tube& tube, unsigned seed);

/// One accepted step: sensed value, its 95 % interval and the truth.
struct StepError {
  double pressure_kpa = 0.0;
  double deflection_mm = 0.0, deflection_true_mm = 0.0;
  double force_n = 0.0, force_true_n = 0.0, force_ci95_n = kNaN;
  double deformation_mm = 0.0, deformation_true_mm = 0.0, deformation_ci95_mm = kNaN;
  double stiffness_n_per_mm = 0.0, stiffness_true_n_per_mm = 0.0, stiffness_ci95 = kNaN;
  /// The static stiffness at the method's resolution: the slope at the true deformation of a
  /// least-squares quadratic over +-1 mm (the sensing window) of the tube's static curve sampled
  /// every 0.01 mm (resolved_static_stiffness).
  double stiffness_resolved_true_n_per_mm = 0.0;
};

/// Slope at x of the least-squares quadratic through the tube's static curve (the mock's
/// backbone, drivers::mock_static_curve) sampled every 0.01 mm over [max(0, x - h), x + h].
double resolved_static_stiffness(const Tube& tube, double x_mm, double half_width_mm = 1.0);

struct SweepRun {
  StiffnessProfile profile;
  std::vector<StepError> steps;
  double gap_mm = 0.0, gap_true_mm = 0.0;  ///< mean of the sides
};

/// One seeded sweep of a tube and its sensing with the default model. With a jitter, each step's
/// pressure (not the rest's) moves by a seeded uniform draw within +- that many kPa, so that the
/// steps of many sweeps meet the fingers at many (deflection, pressure) points, not the same ten.
SweepRun sense_once(const Tube& tube, unsigned seed, double pressure_jitter_kpa = 0.0);

/// A closed-loop grasp after a sweep: target and the truth it reached.
struct GraspRun {
  bool force_target = true;
  double target = 0.0;
  double reached_true = 0.0;  ///< the mock's truth at the end (mean of sides)
  int iterations = 0;
  bool converged = false;
};
/// Senses, then grasps in closed loop to `fraction` of the profile's reach (force or deformation).
GraspRun grasp_once(const Tube& tube, unsigned seed, bool force_target, double fraction);

/// Templates measured from the mock's four tubes by its simulated compression test (not copied
/// from the table that defines them).
std::vector<StiffnessTemplate> mock_templates();

/// Median and 95th percentile of |values|.
struct Spread {
  double median = kNaN, p95 = kNaN;
  std::size_t n = 0;
};
Spread spread_of(std::vector<double> values);

}  // namespace spg::accuracy
