// SpaModel evaluation, interpolation over pressure, inverses, bounds and the text format.
#include <gtest/gtest.h>

#include <cmath>

#include "spg/core/error.hpp"
#include "spg/core/spa_model.hpp"
#include "test_data.hpp"

namespace spg {
namespace {

SpaModel two_lines() {
  SpaLine a;
  a.pressure_kpa = 10;
  a.slope_n_per_mm = -0.04;
  a.intercept_n = 0.25;
  a.slope_ci95_n_per_mm = 0.002;
  a.intercept_ci95_n = 0.01;
  a.points_used = 30;
  a.mean_deflection_mm = 3.0;
  SpaLine b = a;
  b.pressure_kpa = 20;
  b.slope_n_per_mm = -0.02;
  b.intercept_n = 0.45;
  return SpaModel({b, a}, "two");
}

}  // namespace

SpaLine mean_case_line(double p, double a, double b, double a_ci, int n) {
  SpaLine l;
  l.pressure_kpa = p;
  l.slope_n_per_mm = a;
  l.intercept_n = b;
  l.slope_ci95_n_per_mm = a_ci;
  l.intercept_ci95_n = 2 * a_ci;
  l.rmse_n = 3 * a_ci;
  l.points_used = n;
  l.mean_deflection_mm = 10 * a;
  return l;
}

// Two fingers' models (issue 11) averaged by hand: a has lines at 10 and 30 kPa, b at 20 and
// 40 kPa. The common range is 20..30 kPa; the union of their pressures there is {20, 30}.
// At 20: a interpolates to (0.20, 0.40), b is (0.40, 1.00): mean (0.30, 0.70).
// At 30: a is (0.30, 0.60), b interpolates to (0.50, 1.20): mean (0.40, 0.90).
TEST(MeanModel, AveragesTheLinesAtTheUnionOfTheirPressuresInTheCommonRange) {
  SpaModel a({mean_case_line(10, 0.10, 0.20, 0.01, 20), mean_case_line(30, 0.30, 0.60, 0.03, 30)},
             "left");
  SpaModel b({mean_case_line(20, 0.40, 1.00, 0.05, 12), mean_case_line(40, 0.60, 1.40, 0.07, 14)},
             "right");
  a.set_calibrated_deflection_mm(6.0);
  b.set_calibrated_deflection_mm(8.0);
  const SpaModel m = mean_model(a, b);
  ASSERT_EQ(m.lines().size(), 2u);
  const SpaLine& l20 = m.lines()[0];
  const SpaLine& l30 = m.lines()[1];
  EXPECT_DOUBLE_EQ(l20.pressure_kpa, 20.0);
  EXPECT_NEAR(l20.slope_n_per_mm, 0.30, 1e-12);
  EXPECT_NEAR(l20.intercept_n, 0.70, 1e-12);
  EXPECT_NEAR(l20.slope_ci95_n_per_mm, 0.5 * (0.02 + 0.05), 1e-12);
  EXPECT_NEAR(l20.intercept_ci95_n, 0.5 * (0.04 + 0.10), 1e-12);
  EXPECT_NEAR(l20.rmse_n, 0.5 * (0.06 + 0.15), 1e-12);
  EXPECT_EQ(l20.points_used, 12);
  EXPECT_NEAR(l20.mean_deflection_mm, 0.5 * (2.0 + 4.0), 1e-12);
  EXPECT_DOUBLE_EQ(l30.pressure_kpa, 30.0);
  EXPECT_NEAR(l30.slope_n_per_mm, 0.40, 1e-12);
  EXPECT_NEAR(l30.intercept_n, 0.90, 1e-12);
  EXPECT_EQ(l30.points_used, 12);
  EXPECT_DOUBLE_EQ(m.calibrated_deflection_mm(), 6.0);
  EXPECT_EQ(m.name(), "left + right");
  // In between, the mean model's force is the mean of the two fingers' forces: at 25 kPa and
  // 2 mm a gives 0.25 * 2 + 0.5 = 1.0 N, b 0.45 * 2 + 1.1 = 2.0 N.
  EXPECT_NEAR(m.force_n(2.0, 25.0), 1.5, 1e-12);
  EXPECT_NEAR(m.force_n(2.0, 25.0), 0.5 * (a.force_n(2.0, 25.0) + b.force_n(2.0, 25.0)), 1e-12);
}

TEST(MeanModel, TwoEqualModelsGiveThatModel) {
  const SpaModel& d = default_srt_m3064_model();
  const SpaModel m = mean_model(d, d);
  ASSERT_EQ(m.lines().size(), d.lines().size());
  for (std::size_t i = 0; i < d.lines().size(); ++i) {
    EXPECT_DOUBLE_EQ(m.lines()[i].slope_n_per_mm, d.lines()[i].slope_n_per_mm);
    EXPECT_DOUBLE_EQ(m.lines()[i].intercept_n, d.lines()[i].intercept_n);
    EXPECT_DOUBLE_EQ(m.lines()[i].slope_ci95_n_per_mm, d.lines()[i].slope_ci95_n_per_mm);
  }
  EXPECT_EQ(m.name(), d.name());
}

TEST(MeanModel, DisjointPressureRangesAreRefused) {
  const SpaModel a({mean_case_line(10, 0.1, 0.2, 0.01, 5), mean_case_line(20, 0.2, 0.3, 0.01, 5)});
  const SpaModel b({mean_case_line(30, 0.1, 0.2, 0.01, 5), mean_case_line(40, 0.2, 0.3, 0.01, 5)});
  try {
    mean_model(a, b);
    ADD_FAILURE() << "disjoint ranges averaged";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.reason(), "NO_COMMON_PRESSURE");
  }
  EXPECT_THROW(mean_model(SpaModel{}, a), FailedPrecondition);
}

TEST(SpaModel, EvaluatesAndInterpolatesLinearlyInPressure) {
  const SpaModel m = two_lines();
  EXPECT_EQ(m.min_pressure_kpa(), 10.0);  // sorted on construction
  EXPECT_NEAR(m.force_n(2.0, 10.0), 0.25 - 0.08, 1e-12);
  // Halfway: a = -0.03, b = 0.35 -> F(4) = 0.23.
  EXPECT_NEAR(m.force_n(4.0, 15.0), 0.23, 1e-12);
  EXPECT_NEAR(m.line_at(12.5).slope_n_per_mm, -0.035, 1e-12);
  // Free deflection at 10 kPa: 0.25 / 0.04 = 6.25 mm.
  EXPECT_NEAR(m.free_deflection_mm(10.0), 6.25, 1e-12);
  EXPECT_EQ(m.free_deflection_mm(20.0), 10.0);  // 22.5 mm clamped
}

TEST(SpaModel, InversesRoundTrip) {
  const SpaModel m = two_lines();
  EXPECT_NEAR(m.deflection_mm(0.17, 10.0), 2.0, 1e-12);
  // pressure for (4 mm, 0.23 N) = 15 kPa (hand computation above).
  EXPECT_NEAR(m.pressure_kpa(4.0, 0.23), 15.0, 1e-9);
  for (double p : {10.0, 11.0, 17.3, 20.0}) {
    for (double d : {0.0, 1.5, 5.0}) {
      const double f = m.force_n(d, p);
      EXPECT_NEAR(m.pressure_kpa(d, f), p, 1e-9);
      EXPECT_NEAR(m.deflection_mm(f, p), d, 1e-9);
    }
  }
}

TEST(SpaModel, OutOfRangeQueriesCarryTheRange) {
  const SpaModel m = two_lines();
  try {
    m.force_n(1.0, 25.0);
    FAIL();
  } catch (const OutOfRange& e) {
    EXPECT_EQ(e.reason(), "PRESSURE_OUT_OF_RANGE");
    EXPECT_EQ(e.lo(), 10.0);
    EXPECT_EQ(e.hi(), 20.0);
  }
  EXPECT_THROW(m.force_n(10.5, 15.0), OutOfRange);
  EXPECT_THROW(m.force_n(-0.1, 15.0), OutOfRange);
  EXPECT_THROW(m.force_n(NAN, 15.0), InvalidArgument);
  EXPECT_THROW(m.force_n(1.0, NAN), InvalidArgument);
  try {
    m.deflection_mm(0.3, 10.0);  // > b: needs negative deflection
    FAIL();
  } catch (const OutOfRange& e) {
    EXPECT_EQ(e.reason(), "FORCE_OUT_OF_RANGE");
    EXPECT_NEAR(e.hi(), 0.25, 1e-12);
    EXPECT_NEAR(e.lo(), -0.15, 1e-12);
  }
  try {
    m.pressure_kpa(0.0, 1.0);
    FAIL();
  } catch (const OutOfRange& e) {
    EXPECT_EQ(e.reason(), "FORCE_OUT_OF_RANGE");
    EXPECT_NEAR(e.lo(), 0.25, 1e-12);
    EXPECT_NEAR(e.hi(), 0.45, 1e-12);
  }
  EXPECT_THROW(SpaModel().force_n(1, 1), FailedPrecondition);
}

TEST(SpaModel, BandIsTheTBandOfTheMeanLine) {
  const SpaModel m = two_lines();
  // At the centroid the band is c / sqrt(n) = sqrt(ci_b^2 - ci_a^2 xbar^2).
  EXPECT_NEAR(m.force_ci95_n(3.0, 10.0), std::sqrt(0.01 * 0.01 - 0.002 * 0.002 * 9.0), 1e-12);
  EXPECT_NEAR(m.force_ci95_n(0.0, 10.0), 0.01, 1e-12);
  EXPECT_GT(m.force_ci95_n(8.0, 10.0), m.force_ci95_n(3.0, 10.0));
}

TEST(SpaModel, ConstructorRejectsBadLines) {
  SpaLine l;
  l.pressure_kpa = 10;
  EXPECT_THROW(SpaModel(std::vector<SpaLine>{}), InvalidArgument);
  EXPECT_THROW(SpaModel({l, l}), InvalidArgument);
  SpaLine n = l;
  n.intercept_n = NAN;
  EXPECT_THROW(SpaModel({n}), InvalidArgument);
  SpaLine neg = l;
  neg.pressure_kpa = -5;
  EXPECT_THROW(SpaModel({neg}), InvalidArgument);
}

TEST(SpaModel, TextFormatRoundTripsExactly) {
  const SpaModel m =
      fit_spa_model(parse_calibration_csv(test::read_data("spa_calibration_srt_m3064.csv"))).model;
  SpaModel named(m.lines(), "SRT M3064 test");
  const std::string text = named.to_text();
  std::printf("%s", text.c_str());
  EXPECT_EQ(text.rfind("# spg-spa-model v1\nname: SRT M3064 test\n", 0), 0u);
  const SpaModel back = SpaModel::from_text(text);
  EXPECT_EQ(back.name(), "SRT M3064 test");
  ASSERT_EQ(back.lines().size(), m.lines().size());
  for (std::size_t i = 0; i < m.lines().size(); ++i) {
    EXPECT_EQ(back.lines()[i].slope_n_per_mm, m.lines()[i].slope_n_per_mm);
    EXPECT_EQ(back.lines()[i].intercept_n, m.lines()[i].intercept_n);
    EXPECT_EQ(back.lines()[i].intercept_ci95_n, m.lines()[i].intercept_ci95_n);
    EXPECT_EQ(back.lines()[i].points_used, m.lines()[i].points_used);
  }
  EXPECT_EQ(back.to_text(), text);
}

TEST(SpaModel, FromTextNamesTheLine) {
  const std::string head =
      "# spg-spa-model v1\nname: x\npressure_kpa,slope_n_per_mm,intercept_n,slope_ci95_n_per_mm,"
      "intercept_ci95_n,rmse_n,points_used,mean_deflection_mm\n";
  EXPECT_NO_THROW(SpaModel::from_text(head + "10,-0.04,0.25,0,0,0,0,0\n"));
  auto msg = [](const std::string& t) {
    try {
      SpaModel::from_text(t);
    } catch (const InvalidArgument& e) {
      return e.reason() + ": " + e.what();
    }
    return std::string("<no throw>");
  };
  EXPECT_NE(msg("spg\n").find("line 1"), std::string::npos);
  EXPECT_NE(msg(head + "10,-0.04,0.25,0,0,0,0\n").find("line 4"), std::string::npos);
  EXPECT_NE(msg(head + "10,-0.04,0.25,0,0,0,0,0\n10,1,1,0,0,0,0,0\n").find("line 5"),
            std::string::npos);
  EXPECT_NE(msg(head + "10,-0.04,abc,0,0,0,0,0\n").find("line 4"), std::string::npos);
  EXPECT_NE(msg(head + "-10,-0.04,0.2,0,0,0,0,0\n").find("NEGATIVE_PRESSURE"), std::string::npos);
  EXPECT_NE(msg(head).find("EMPTY_MODEL"), std::string::npos);
}

// Found by fuzz_spa_model (tests/fuzz/regressions/spa_model/): a carriage return inside or at the
// start of the name was kept on reading but written as a space, so a stored model changed name
// (and text) on the next save. Names are normalised the same way on reading and writing.
TEST(SpaModel, NameWithControlCharactersIsAFixedPointOfTheTextFormat) {
  const std::string rest =
      "pressure_kpa,slope_n_per_mm,intercept_n,slope_ci95_n_per_mm,intercept_ci95_n,rmse_n,"
      "points_used,mean_deflection_mm\n10,-0.04,0.25,0,0,0,0,0\n";
  for (const auto& [raw, clean] : {std::pair<std::string, std::string>{"\r two lines", "two lines"},
                                   {"a\rb", "a b"},
                                   {"tab\tin", "tab in"}}) {
    const SpaModel m = SpaModel::from_text("# spg-spa-model v1\nname: " + raw + "\n" + rest);
    EXPECT_EQ(m.name(), clean);
    EXPECT_EQ(SpaModel::from_text(m.to_text()).to_text(), m.to_text());
  }
  EXPECT_EQ(SpaModel::from_text(SpaModel(two_lines().lines(), " x\r\ny\t").to_text()).name(),
            "x  y");
}

// Limits of the model text (docs/model.md): 1 MiB, 4096 characters a line, 1000 pressure lines.
TEST(SpaModel, FromTextRefusesTextOverItsLimits) {
  const auto what = [](const std::string& text) {
    try {
      SpaModel::from_text(text);
    } catch (const InvalidArgument& e) {
      return e.reason() + ": " + e.what();
    }
    return std::string("<no throw>");
  };
  const std::string head =
      "# spg-spa-model v1\nname: x\npressure_kpa,slope_n_per_mm,intercept_n,slope_ci95_n_per_mm,"
      "intercept_ci95_n,rmse_n,points_used,mean_deflection_mm\n";
  std::string lines;
  for (int i = 0; i < 1000; ++i) lines += std::to_string(i) + ",-0.04,0.25,0,0,0,0,0\n";
  EXPECT_EQ(SpaModel::from_text(head + lines).lines().size(), 1000u);
  EXPECT_NE(what(head + lines + "1000,-0.04,0.25,0,0,0,0,0\n")
                .find("TOO_LARGE: the model text has more than 1000 pressure lines"),
            std::string::npos);
  EXPECT_NE(what(head + "# " + std::string(5000, 'c') + "\n")
                .find("TOO_LARGE: line 4: longer than 4096 characters"),
            std::string::npos);
  std::string big = head + "10,-0.04,0.25,0,0,0,0,0\n";
  while (big.size() <= (1u << 20)) big += "# " + std::string(97, 'c') + "\n";
  EXPECT_NE(what(big).find("TOO_LARGE: the model text is larger than 1048576 bytes"),
            std::string::npos);
}

}  // namespace spg
