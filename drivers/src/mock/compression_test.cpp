// A simulated compression test of the mock's objects: the templates that classification compares
// with come from measuring the mock, not from the table that defines it (docs/drivers.md).
#include <cmath>
#include <random>

#include "mock/physics.hpp"
#include "spg/drivers/mock.hpp"

namespace spg::drivers {

namespace {

mock::ObjectLaw law_of(const MockConfig& config) {
  if (config.object == MockObject::kNone) return {};
  return config.object == MockObject::kSpring
             ? mock::ObjectLaw::spring(config.spring_stiffness_n_per_mm)
             : mock::ObjectLaw::tube(config.object, config.tube_smoothing_mm);
}

}  // namespace

std::function<double(double)> mock_static_curve(const MockConfig& config) {
  return [law = law_of(config)](double deformation_mm) { return law.force_n(deformation_mm); };
}

StiffnessTemplate simulated_compression_test(const MockConfig& config,
                                             const CompressionTestPlan& plan) {
  const mock::ObjectLaw law = law_of(config);
  const mock::ObjectDynamics dyn{config.object_creep, config.object_creep_tau_s,
                                 config.object_hysteresis};
  static const char* kLabels[] = {"none", "thin", "slim", "medium", "thick", "spring"};
  StiffnessTemplate t;
  t.label = kLabels[static_cast<int>(config.object)];
  if (!law.present()) return t;
  std::mt19937_64 rng(plan.seed);
  std::normal_distribution<double> noise(0.0, config.load_cell_noise_n);
  mock::ObjectState state;
  double x = 0.0;
  const double dt = 0.01;
  for (int k = 1; k <= plan.steps; ++k) {
    const double target = plan.step_mm * k;
    // The stage moves at its speed to the next deformation, then holds before the reading.
    const double travel_s = (target - x) / plan.speed_mm_per_s;
    for (double s = 0.0; s < travel_s + plan.hold_s; s += dt) {
      x = std::min(target, x + plan.speed_mm_per_s * dt);
      mock::ObjectLaw::advance(state, x, dt, dyn);
    }
    double f = law.force_n(x, &state, dyn);
    if (config.load_cell_noise_n > 0.0) f += noise(rng);
    const double r = config.load_cell_resolution_n;
    if (r > 0.0) f = std::round(f / r) * r;
    t.points.push_back({target, std::max(0.0, f)});
  }
  return t;
}

std::vector<StiffnessTemplate> mock_tube_templates(const MockConfig& config) {
  std::vector<StiffnessTemplate> out;
  CompressionTestPlan plan;
  plan.seed = config.seed;
  for (MockObject tube :
       {MockObject::kThin, MockObject::kSlim, MockObject::kMedium, MockObject::kThick}) {
    MockConfig c = config;
    c.object = tube;
    out.push_back(simulated_compression_test(c, plan));
  }
  return out;
}

}  // namespace spg::drivers
