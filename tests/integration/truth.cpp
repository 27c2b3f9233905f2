#include "truth.hpp"

#include <stdexcept>

#include "spg/drivers/mock.hpp"

namespace spg::test {

MockTruth::MockTruth(const std::map<std::string, std::string>& driver_params) {
  drivers::DriverParams params;
  for (const auto& kv : driver_params) params.set(kv.first, kv.second);
  mock_ = std::make_unique<drivers::MockDriver>(drivers::MockConfig::from_params(params));
  // configure() loads the SPA model and the object; the equilibrium needs nothing more.
  const auto status = mock_->configure();
  if (!status.ok) throw std::runtime_error("mock truth: configure failed: " + status.detail);
}

MockTruth::~MockTruth() = default;

Equilibrium MockTruth::at(double pressure_kpa) const {
  const auto l = mock_->solve_side(true, pressure_kpa);
  const auto r = mock_->solve_side(false, pressure_kpa);
  Equilibrium e;
  e.left_deflection_mm = l.deflection_mm;
  e.right_deflection_mm = r.deflection_mm;
  e.deflection_mm = 0.5 * (l.deflection_mm + r.deflection_mm);
  e.deformation_mm = 0.5 * (l.deformation_mm + r.deformation_mm);
  e.force_n = 0.5 * (l.force_n + r.force_n);
  e.left_force_n = l.force_n;
  e.right_force_n = r.force_n;
  e.left_deformation_mm = l.deformation_mm;
  e.right_deformation_mm = r.deformation_mm;
  e.stiffness_n_per_mm = 0.5 * (l.stiffness_n_per_mm + r.stiffness_n_per_mm);
  e.touching = l.touching && r.touching;
  return e;
}

double MockTruth::gap_mm() const { return mock_->config().gap_mm; }
double MockTruth::object_width_mm() const { return mock_->config().object_width_mm; }
double MockTruth::model_force_n(double deflection_mm, double pressure_kpa) const {
  return mock_->model().force_n(deflection_mm, pressure_kpa);
}

}  // namespace spg::test
