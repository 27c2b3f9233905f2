// Fitting an SPA model (spg::fit_spa_model) from the simulated rig reproduces the model the mock
// was built from, within the fit's confidence bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>

#include "procedure_shim.hpp"
#include "spg/drivers/mock.hpp"

using namespace spg;
using namespace spg::drivers;

TEST(RigFit, ReproducesTheMockModelWithinItsBounds) {
  MockConfig c;
  c.time_scale = 200.0;
  c.clock = MockClockMode::kStepped;
  c.object = MockObject::kNone;
  c.seed = 11;
  // The fit's statistics are checked against a truth the lines can represent exactly: the
  // default surface truth has curvature the lines lack (lack of fit), which a confidence band of
  // the mean line does not cover (measured: 12 of 20 coefficients beyond 2 half widths).
  c.finger_truth = "lines";
  MockDriver d(c);
  ASSERT_TRUE(d.configure().ok);
  ASSERT_TRUE(d.activate().ok);
  RigCalibrationPlan plan;  // the study's grid: 10..100 kPa x 0..8 mm in 0.2 mm steps
  const std::vector<CalibrationPoint> points = run_rig_calibration(d, plan, [] { return false; });
  ASSERT_EQ(points.size(), 410u);
  const FitResult fit = fit_spa_model(points);
  const SpaModel& truth = d.model();
  ASSERT_EQ(fit.model.lines().size(), truth.lines().size());
  std::cout << std::fixed << std::setprecision(4)
            << "  P kPa | a true   a fit  +-ci95 | b true  b fit  +-ci95 | n  | |da|/ci |db|/ci\n";
  int within = 0, total = 0;
  for (size_t i = 0; i < truth.lines().size(); ++i) {
    const SpaLine& t = truth.lines()[i];
    const SpaLine& f = fit.model.lines()[i];
    ASSERT_DOUBLE_EQ(f.pressure_kpa, t.pressure_kpa);
    const double ra = std::abs(f.slope_n_per_mm - t.slope_n_per_mm) / f.slope_ci95_n_per_mm;
    const double rb = std::abs(f.intercept_n - t.intercept_n) / f.intercept_ci95_n;
    std::cout << "  " << std::setw(5) << t.pressure_kpa << " | " << t.slope_n_per_mm << " "
              << f.slope_n_per_mm << " " << f.slope_ci95_n_per_mm << " | " << t.intercept_n << " "
              << f.intercept_n << " " << f.intercept_ci95_n << " | " << f.points_used << " | " << ra
              << " " << rb << "\n";
    within += (ra <= 1.0) + (rb <= 1.0);
    total += 2;
    // Each coefficient inside twice its 95 % half width (a 4-sigma miss would be a real bias) ...
    EXPECT_LE(ra, 2.0) << t.pressure_kpa << " kPa slope";
    EXPECT_LE(rb, 2.0) << t.pressure_kpa << " kPa intercept";
  }
  // ... and, as 95 % intervals should, nearly all inside one half width (expected 19 of 20).
  std::cout << "  " << within << " of " << total << " coefficients inside their 95 % bounds, "
            << fit.rejected.size() << " points rejected (no contact / outliers)\n";
  EXPECT_GE(within, total - 3);
}
