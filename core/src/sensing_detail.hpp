#pragma once
// Private to sensing: the method on checked, sorted samples, and the Monte Carlo intervals.
#include <vector>

#include "spg/core/sensing.hpp"

namespace spg::detail {

/// The method's rules on samples sorted by pressure (checked), with the given gaps. model_z:
/// per sample a standard normal draw of the model's prediction error (null: none).
StiffnessProfile sense_sorted(const std::vector<SweepSample>& samples, double left_gap_mm,
                              double right_gap_mm, const GripperModel& model,
                              const SensingOptions& options, const std::vector<double>* model_z);

/// Replaces the first-order intervals of every accepted step (force, deformation, stiffness)
/// by the spread of options.replicas Monte Carlo replicas (docs/sensing.md, "Uncertainty").
void monte_carlo_intervals(StiffnessProfile& profile, const std::vector<SweepSample>& samples,
                           const GripperModel& model, const SensingOptions& options);

}  // namespace spg::detail
