#pragma once
// Independent expectations for the integration tests:
// - the mock's ground truth: an in-test MockDriver built from the same driver parameters as the
//   daemon's, asked for its exact static equilibrium at a pressure (MockDriver::solve_side);
// - the study's data: the compression-test curves of the four tubes and the published SPA fit.
#include <map>
#include <memory>
#include <string>
#include <vector>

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
  bool touching = false;        ///< both sides touch the object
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

/// Piecewise-linear curve; at() is NaN outside [front, back].
struct Curve {
  std::vector<double> x;
  std::vector<double> y;
  double at(double xq) const;
};

/// The study's compression test of a tube ("thin", "slim", "medium", "thick"): force over
/// deformation, from tests/data/compression_tests.csv.
Curve compression_curve(const std::string& tube);

/// The study's published line fit (tests/data/spa_model_published_fit.csv): pressure -> {a, b}.
std::map<double, std::pair<double, double>> published_fit();

}  // namespace spg::test
