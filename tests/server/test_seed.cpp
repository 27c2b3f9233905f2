// The templates a first start seeds (issue 11, section 4): on the mock its own tubes measured by
// the simulated compression test, not Table 18 (which defines the mock's objects); Table 18 on
// real hardware.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "spg/core/classify.hpp"
#include "spg/core/study_tables.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/server/daemon.hpp"

namespace spg::server {
namespace {

TEST(SeedTemplates, OnTheMockTheyComeFromItsSimulatedCompressionTest) {
  DaemonConfig cfg;
  cfg.driver_kind = "mock";
  cfg.driver_params["seed"] = "5";
  const auto seeded = seed_templates(cfg);
  const auto table18 = parse_compression_csv(study_compression_tests_csv());
  ASSERT_EQ(seeded.size(), 4u);
  drivers::MockConfig mock;
  mock.seed = 5;
  drivers::CompressionTestPlan plan;
  plan.seed = 5;
  const drivers::MockObject tubes[] = {drivers::MockObject::kThin, drivers::MockObject::kSlim,
                                       drivers::MockObject::kMedium, drivers::MockObject::kThick};
  for (std::size_t i = 0; i < 4; ++i) {
    const StiffnessTemplate& t = seeded[i].tmpl;
    EXPECT_EQ(seeded[i].source, "mock_compression_test");
    EXPECT_EQ(t.label, table18[i].label);
    // The same measurement, run here on its own.
    mock.object = tubes[i];
    const StiffnessTemplate expected = drivers::simulated_compression_test(mock, plan);
    ASSERT_EQ(t.points.size(), expected.points.size());
    for (std::size_t k = 0; k < t.points.size(); ++k) {
      EXPECT_EQ(t.points[k].deformation_mm, expected.points[k].deformation_mm);
      EXPECT_EQ(t.points[k].force_n, expected.points[k].force_n);
    }
    // ... and not the table that defines the mock: same deformations (0.1..6 mm), other forces
    // (the object's creep at the test's 1 s hold and the load cell's noise).
    ASSERT_EQ(t.points.size(), table18[i].points.size());
    double largest = 0.0;
    int differing = 0;
    for (std::size_t k = 0; k < t.points.size(); ++k) {
      EXPECT_NEAR(t.points[k].deformation_mm, table18[i].points[k].deformation_mm, 1e-9);
      const double d = std::fabs(t.points[k].force_n - table18[i].points[k].force_n);
      largest = std::max(largest, d);
      differing += d > 0.0015;  // more than the table's and the load cell's rounding
    }
    std::printf("%s: %d of %zu points differ from Table 18, by up to %.4f N\n", t.label.c_str(),
                differing, t.points.size(), largest);
    // Measured: thin 25, slim 53, medium 59, thick 59 of 60 points, by up to 26..45 mN.
    EXPECT_GE(differing, 20) << t.label;
    EXPECT_GT(largest, 0.01) << t.label;
  }
}

TEST(SeedTemplates, OnRealHardwareTheyAreTheStudysTable18) {
  DaemonConfig cfg;
  cfg.driver_kind = "hardware";
  const auto seeded = seed_templates(cfg);
  const auto table18 = parse_compression_csv(study_compression_tests_csv());
  ASSERT_EQ(seeded.size(), table18.size());
  for (std::size_t i = 0; i < seeded.size(); ++i) {
    EXPECT_EQ(seeded[i].source, "builtin");
    EXPECT_EQ(seeded[i].tmpl.label, table18[i].label);
    ASSERT_EQ(seeded[i].tmpl.points.size(), table18[i].points.size());
    for (std::size_t k = 0; k < table18[i].points.size(); ++k)
      EXPECT_EQ(seeded[i].tmpl.points[k].force_n, table18[i].points[k].force_n);
  }
}

TEST(SeedTemplates, AConfiguredTableWinsOnTheMockToo) {
  DaemonConfig cfg;
  cfg.driver_kind = "mock";
  cfg.templates_path = std::string(SPG_TEST_DATA) + "/compression_tests.csv";
  const auto seeded = seed_templates(cfg);
  ASSERT_EQ(seeded.size(), 4u);
  EXPECT_EQ(seeded[0].source, "builtin");
  EXPECT_EQ(seeded[0].tmpl.points.front().force_n, 0.007);  // Table 18, thin at 0.1 mm
}

}  // namespace
}  // namespace spg::server
