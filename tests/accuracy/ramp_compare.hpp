#pragma once
// Step sweep against continuous ramp on the mock (docs/sensing.md, "Continuous-ramp sensing"):
// the same seeded tube sensed by either mode through the product's path (procedures -> vision ->
// sensing), its driver-clock duration, its point count and its stiffness error against the
// tube's true static stiffness.
#include <vector>

#include "mock_accuracy.hpp"
#include "spg/procedures/ramp.hpp"

namespace spg::accuracy {

struct ModeRun {
  StiffnessProfile profile;
  double duration_s = 0.0;     ///< driver (simulated) clock, rest frame to vent
  int points = 0;              ///< samples handed to sensing
  int accepted = 0;            ///< of them accepted by the method (in contact, in model)
  int frames = 0;              ///< frames captured after the rest frame
  double sense_wall_ms = 0.0;  ///< wall-clock time of sense_stiffness (for the bench only)
};

/// One seeded run of a tube: the study's step sweep (ramp == nullptr) or the ramp.
ModeRun sense_mode(const Tube& tube, unsigned seed, const procedures::RampPlan* ramp);

/// Deformation range both profiles cover with accepted points: [max of firsts, min of lasts].
struct Range {
  double lo_mm = 0.0, hi_mm = 0.0;
};
Range common_range(const StiffnessProfile& a, const StiffnessProfile& b);

/// Stiffness error of a profile over [lo, hi]: on a 0.05 mm grid of deformations, the profile's
/// smoothed stiffness (linear between its curve points, as the planner reads it) against the
/// tube's true static stiffness at the method's resolution (resolved_static_stiffness, +-1 mm).
struct StiffnessError {
  double rms_n_per_mm = 0.0;
  double rms_relative = 0.0;   ///< RMS of (sensed - true) / true
  double mean_relative = 0.0;  ///< mean of (sensed - true) / true (the bias)
  int n = 0;
};
StiffnessError stiffness_error(const Tube& tube, const StiffnessProfile& profile, Range range);

}  // namespace spg::accuracy
