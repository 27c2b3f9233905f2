#pragma once
// Online estimate of a sensed profile from closed-loop grasp measurements (docs/planning.md,
// "Online estimate"): a Kalman filter whose state is the object's force-deformation curve at the
// profile's swept pressures. Pure computation: no I/O.
#include <vector>

#include "spg/core/sensing.hpp"
#include "spg/core/spa_model.hpp"

namespace spg {

struct ProfileEstimatorOptions {
  /// 1-sigma of a closed-loop deflection (the vision's, as sensing's default).
  double deflection_sigma_mm = 0.055;
  /// 1-sigma of the applied pressure against the commanded one.
  double pressure_sigma_kpa = 0.2;
  /// Share of each knot's prior variance that is common to all knots (the sweep's shared errors:
  /// rest tips, edges, scale, the object's creep; docs/sensing.md): an observation at one
  /// pressure also corrects the others by this correlation.
  double shared_fraction = 0.5;
  /// Prior 1-sigma of a knot without an interval (NaN half widths) or whose force noise the
  /// model cannot evaluate.
  double default_force_sigma_n = 0.02;
  double default_deformation_sigma_mm = 0.1;
};

/// One closed-loop measurement as the estimator took it.
struct EstimatorUpdate {
  bool used = false;  ///< false: no contact, or outside the profile's swept pressures
  double pressure_kpa = 0.0;
  double deformation_mm = 0.0;
  double force_n = 0.0;
  double force_innovation_n = 0.0;  ///< measured - predicted before the update
  double deformation_innovation_mm = 0.0;
};

/// State: the deformation and the force at each accepted step's pressure (two filters with the
/// same observation model). An observation at pressure P is the linear interpolation between the
/// two neighbouring knots (the rest point at 0 kPa is fixed at 0), with the measurement's own
/// noise: the deflection sigma for the deformation, the deflection through the model's slope and
/// the pressure through dF/dP for the force (the model's bias is common to the profile and the
/// measurement, so it is not part of the innovation's noise).
class ProfileEstimator {
 public:
  /// Throws FailedPrecondition ("PROFILE_UNUSABLE") without accepted steps or gap,
  /// InvalidArgument ("INVALID_OPTIONS").
  ProfileEstimator(StiffnessProfile profile, SpaModel model,
                   const ProfileEstimatorOptions& options = {});

  /// One closed-loop measurement: the tip deflection at the applied pressure. Throws
  /// InvalidArgument ("NON_FINITE") on NaN.
  EstimatorUpdate update(double pressure_kpa, double deflection_mm);
  int updates() const noexcept { return updates_; }

  /// The profile with the estimated knots: accepted steps' deformation, force, deflection
  /// (gap + deformation) and 95 % half widths from the posterior; the curve rebuilt from them
  /// (local stiffness recomputed, smoothed stiffness NaN: not re-estimated). Raw per-side and
  /// symmetric deflections stay as the sweep measured them.
  StiffnessProfile revised() const;

 private:
  struct Filter {
    std::vector<double> x;  ///< knot values
    std::vector<double> p;  ///< covariance, row-major n x n
    double update(const std::vector<double>& h, double z, double r);
  };
  std::vector<double> weights(double pressure_kpa) const;
  double force_noise_variance(double pressure_kpa, double deflection_mm,
                              double deflection_sigma_mm) const;

  StiffnessProfile profile_;
  SpaModel model_;
  ProfileEstimatorOptions options_;
  std::vector<std::size_t> step_index_;  ///< knot -> index in profile_.steps
  std::vector<double> pressures_;        ///< knots' pressures (increasing)
  Filter deformation_, force_;
  int updates_ = 0;
};

}  // namespace spg
