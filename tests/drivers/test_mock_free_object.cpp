// The mock's free object (issue 11, section 1): with unequal fingers the object slides until the
// two contact forces balance. Checked against a hand-solved linear case, against the held object,
// and in the driver's dynamic truth (creep and hysteresis on).
#include <gtest/gtest.h>

#include <cmath>

#include "mock_fixture.hpp"
#include "procedure_shim.hpp"
#include "spg/drivers/mock.hpp"

using namespace spg;
using namespace spg::drivers;

using spg::test::configured;

namespace {

MockConfig spring_gripper(double left_scale, bool free_object) {
  MockConfig c;
  c.finger_truth = "lines";  // linear fingers: the equilibrium has a closed form
  c.object = MockObject::kSpring;
  c.spring_stiffness_n_per_mm = 0.4;
  c.gap_mm = 1.5;
  c.left_force_scale = left_scale;
  c.object_free = free_object;
  return c;
}

}  // namespace

// Linear fingers F_L = c (a d_L + b), F_R = a d_R + b on a spring F = k delta, the object shifted
// by s: d_L = G + s + delta_L, d_R = G - s + delta_R. Equal forces on a linear spring mean
// delta_L = delta_R = delta, so
//   (k - a) delta + a s = a G + b            (right)
//   (k - c a) delta - c a s = c (a G + b)    (left),
// two linear equations solved here by Cramer's rule.
TEST(MockFreeObject, UnequalFingersBalanceAtTheHandSolvedShift) {
  const double c = 1.2, k = 0.4, g = 1.5;
  auto dp = configured(spring_gripper(c, true));
  for (double p : {20.0, 60.0, 100.0}) {
    const SpaLine line = dp->model().line_at(p);
    const double a = line.slope_n_per_mm, b = line.intercept_n;
    const double m11 = k - a, m12 = a, r1 = a * g + b;
    const double m21 = k - c * a, m22 = -c * a, r2 = c * (a * g + b);
    const double det = m11 * m22 - m12 * m21;
    const double delta = (r1 * m22 - m12 * r2) / det;
    const double shift = (m11 * r2 - m21 * r1) / det;
    const MockSideTruth l = dp->solve_side(true, p), r = dp->solve_side(false, p);
    std::cout << "  P " << p << " kPa: hand shift " << shift << " mm, delta " << delta
              << " mm; mock gaps " << l.gap_mm << " / " << r.gap_mm << " mm, forces " << l.force_n
              << " / " << r.force_n << " N\n";
    ASSERT_TRUE(l.touching && r.touching);
    EXPECT_GT(shift, 0.0);  // the stronger left finger pushes the object toward the right one
    EXPECT_NEAR(l.gap_mm, g + shift, 1e-7);
    EXPECT_NEAR(r.gap_mm, g - shift, 1e-7);
    EXPECT_NEAR(l.deformation_mm, delta, 1e-7);
    EXPECT_NEAR(r.deformation_mm, delta, 1e-7);
    EXPECT_NEAR(l.force_n, k * delta, 1e-7);
    EXPECT_NEAR(r.force_n, k * delta, 1e-7);
    EXPECT_NEAR(l.deflection_mm, g + shift + delta, 1e-7);
    EXPECT_NEAR(r.deflection_mm, g - shift + delta, 1e-7);
  }
}

// Held at the centre (object_free false) each side squeezes the object on its own: the stronger
// finger presses harder and deforms it more, from the same gap.
TEST(MockFreeObject, AHeldObjectFeelsUnequalForces) {
  auto dp = configured(spring_gripper(1.2, false));
  const MockSideTruth l = dp->solve_side(true, 60), r = dp->solve_side(false, 60);
  EXPECT_EQ(l.gap_mm, 1.5);
  EXPECT_EQ(r.gap_mm, 1.5);
  EXPECT_GT(l.force_n, r.force_n * 1.05);
  EXPECT_GT(l.deformation_mm, r.deformation_mm);
}

// Equal fingers: the free object stays at the centre, and its truth is the held object's bit for
// bit (the default configuration, finger surface and medium tube, at several pressures).
TEST(MockFreeObject, EqualFingersLeaveTheObjectWhereItIs) {
  MockConfig free_cfg;
  MockConfig held_cfg;
  held_cfg.object_free = false;
  auto f = configured(free_cfg);
  auto h = configured(held_cfg);
  for (double p : {0.0, 5.0, 30.0, 70.0, 100.0}) {
    for (bool left : {true, false}) {
      const MockSideTruth a = f->solve_side(left, p), b = h->solve_side(left, p);
      EXPECT_EQ(a.deflection_mm, b.deflection_mm) << p;
      EXPECT_EQ(a.force_n, b.force_n) << p;
      EXPECT_EQ(a.gap_mm, b.gap_mm) << p;
      EXPECT_EQ(a.tip_mm, b.tip_mm) << p;
      EXPECT_EQ(a.edge_mm, b.edge_mm) << p;
    }
  }
}

// In the running driver (finger surface, medium tube, creep and hysteresis on, left 15 %
// stronger): the forces balance, the shift is reported, and the geometry is consistent: each
// touching tip sits on the object's deformed surface, and the object's two surfaces are its
// width minus both deformations apart.
TEST(MockFreeObject, DriverTruthBalancesAndTheTipsSitOnTheShiftedObject) {
  MockConfig c;
  c.clock = MockClockMode::kStepped;
  c.time_scale = 50.0;
  c.left_force_scale = 1.15;
  MockDriver d(c);
  ASSERT_TRUE(d.configure().ok);
  ASSERT_TRUE(d.activate().ok);
  for (double p : {40.0, 80.0, 50.0}) {  // loading, then unloading (hysteresis)
    ASSERT_TRUE(d.set_pressure_kpa(test_key(), p).ok);
    d.sleep_for_s(3.0);
    const MockTruth t = d.truth();
    std::cout << "  P " << p << " kPa: shift " << t.object_shift_mm << " mm, forces "
              << t.left.force_n << " / " << t.right.force_n << " N, deformations "
              << t.left.deformation_mm << " / " << t.right.deformation_mm << " mm\n";
    ASSERT_TRUE(t.left.touching && t.right.touching);
    EXPECT_GT(t.object_shift_mm, 0.0);
    EXPECT_NEAR(t.left.force_n, t.right.force_n, 1e-6);
    EXPECT_NEAR(t.left.gap_mm - t.right.gap_mm, 2.0 * t.object_shift_mm, 1e-9);
    EXPECT_NEAR(cv::norm(t.left.tip_mm - t.left.edge_mm), 0.0, 1e-9);
    EXPECT_NEAR(cv::norm(t.right.tip_mm - t.right.edge_mm), 0.0, 1e-9);
    EXPECT_NEAR(cv::norm(t.right.edge_mm - t.left.edge_mm),
                c.object_width_mm - t.left.deformation_mm - t.right.deformation_mm, 1e-9);
  }
  ASSERT_TRUE(d.vent(test_key()).ok);
  d.sleep_for_s(5.0);
  const MockTruth rest = d.truth();
  EXPECT_FALSE(rest.left.touching || rest.right.touching);
  EXPECT_EQ(rest.object_shift_mm, 0.0);  // released, it is back at the centre (docs/drivers.md)
}
