// The embedded default model must equal a fresh fit of the study's Table 4.
#include <gtest/gtest.h>

#include "spg/core/error.hpp"
#include "spg/core/spa_model.hpp"
#include "test_data.hpp"

namespace spg {

TEST(DefaultModel, EqualsAFreshFitOfTable4) {
  const SpaModel& d = default_srt_m3064_model();
  EXPECT_EQ(d.name(), "SRT M3064 (study Table 4)");
  const SpaModel fresh =
      fit_spa_model(parse_calibration_csv(test::read_data("spa_calibration_srt_m3064.csv"))).model;
  ASSERT_EQ(d.lines().size(), fresh.lines().size());
  for (std::size_t i = 0; i < d.lines().size(); ++i) {
    const SpaLine& a = d.lines()[i];
    const SpaLine& b = fresh.lines()[i];
    std::printf("%5g kPa: a=%.5f b=%.5f (n=%d)\n", a.pressure_kpa, a.slope_n_per_mm, a.intercept_n,
                a.points_used);
    EXPECT_EQ(a.pressure_kpa, b.pressure_kpa);
    EXPECT_NEAR(a.slope_n_per_mm, b.slope_n_per_mm, 1e-12);
    EXPECT_NEAR(a.intercept_n, b.intercept_n, 1e-12);
    EXPECT_NEAR(a.slope_ci95_n_per_mm, b.slope_ci95_n_per_mm, 1e-12);
    EXPECT_NEAR(a.intercept_ci95_n, b.intercept_ci95_n, 1e-12);
    EXPECT_NEAR(a.rmse_n, b.rmse_n, 1e-12);
    EXPECT_EQ(a.points_used, b.points_used);
    EXPECT_NEAR(a.mean_deflection_mm, b.mean_deflection_mm, 1e-12);
  }
  // Study facts, independent of the fit: range 10..100 kPa, about 2.196 N at 0 mm / 100 kPa.
  EXPECT_EQ(d.min_pressure_kpa(), 10.0);
  EXPECT_EQ(d.max_pressure_kpa(), 100.0);
  EXPECT_NEAR(d.force_n(0.0, 100.0), 2.196, 0.002);
  // Table 4 imposed deflections 0..8 mm: beyond 8 mm the lines are extrapolated.
  EXPECT_EQ(d.calibrated_deflection_mm(), 8.0);
  EXPECT_EQ(fresh.calibrated_deflection_mm(), d.calibrated_deflection_mm());
  EXPECT_FALSE(d.extrapolates(8.0));
  EXPECT_TRUE(d.extrapolates(8.01));
  // The range survives the text format; a model without it trusts 0..10 mm.
  EXPECT_EQ(SpaModel::from_text(d.to_text()).calibrated_deflection_mm(), 8.0);
  EXPECT_EQ(SpaModel(d.lines()).calibrated_deflection_mm(), SpaModel::kMaxDeflectionMm);
  // Beyond 10 mm the line is only evaluated on request, as an extrapolation.
  EXPECT_THROW(d.force_n(10.03, 100.0), OutOfRange);
  EXPECT_NEAR(d.extrapolated_force_n(10.03, 100.0), 2.1961 - 0.035112 * 10.03, 1e-4);
}

}  // namespace spg
