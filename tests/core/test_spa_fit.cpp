// Fitting the study's Table 4 against its published Table 5, outliers, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "spg/core/error.hpp"
#include "spg/core/spa_model.hpp"
#include "test_data.hpp"

namespace spg {
namespace {

FitResult fit_table4() {
  return fit_spa_model(parse_calibration_csv(test::read_data("spa_calibration_srt_m3064.csv")));
}

template <typename E>
std::string reason_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.reason();
  }
  return "<no throw>";
}

}  // namespace

TEST(SpaFit, ReproducesPublishedCoefficientsWhereReproducible) {
  const FitResult r = fit_table4();
  const SpaModel pub = test::published_model();
  ASSERT_EQ(r.model.lines().size(), 10u);
  std::printf(" P kPa |   a fit  a pub |   b fit  b pub | a ci95  b ci95  rmse   n\n");
  for (std::size_t i = 0; i < pub.lines().size(); ++i) {
    const SpaLine& p = pub.lines()[i];
    const SpaLine& f = r.model.lines()[i];
    ASSERT_EQ(f.pressure_kpa, p.pressure_kpa);
    std::printf("%6g | %7.4f %6.3f | %7.4f %6.3f | %.4f  %.4f %.4f %2d\n", f.pressure_kpa,
                f.slope_n_per_mm, p.slope_n_per_mm, f.intercept_n, p.intercept_n,
                f.slope_ci95_n_per_mm, f.intercept_ci95_n, f.rmse_n, f.points_used);
    if (p.pressure_kpa == 50.0) {
      // Not reproducible: whatever subset of the 50 kPa column is fitted (all points, without the
      // 0.977 N outlier at 7.2 mm, truncated at 4/5/6/7 mm), the slope stays between -0.031 and
      // -0.0345, never the published -0.036. Without the outlier the intercept matches (1.1157).
      EXPECT_GT(std::fabs(f.slope_n_per_mm - p.slope_n_per_mm), 0.002);
      EXPECT_NEAR(f.intercept_n, p.intercept_n, 0.002);
      continue;
    }
    EXPECT_NEAR(f.slope_n_per_mm, p.slope_n_per_mm, 0.002) << p.pressure_kpa << " kPa";
    if (p.pressure_kpa == 60.0) {
      // Published typo: Table 5 prints 1.132, Table 4 gives 1.320 (digits transposed).
      EXPECT_NEAR(f.intercept_n, 1.32, 0.002);
      continue;
    }
    EXPECT_NEAR(f.intercept_n, p.intercept_n, 0.002) << p.pressure_kpa << " kPa";
  }
}

TEST(SpaFit, ReportsTheTypoAndTheOutlierAndTheNoContactTail) {
  const FitResult r = fit_table4();
  std::vector<RejectedPoint> outliers;
  int no_contact = 0;
  for (const auto& p : r.rejected) {
    if (p.reason == "OUTLIER") outliers.push_back(p);
    if (p.reason == "NO_CONTACT") {
      ++no_contact;
      EXPECT_EQ(p.point.pressure_kpa, 10.0);
      EXPECT_EQ(p.point.force_n, 0.0);
    }
  }
  for (const auto& o : outliers) {
    std::printf("OUTLIER %g mm %g kPa %g N: %s\n", o.point.deflection_mm, o.point.pressure_kpa,
                o.point.force_n, o.detail.c_str());
  }
  // The 10 kPa column reads 0 N from 6.4 mm to 8 mm: nine points out of the linear regime.
  EXPECT_EQ(no_contact, 9);
  ASSERT_EQ(outliers.size(), 2u);
  EXPECT_EQ(outliers[0].point.pressure_kpa, 10.0);
  EXPECT_EQ(outliers[0].point.deflection_mm, 4.8);
  EXPECT_EQ(outliers[0].point.force_n, 0.61);
  EXPECT_EQ(outliers[1].point.pressure_kpa, 50.0);
  EXPECT_EQ(outliers[1].point.deflection_mm, 7.2);
  EXPECT_EQ(outliers[1].point.force_n, 0.977);
  EXPECT_EQ(r.model.lines()[0].points_used, 31);  // 41 - 9 zeros - the typo
}

TEST(SpaFit, TailTreatmentIncludingZerosDoesNotReproduce10kPa) {
  // Keeping the zero-force tail in the fit (forcing the points in) gives a = -0.0346 N/mm at
  // 10 kPa (hand computation of the 40 points without the typo), far from the published -0.040:
  // the study excluded the zeros. Here: the same fit with the zeros replaced by tiny forces.
  auto pts = parse_calibration_csv(test::read_data("spa_calibration_srt_m3064.csv"));
  for (auto& p : pts) {
    if (p.force_n == 0.0) p.force_n = 1e-9;
  }
  FitOptions opt;
  opt.outlier_t = 1e9;  // outlier rule off; drop the typo by hand
  pts.erase(std::remove_if(pts.begin(), pts.end(),
                           [](const CalibrationPoint& p) {
                             return p.pressure_kpa == 10.0 && p.deflection_mm == 4.8;
                           }),
            pts.end());
  const SpaLine l = fit_spa_model(pts, opt).model.lines()[0];
  std::printf("10 kPa with zero tail: a=%.4f b=%.4f\n", l.slope_n_per_mm, l.intercept_n);
  EXPECT_NEAR(l.slope_n_per_mm, -0.0346, 0.0005);
  EXPECT_GT(std::fabs(l.slope_n_per_mm - (-0.040)), 0.002);
}

TEST(SpaFit, HandComputedLineAndBounds) {
  // y = 2 - 0.5 x with residuals +0.1, -0.1, -0.1, +0.1 at x = 0, 1, 2, 3:
  // the LS line is exactly y = 2 - 0.5 x; SSE = 0.04, s^2 = 0.02, Sxx = 5, xbar = 1.5,
  // ci_a = t(0.975, 2) * sqrt(0.02 / 5) = 4.3027 * 0.063246 = 0.27212,
  // ci_b = 4.3027 * sqrt(0.02 * (1/4 + 2.25/5)) = 4.3027 * 0.118322 = 0.50911.
  std::vector<CalibrationPoint> pts = {{0, 20, 2.1}, {1, 20, 1.4}, {2, 20, 0.9}, {3, 20, 0.6}};
  FitOptions opt;
  opt.outlier_t = 1e9;
  const SpaLine l = fit_spa_model(pts, opt).model.lines().at(0);
  EXPECT_NEAR(l.slope_n_per_mm, -0.5, 1e-12);
  EXPECT_NEAR(l.intercept_n, 2.0, 1e-12);
  EXPECT_NEAR(l.rmse_n, 0.1, 1e-12);
  EXPECT_NEAR(l.slope_ci95_n_per_mm, 0.27212, 1e-4);
  EXPECT_NEAR(l.intercept_ci95_n, 0.50911, 1e-4);
  EXPECT_EQ(l.points_used, 4);
  EXPECT_NEAR(l.mean_deflection_mm, 1.5, 1e-12);
}

TEST(SpaFit, UnsortedInputGivesIdenticalResult) {
  auto pts = parse_calibration_csv(test::read_data("spa_calibration_srt_m3064.csv"));
  const FitResult sorted = fit_spa_model(pts);
  std::mt19937 rng(42);
  std::shuffle(pts.begin(), pts.end(), rng);
  const FitResult shuffled = fit_spa_model(pts);
  EXPECT_EQ(sorted.model.to_text(), shuffled.model.to_text());
  ASSERT_EQ(sorted.rejected.size(), shuffled.rejected.size());
  for (std::size_t i = 0; i < sorted.rejected.size(); ++i) {
    EXPECT_EQ(sorted.rejected[i].point.force_n, shuffled.rejected[i].point.force_n);
    EXPECT_EQ(sorted.rejected[i].reason, shuffled.rejected[i].reason);
  }
}

// The outlier search on a large table (the fit screens the points before evaluating the
// studentized residual exactly, issue 15) rejects the same points, in the same order, as the
// definition evaluated independently: for every point, the line through all the others by
// closed-form sums, and the point's prediction error over its standard error.
TEST(SpaFit, LargeTableOutliersMatchLeaveOneOutDefinition) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> defl(0.0, 10.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<CalibrationPoint> pts;
  for (int i = 0; i < 3000; ++i) {
    const double d = defl(rng);
    // A clamped tail beyond 9 mm (the line would go negative) and 30 planted outliers of
    // growing size, some of them near the rule's threshold.
    double f = std::max(0.001, 0.45 - 0.05 * d + noise(rng));
    const int planted = i / 100;  // 0..29
    if (i % 100 == 17) f += 0.06 + 0.004 * planted;
    pts.push_back({d, 100.0, f});
  }
  const FitResult r = fit_spa_model(pts);
  // The definition, with the rule of FitOptions (outlier_t 4, at least 3 points left).
  std::vector<CalibrationPoint> left = pts;
  std::vector<CalibrationPoint> expected;
  while (left.size() > 3) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    for (const auto& p : left) {
      sx += p.deflection_mm, sy += p.force_n, sxx += p.deflection_mm * p.deflection_mm;
      sxy += p.deflection_mm * p.force_n, syy += p.force_n * p.force_n;
    }
    std::size_t worst = 0;
    double worst_t = 0.0;
    for (std::size_t i = 0; i < left.size(); ++i) {
      const double x = left[i].deflection_mm, y = left[i].force_n;
      const double n = static_cast<double>(left.size()) - 1.0;
      const double mx = (sx - x) / n, my = (sy - y) / n;
      const double cxx = (sxx - x * x) - n * mx * mx, cxy = (sxy - x * y) - n * mx * my;
      const double cyy = (syy - y * y) - n * my * my;
      const double a = cxy / cxx, b = my - a * mx;
      const double s2 = (cyy - a * cxy) / (n - 2.0);
      const double se = std::sqrt(s2 * (1.0 + 1.0 / n + (x - mx) * (x - mx) / cxx));
      const double t = std::fabs(y - (a * x + b)) / se;
      if (t > worst_t) {
        worst_t = t;
        worst = i;
      }
    }
    if (!(worst_t > 4.0)) break;
    expected.push_back(left[worst]);
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(worst));
  }
  std::vector<CalibrationPoint> got;
  for (const auto& p : r.rejected) {
    if (p.reason == "OUTLIER") got.push_back(p.point);
  }
  ASSERT_GE(expected.size(), 20u);  // most of the planted ones
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].deflection_mm, expected[i].deflection_mm) << i;
    EXPECT_EQ(got[i].force_n, expected[i].force_n) << i;
  }
  ASSERT_EQ(r.model.lines().size(), 1u);
  EXPECT_EQ(r.model.lines()[0].points_used, static_cast<int>(left.size()));
}

TEST(SpaFit, DuplicateRowsAreReportedAndUsedOnce) {
  std::vector<CalibrationPoint> pts = {
      {0, 20, 2.1}, {1, 20, 1.4}, {2, 20, 0.9}, {3, 20, 0.6}, {1, 20, 1.4}};
  FitOptions opt;
  opt.outlier_t = 1e9;
  const FitResult r = fit_spa_model(pts, opt);
  ASSERT_EQ(r.rejected.size(), 1u);
  EXPECT_EQ(r.rejected[0].reason, "DUPLICATE");
  EXPECT_EQ(r.model.lines()[0].points_used, 4);
  EXPECT_NEAR(r.model.lines()[0].slope_n_per_mm, -0.5, 1e-12);
}

TEST(SpaFit, BadInputHasStableReasons) {
  using V = std::vector<CalibrationPoint>;
  auto fit = [](const V& v) { return [v] { fit_spa_model(v); }; };
  EXPECT_EQ(reason_of<InvalidArgument>(fit({})), "EMPTY_TABLE");
  EXPECT_EQ(reason_of<InvalidArgument>(fit({{0, 10, NAN}, {1, 10, 1}, {2, 10, 1}})), "NON_FINITE");
  EXPECT_EQ(reason_of<InvalidArgument>(fit({{0, -10, 1}, {1, -10, 1}, {2, -10, 1}})),
            "NEGATIVE_PRESSURE");
  EXPECT_EQ(reason_of<InvalidArgument>(fit({{0, 10, 1}, {0, 20, 1}, {1, 20, 0.9}})),
            "TOO_FEW_POINTS");
  EXPECT_EQ(reason_of<InvalidArgument>(fit({{0, 10, -1}, {1, 10, 1}, {2, 10, 1}})),
            "NEGATIVE_FORCE");
  EXPECT_EQ(reason_of<InvalidArgument>(fit({{1, 10, 1}, {1, 10, 1.1}, {1, 10, 0.9}})),
            "TOO_FEW_POINTS");  // one deflection only: no line
  EXPECT_EQ(reason_of<InvalidArgument>(fit({{0, 10, 1}, {12, 10, 1}, {2, 10, 1}})),
            "DEFLECTION_OUT_OF_RANGE");
  try {
    fit_spa_model({{0, 10, 1}, {0, 20, 1}, {1, 20, 0.9}});
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("10 kPa"), std::string::npos) << e.what();
  }
}

TEST(SpaFit, CsvParserNamesTheLine) {
  EXPECT_EQ(reason_of<InvalidArgument>([] { parse_calibration_csv(""); }), "EMPTY_TABLE");
  EXPECT_EQ(reason_of<InvalidArgument>([] { parse_calibration_csv("a,b,c\n1,2,3\n"); }),
            "BAD_HEADER");
  try {
    parse_calibration_csv("# c\ndelta_s_mm,pressure_kpa,force_n\n0,10,0.2\n0.2,10,x\n");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.reason(), "PARSE_ERROR");
    EXPECT_NE(std::string(e.what()).find("line 4"), std::string::npos) << e.what();
  }
  EXPECT_EQ(reason_of<InvalidArgument>(
                [] { parse_calibration_csv("delta_s_mm,pressure_kpa,force_n\n0,10,nan\n"); }),
            "NON_FINITE");
}

// Limits of the calibration table (docs/model.md): 1 MiB, 4096 characters a line, 10000 rows.
TEST(SpaFit, CsvParserRefusesTablesOverItsLimits) {
  const auto what = [](const std::string& text) {
    try {
      parse_calibration_csv(text);
    } catch (const InvalidArgument& e) {
      return e.reason() + ": " + e.what();
    }
    return std::string("<no throw>");
  };
  const std::string header = "delta_s_mm,pressure_kpa,force_n\n";
  std::string rows;
  // As many rows as a fit takes points (kMaxCalibrationPoints), not one more.
  for (std::size_t i = 0; i < kMaxCalibrationPoints; ++i) rows += "1,10,0.2\n";
  EXPECT_EQ(parse_calibration_csv(header + rows).size(), kMaxCalibrationPoints);
  EXPECT_EQ(what(header + rows + "1,10,0.2\n").rfind("TOO_LARGE: ", 0), 0u);
  EXPECT_NE(what(header + rows + "1,10,0.2\n").find("more than 65536 rows"), std::string::npos);
  const std::string long_line = "1,10,0." + std::string(4090, '1') + "\n";
  EXPECT_NE(what(header + long_line).find("TOO_LARGE: line 2: longer than 4096 characters"),
            std::string::npos);
  std::string big = header;
  while (big.size() <= (4u << 20)) big += "# " + std::string(97, 'c') + "\n";
  EXPECT_NE(what(big + "1,10,0.2\n")
                .find("TOO_LARGE: the calibration table is larger than 4194304 bytes"),
            std::string::npos);
}

}  // namespace spg
