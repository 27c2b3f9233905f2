// The mock's static equilibrium against hand-solved cases, and its ground truth geometry.
#include <gtest/gtest.h>

#include "mock_fixture.hpp"
#include "procedure_shim.hpp"
#include "spg/drivers/mock.hpp"

using namespace spg;
using namespace spg::drivers;

using spg::test::configured;

TEST(MockPhysics, LinearSpringAgainstLinearSpaSolvedByHand) {
  MockConfig c;
  c.finger_truth = "lines";  // checked against the hand solution for linear fingers
  c.object = MockObject::kSpring;
  c.spring_stiffness_n_per_mm = 0.4;
  c.gap_mm = 1.5;
  auto dp = configured(c);
  MockDriver& d = *dp;
  for (double p : {20.0, 50.0, 100.0}) {
    // F_S = a d + b, F_O = k (d - G): a d + b = k (d - G)  =>  d = (b + k G) / (k - a).
    const SpaLine line = d.model().line_at(p);
    const double a = line.slope_n_per_mm, b = line.intercept_n, k = 0.4, g = 1.5;
    const double d_hand = (b + k * g) / (k - a);
    const double f_hand = k * (d_hand - g);
    const MockSideTruth t = d.solve_side(true, p);
    std::cout << "  P " << p << " kPa: a " << a << " N/mm, b " << b << " N -> hand d " << d_hand
              << " mm F " << f_hand << " N; mock d " << t.deflection_mm << " mm F " << t.force_n
              << " N\n";
    EXPECT_TRUE(t.touching);
    EXPECT_NEAR(t.deflection_mm, d_hand, 1e-7);
    EXPECT_NEAR(t.force_n, f_hand, 1e-7);
    EXPECT_NEAR(t.deformation_mm, d_hand - g, 1e-7);
    const MockSideTruth r = d.solve_side(false, p);
    EXPECT_NEAR(r.deflection_mm, d_hand, 1e-7);  // symmetric by default
  }
}

TEST(MockPhysics, FreeTipStopsWhereTheSpaForceIsZeroOrAtTheMidline) {
  MockConfig c;
  c.finger_truth = "lines";  // checked against the hand solution for linear fingers
  c.object = MockObject::kSpring;
  c.gap_mm = 8.0;  // wider than the free deflection at 10 kPa
  c.object_width_mm = 10.0;
  auto dp = configured(c);
  MockDriver& d = *dp;
  const SpaLine l10 = d.model().line_at(10);
  const MockSideTruth t = d.solve_side(true, 10);
  const double free_hand = -l10.intercept_n / l10.slope_n_per_mm;
  std::cout << "  10 kPa free deflection: hand " << free_hand << " mm, mock " << t.deflection_mm
            << " mm (gap 8 mm)\n";
  ASSERT_LT(free_hand, 8.0);
  EXPECT_FALSE(t.touching);
  EXPECT_NEAR(t.deflection_mm, free_hand, 1e-7);
  EXPECT_DOUBLE_EQ(t.force_n, 0.0);
  // No object, 100 kPa: the line reaches zero far beyond the midline; the tip stops there.
  MockConfig n;
  n.finger_truth = "lines";  // checked against the hand solution for linear fingers
  n.object = MockObject::kNone;
  n.rest_tip_distance_mm = 24.0;
  auto ep = configured(n);
  MockDriver& e = *ep;
  const MockSideTruth m = e.solve_side(false, 100);
  EXPECT_TRUE(m.at_midline);
  EXPECT_DOUBLE_EQ(m.deflection_mm, 12.0);
  // 0 kPa rests at zero deflection.
  EXPECT_NEAR(e.solve_side(true, 0).deflection_mm, 0.0, 1e-7);
}

TEST(MockPhysics, TubeForceEqualsSpaForceAtEquilibrium) {
  MockConfig c;
  c.finger_truth = "lines";  // checked against the hand solution for linear fingers
  c.object = MockObject::kMedium;
  auto dp = configured(c);
  MockDriver& d = *dp;
  for (double p = 10; p <= 100; p += 30) {
    const MockSideTruth t = d.solve_side(true, p);
    const SpaLine line = d.model().line_at(p);
    EXPECT_TRUE(t.touching);
    EXPECT_NEAR(t.force_n, line.slope_n_per_mm * t.deflection_mm + line.intercept_n, 1e-6);
    EXPECT_NEAR(t.deformation_mm, t.deflection_mm - c.gap_mm, 1e-12);
  }
}

TEST(MockPhysics, PerSideScaleMakesAnAsymmetricGripper) {
  MockConfig c;
  c.finger_truth = "lines";  // checked against the hand solution for linear fingers
  c.object = MockObject::kSpring;
  c.left_force_scale = 1.2;
  auto dp = configured(c);
  MockDriver& d = *dp;
  const MockSideTruth l = d.solve_side(true, 60), r = d.solve_side(false, 60);
  const SpaLine line = d.model().line_at(60);
  EXPECT_GT(l.deflection_mm, r.deflection_mm);
  EXPECT_NEAR(l.force_n, 1.2 * (line.slope_n_per_mm * l.deflection_mm + line.intercept_n), 1e-6);
  EXPECT_NEAR(r.force_n, line.slope_n_per_mm * r.deflection_mm + line.intercept_n, 1e-6);
}

TEST(MockPhysics, GroundTruthGeometry) {
  MockConfig c;
  c.time_scale = 50;
  c.object_width_mm = 21.0;
  c.gap_mm = 1.4;
  MockDriver d(c);
  ASSERT_TRUE(d.configure().ok);
  ASSERT_TRUE(d.activate().ok);
  MockTruth t = d.truth();
  EXPECT_NEAR(t.rest_tip_distance_mm, 23.8, 1e-12);
  EXPECT_NEAR(t.tip_distance_mm, 23.8, 1e-6);
  EXPECT_NEAR(t.left.tip_mm[2], 190.0, 1e-9);
  EXPECT_NEAR(t.right.edge_mm[0] - t.left.edge_mm[0], 21.0, 1e-9);
  ASSERT_TRUE(d.set_pressure_kpa(test_key(), 50).ok);
  d.sleep_for_s(3.0);
  t = d.truth();
  EXPECT_NEAR(t.tip_distance_mm,
              t.rest_tip_distance_mm - t.left.deflection_mm - t.right.deflection_mm, 1e-9);
  EXPECT_GT(t.left.deformation_mm, 0.5);
}

TEST(MockRig, LoadCellReadsTheSpaLineAndZeroBeyondReach) {
  MockConfig c;
  c.finger_truth = "lines";  // checked against the hand solution for linear fingers
  c.time_scale = 100;
  c.object = MockObject::kNone;
  c.load_cell_noise_n = 0.0;
  MockDriver d(c);
  ASSERT_TRUE(d.configure().ok);
  ASSERT_TRUE(d.activate().ok);
  ASSERT_TRUE(d.set_pressure_kpa(test_key(), 10).ok);
  d.sleep_for_s(5.0);
  const SpaLine l = d.model().line_at(10);
  ASSERT_TRUE(d.rig_move_to_mm(test_key(), 2.0).ok);
  Result<double> f = d.rig_read_force_n();
  ASSERT_TRUE(f.ok());
  const double p = d.truth().true_pressure_kpa;
  EXPECT_NEAR(f.value, l.slope_n_per_mm * 2.0 + l.intercept_n, 0.0005 + 0.03 * std::abs(p - 10));
  ASSERT_TRUE(
      d.rig_move_to_mm(test_key(), 9.0).ok);  // beyond the free deflection (~6 mm) at 10 kPa
  f = d.rig_read_force_n();
  ASSERT_TRUE(f.ok());
  EXPECT_DOUBLE_EQ(f.value, 0.0);
  EXPECT_EQ(d.rig_move_to_mm(test_key(), 11.0).reason, "RIG_OUT_OF_RANGE");
}
