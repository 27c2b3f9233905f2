#pragma once
// Independent expectations for the integration tests:
// - the mock's ground truth: an in-test MockDriver built from the same driver parameters as the
//   daemon's, asked for its exact static equilibrium at a pressure (MockDriver::solve_side);
// - the study's data (spg/test/study.hpp): the tubes' compression curves, the published SPA fit.
#include <map>
#include <memory>
#include <string>

#include "spg/test/study.hpp"

namespace spg::drivers {
class MockDriver;
}

namespace spg::test {

/// Both sides of the mock at static equilibrium.
struct Equilibrium {
  double deflection_mm = 0.0;   ///< mean of the sides' tip deflections
  double deformation_mm = 0.0;  ///< mean of the sides' object deformations (0 without contact)
  double force_n = 0.0;         ///< mean of the sides' tip forces (= object force when touching)
  double left_deflection_mm = 0.0;
  double right_deflection_mm = 0.0;
  double left_force_n = 0.0;  ///< each side's tip force (unequal fingers: unequal forces)
  double right_force_n = 0.0;
  double left_deformation_mm = 0.0;
  double right_deformation_mm = 0.0;
  double stiffness_n_per_mm = 0.0;  ///< mean of the sides' static object stiffness
  bool touching = false;            ///< both sides touch the object
};

class MockTruth {
 public:
  /// `driver_params`: the daemon config's driver: keys (kind excluded).
  explicit MockTruth(const std::map<std::string, std::string>& driver_params);
  ~MockTruth();
  Equilibrium at(double pressure_kpa) const;
  double gap_mm() const;
  double object_width_mm() const;
  /// Tip force of the SPA model the mock's actuators follow (before per-side scale and offset).
  double model_force_n(double deflection_mm, double pressure_kpa) const;

 private:
  std::unique_ptr<drivers::MockDriver> mock_;
};

}  // namespace spg::test
