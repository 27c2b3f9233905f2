#include "truth.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "harness.hpp"
#include "spg/drivers/mock.hpp"

namespace spg::test {
namespace {

std::vector<std::vector<std::string>> read_csv(const std::string& name) {
  std::ifstream in(data_dir() / name);
  if (!in) throw std::runtime_error("cannot read test data " + name);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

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
  e.touching = l.touching && r.touching;
  return e;
}

double MockTruth::gap_mm() const { return mock_->config().gap_mm; }
double MockTruth::object_width_mm() const { return mock_->config().object_width_mm; }
double MockTruth::model_force_n(double deflection_mm, double pressure_kpa) const {
  return mock_->model().force_n(deflection_mm, pressure_kpa);
}

double Curve::at(double xq) const {
  if (x.empty() || !(xq >= x.front() && xq <= x.back())) return NAN;
  for (size_t i = 1; i < x.size(); ++i) {
    if (xq <= x[i]) {
      const double t = (xq - x[i - 1]) / (x[i] - x[i - 1]);
      return y[i - 1] + t * (y[i] - y[i - 1]);
    }
  }
  return y.back();
}

Curve compression_curve(const std::string& tube) {
  const auto rows = read_csv("compression_tests.csv");
  size_t column = 0;
  for (size_t i = 0; i < rows.at(0).size(); ++i) {
    if (rows[0][i] == tube + "_n") column = i;
  }
  if (column == 0) throw std::runtime_error("no compression column for " + tube);
  Curve c;
  // Contact point: no force at no deformation.
  c.x.push_back(0.0);
  c.y.push_back(0.0);
  for (size_t r = 1; r < rows.size(); ++r) {
    c.x.push_back(std::stod(rows[r].at(0)));
    c.y.push_back(std::stod(rows[r].at(column)));
  }
  return c;
}

std::map<double, std::pair<double, double>> published_fit() {
  std::map<double, std::pair<double, double>> fit;
  const auto rows = read_csv("spa_model_published_fit.csv");
  for (size_t r = 1; r < rows.size(); ++r) {
    fit[std::stod(rows[r].at(0))] = {std::stod(rows[r].at(1)), std::stod(rows[r].at(2))};
  }
  return fit;
}

}  // namespace spg::test
