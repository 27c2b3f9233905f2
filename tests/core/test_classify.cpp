// Classification of the study's sweeps against its compression tests, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <utility>

#include "spg/core/classify.hpp"
#include "spg/core/error.hpp"
#include "sweeps.hpp"
#include "test_data.hpp"

namespace spg {

TEST(Classify, ParsesTheCompressionTests) {
  const auto t = parse_compression_csv(test::read_data("compression_tests.csv"));
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].label, "thin");
  EXPECT_EQ(t[3].label, "thick");
  ASSERT_EQ(t[0].points.size(), 60u);  // 0.1 .. 6.0 mm
  EXPECT_EQ(t[0].points.front().deformation_mm, 0.1);
  EXPECT_EQ(t[0].points.front().force_n, 0.007);
  EXPECT_EQ(t[3].points[1].force_n, 0.157);
  EXPECT_EQ(t[2].points.back().deformation_mm, 6.0);
}

TEST(Classify, EachPublishedSweepRanksItsOwnSampleFirst) {
  const auto templates = parse_compression_csv(test::read_data("compression_tests.csv"));
  for (const SpaModel& m : {test::published_model(), default_srt_m3064_model()}) {
    std::printf("model: %s\n", m.name().c_str());
    for (const auto& name : test::sample_names()) {
      const StiffnessProfile p = sense_stiffness(test::published_sweep(name), {m, m});
      const Classification c = classify(p, templates);
      std::printf("  %-6s -> %-6s p %.3f (%d steps) margin %.3f |", name.c_str(), c.label.c_str(),
                  c.probability, c.probability_steps, c.margin);
      for (const auto& e : c.ranking) {
        std::printf(" %s %.3f (d %.3f, p %.3g)", e.label.c_str(), e.score, e.distance,
                    e.probability);
      }
      std::printf("\n");
      EXPECT_EQ(c.label, name) << m.name();
      ASSERT_EQ(c.ranking.size(), 4u);
      EXPECT_EQ(c.ranking[0].label, name);
      // Margins 0.05..0.58 (docs/classification.md): the relative distance is now on the sensed
      // curve's scale; the probabilities are decisive.
      EXPECT_GT(c.margin, 0.04);
      EXPECT_GT(c.probability, 0.99);
      EXPECT_NEAR(c.margin, c.ranking[0].score - c.ranking[1].score, 1e-12);
      for (const auto& e : c.ranking) {
        EXPECT_GE(e.score, 0.0);
        EXPECT_LE(e.score, 1.0);
      }
    }
  }
}

/// A profile of accepted steps at (deformation, force) with the given 95 % force half width
/// (deformation interval 0.1 mm), the curve from the contact point through them.
StiffnessProfile hand_profile(const std::vector<std::pair<double, double>>& points,
                              double force_ci95_n) {
  StiffnessProfile p;
  p.curve.push_back({kNaN, 0.0, 0.0, kNaN, kNaN, kNaN});
  double prev_d = 0.0, prev_f = 0.0;
  for (const auto& [d, f] : points) {
    ProfileStep s;
    s.accepted = true;
    s.deformation_mm = d;
    s.force_n = f;
    s.force_ci95_n = force_ci95_n;
    s.deformation_ci95_mm = 0.1;
    s.stiffness_n_per_mm = (f - prev_f) / (d - prev_d);
    p.steps.push_back(s);
    p.curve.push_back({kNaN, d, f, kNaN, kNaN, s.stiffness_n_per_mm});
    prev_d = d;
    prev_f = f;
  }
  return p;
}

const RankEntry& entry(const Classification& c, const std::string& label) {
  for (const auto& e : c.ranking) {
    if (e.label == label) return e;
  }
  throw std::logic_error("no entry " + label);
}

TEST(Classify, DistanceIsTheRmsForceDifferenceOnTheSensedCurvesScale) {
  // Sensed: F = 0.2 d on 0..2 mm. Templates: the same line (distance 0), 0.3 d (relative
  // distance RMS(0.1 d) / RMS(0.2 d) = 1/2 on any common range), and one that starts beyond the
  // profile.
  StiffnessProfile p;
  for (double d : {0.0, 1.0, 2.0}) p.curve.push_back({kNaN, d, 0.2 * d, kNaN, kNaN, kNaN});
  std::vector<StiffnessTemplate> t = {{"same", {{0.1, 0.02}, {3.0, 0.6}}},
                                      {"stiffer", {{0.1, 0.03}, {3.0, 0.9}}},
                                      {"far", {{5.0, 1.0}, {6.0, 1.2}}}};
  const Classification c = classify(p, t);
  EXPECT_EQ(c.label, "same");
  EXPECT_NEAR(c.ranking[0].distance, 0.0, 1e-12);
  EXPECT_NEAR(c.ranking[0].rms_force_n, 0.0, 1e-12);
  EXPECT_NEAR(c.ranking[0].score, 1.0, 1e-12);
  EXPECT_EQ(c.ranking[1].label, "stiffer");
  EXPECT_NEAR(c.ranking[1].distance, 0.5, 1e-12);
  EXPECT_NEAR(c.ranking[1].score, 2.0 / 3.0, 1e-12);
  // RMS of 0.1 d over the common range 0.1..2 mm sampled at 101 points, by hand.
  double sum = 0.0;
  for (int i = 0; i <= 100; ++i) {
    const double d = 0.1 + 1.9 * i / 100.0;
    sum += 0.01 * d * d;
  }
  EXPECT_NEAR(c.ranking[1].rms_force_n, std::sqrt(sum / 101.0), 1e-12);
  EXPECT_NEAR(c.margin, 1.0 / 3.0, 1e-12);
  EXPECT_EQ(c.ranking[2].label, "far");
  EXPECT_EQ(c.ranking[2].score, 0.0);
  EXPECT_TRUE(std::isinf(c.ranking[2].distance));
  // No steps, so no intervals: no probabilities, ranked by score.
  EXPECT_TRUE(std::isnan(c.probability));
  EXPECT_TRUE(std::isnan(c.ranking[0].probability));
  EXPECT_EQ(c.probability_steps, 0);
  // Only the non-overlapping template: no label.
  const Classification none = classify(p, {t[2]});
  EXPECT_EQ(none.label, "");
  EXPECT_EQ(none.score, 0.0);
}

// A curve exactly half way between two templates: the measure favours neither (the former
// distance, normalised by each template's own RMS force, gave 0.25 against the softer line and
// 1/6 against the stiffer one, so the stiffer one won) and the probabilities say "can't tell".
TEST(Classify, HalfWayBetweenTwoLinesCannotBeTold) {
  std::vector<std::pair<double, double>> pts;
  for (double d = 0.5; d <= 3.0; d += 0.5) pts.emplace_back(d, 0.25 * d);
  const StiffnessProfile p = hand_profile(pts, 0.03);
  const std::vector<StiffnessTemplate> t = {{"soft", {{0.0, 0.0}, {4.0, 0.8}}},
                                            {"stiff", {{0.0, 0.0}, {4.0, 1.2}}}};
  const Classification c = classify(p, t);
  EXPECT_NEAR(entry(c, "soft").distance, 0.2, 1e-12);  // RMS(0.05 d) / RMS(0.25 d)
  EXPECT_NEAR(entry(c, "stiff").distance, 0.2, 1e-12);
  EXPECT_NEAR(entry(c, "soft").rms_force_n, entry(c, "stiff").rms_force_n, 1e-12);
  EXPECT_NEAR(entry(c, "soft").probability, 0.5, 1e-9);
  EXPECT_NEAR(entry(c, "stiff").probability, 0.5, 1e-9);
  EXPECT_EQ(c.probability_steps, 6);
}

// The same on the study's compression tests: half way between thin and slim at the table's
// own deformations, 95 % force intervals of 0.03 N (the mock's sensing gives 0.02..0.05 N).
TEST(Classify, HalfWayBetweenTwoStudyTemplatesCannotBeTold) {
  const auto templates = parse_compression_csv(test::read_data("compression_tests.csv"));
  for (std::size_t a = 0; a + 1 < templates.size(); ++a) {
    const auto& lo = templates[a].points;
    const auto& hi = templates[a + 1].points;
    std::vector<std::pair<double, double>> pts;
    for (std::size_t i = 4; i < lo.size(); i += 5) {  // 0.5, 1.0, ..., 6.0 mm
      pts.emplace_back(lo[i].deformation_mm, 0.5 * (lo[i].force_n + hi[i].force_n));
    }
    const Classification c = classify(hand_profile(pts, 0.03), templates);
    const double pa = entry(c, templates[a].label).probability;
    const double pb = entry(c, templates[a + 1].label).probability;
    std::printf("half way %s/%s: p %.3f / %.3f\n", templates[a].label.c_str(),
                templates[a + 1].label.c_str(), pa, pb);
    EXPECT_LT(std::fabs(pa - pb), 0.1) << templates[a].label;
    EXPECT_GT(pa + pb, 0.99);
  }
}

// A curve equal to a template is that template, with high probability.
TEST(Classify, ACurveEqualToATemplateIsThatTemplate) {
  const auto templates = parse_compression_csv(test::read_data("compression_tests.csv"));
  for (const auto& t : templates) {
    std::vector<std::pair<double, double>> pts;
    for (std::size_t i = 4; i < t.points.size(); i += 5) {
      pts.emplace_back(t.points[i].deformation_mm, t.points[i].force_n);
    }
    const Classification c = classify(hand_profile(pts, 0.03), templates);
    EXPECT_EQ(c.label, t.label);
    EXPECT_LT(c.ranking[0].distance, 0.03);  // the chords between the 0.5 mm samples
    EXPECT_GT(c.probability, 0.99) << t.label;
    double sum = 0.0;
    for (const auto& e : c.ranking) sum += e.probability;
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

TEST(Classify, BadInputHasStableReasons) {
  auto reason = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.reason() + ": " + e.what();
    }
    return std::string("<no throw>");
  };
  StiffnessProfile p;
  p.curve.push_back({});
  p.curve.push_back({kNaN, 1.0, 0.2, kNaN, kNaN, kNaN});
  const std::vector<StiffnessTemplate> good = {{"a", {{0.1, 0.02}, {3.0, 0.6}}}};
  EXPECT_EQ(reason([&] { classify(p, {}); }).rfind("NO_TEMPLATES", 0), 0u);
  EXPECT_EQ(reason([&] { classify(StiffnessProfile{}, good); }).rfind("PROFILE_UNUSABLE", 0), 0u);
  EXPECT_EQ(reason([&] { classify(p, {good[0], good[0]}); }).rfind("BAD_TEMPLATE", 0), 0u);
  EXPECT_EQ(reason([&] {
              classify(p, {{"z", {{0.1, 0.0}, {1, 0.0}}}});
            }).rfind("BAD_TEMPLATE", 0),
            0u);
  EXPECT_EQ(reason([&] {
              classify(p, {{"n", {{0.1, NAN}, {1, 0.1}}}});
            }).rfind("NON_FINITE", 0),
            0u);
  EXPECT_EQ(reason([] { parse_compression_csv(""); }).rfind("EMPTY_TABLE", 0), 0u);
  EXPECT_EQ(reason([] { parse_compression_csv("x,a_n\n0.1,1\n"); }).rfind("BAD_HEADER", 0), 0u);
  EXPECT_EQ(reason([] { parse_compression_csv("delta_o_mm,a\n0.1,1\n"); }).rfind("BAD_HEADER", 0),
            0u);
  const std::string r = reason([] { parse_compression_csv("delta_o_mm,a_n\n0.1,1\n0.2,q\n"); });
  EXPECT_EQ(r.rfind("PARSE_ERROR", 0), 0u);
  EXPECT_NE(r.find("line 3"), std::string::npos) << r;
  EXPECT_EQ(
      reason([] { parse_compression_csv("delta_o_mm,a_n\n0.2,1\n0.1,2\n"); }).rfind("UNSORTED", 0),
      0u);
  EXPECT_EQ(reason([] {
              parse_compression_csv("delta_o_mm,a_n\n0.1,nan\n0.2,2\n");
            }).rfind("NON_FINITE", 0),
            0u);
}

// Found by fuzz_compression_csv (tests/fuzz/regressions/compression_csv/): two columns with the
// same label were accepted as two templates of one name; classify() then refused the set.
TEST(Classify, CompressionTableWithARepeatedLabelIsRefused) {
  try {
    parse_compression_csv("delta_o_mm,a_n,b_n,a_n\n0,1,1,1\n1,2,2,2\n");
    ADD_FAILURE() << "accepted two 'a' columns";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.reason(), "DUPLICATE_LABEL");
    EXPECT_NE(std::string(e.what()).find("line 1: label 'a' is given twice"), std::string::npos)
        << e.what();
  }
}

// Limits of the compression table (docs/classification.md): 1 MiB, 4096 characters a line,
// 10000 rows, 64 templates.
TEST(Classify, CompressionTableOverItsLimitsIsRefused) {
  const auto what = [](const std::string& text) {
    try {
      parse_compression_csv(text);
    } catch (const InvalidArgument& e) {
      return e.reason() + ": " + e.what();
    }
    return std::string("<no throw>");
  };
  std::string rows;
  for (int i = 1; i <= 10000; ++i) rows += std::to_string(i) + ",0.5\n";
  EXPECT_EQ(parse_compression_csv("delta_o_mm,a_n\n" + rows)[0].points.size(), 10000u);
  EXPECT_NE(what("delta_o_mm,a_n\n" + rows + "10001,0.5\n")
                .find("TOO_LARGE: the compression table has more than 10000 rows"),
            std::string::npos);
  std::string header = "delta_o_mm";
  std::string row = "1";
  for (std::size_t c = 0; c <= kMaxTemplatesPerTable; ++c) {
    header += ",t" + std::to_string(c) + "_n";
    row += ",1";
  }
  EXPECT_NE(what(header + "\n" + row + "\n2" + row.substr(1) + "\n")
                .find("TOO_MANY_TEMPLATES: line 1: more than 100 templates"),
            std::string::npos);
  EXPECT_NE(what("delta_o_mm,a_n\n1," + std::string(5000, '1') + "\n")
                .find("TOO_LARGE: line 2: longer than 4096 characters"),
            std::string::npos);
  std::string big = "delta_o_mm,a_n\n1,1\n2,2\n";
  while (big.size() <= (1u << 20)) big += "# " + std::string(97, 'c') + "\n";
  EXPECT_NE(what(big).find("TOO_LARGE: the compression table is larger than 1048576 bytes"),
            std::string::npos);
}

}  // namespace spg
