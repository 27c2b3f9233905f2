// Student-t quantiles against textbook table values (two-sided 95 % and 99 %).
#include <gtest/gtest.h>

#include <cmath>

#include "spg/core/error.hpp"
#include "spg/core/stats.hpp"

namespace spg {

TEST(Stats, StudentTQuantileMatchesTextbookTable) {
  struct Row {
    double p, dof, t;
  };
  // Standard t table (e.g. any statistics textbook appendix), 3 decimals.
  const Row rows[] = {{0.975, 1, 12.706}, {0.975, 2, 4.303},  {0.975, 5, 2.571},
                      {0.975, 10, 2.228}, {0.975, 30, 2.042}, {0.975, 120, 1.980},
                      {0.995, 10, 3.169}, {0.95, 20, 1.725},  {0.9, 4, 1.533}};
  for (const auto& r : rows) {
    const double t = student_t_quantile(r.p, r.dof);
    std::printf("t(%.3f, %g) = %.4f (table %.3f)\n", r.p, r.dof, t, r.t);
    EXPECT_NEAR(t, r.t, 0.0015) << "p=" << r.p << " dof=" << r.dof;
    EXPECT_NEAR(student_t_quantile(1.0 - r.p, r.dof), -r.t, 0.0015);
  }
  // Large dof tends to the normal quantile 1.95996.
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), 1.95996, 1e-4);
}

TEST(Stats, CdfIsInverseOfQuantileAndKnownClosedForms) {
  // dof 1 is Cauchy: cdf(t) = 1/2 + atan(t)/pi.
  for (double t : {-3.0, -0.5, 0.0, 0.7, 4.0}) {
    EXPECT_NEAR(student_t_cdf(t, 1.0), 0.5 + std::atan(t) / M_PI, 1e-12);
  }
  // dof 2: cdf(t) = 1/2 + t / (2 sqrt(2 + t^2)).
  for (double t : {-2.0, 0.3, 5.0}) {
    EXPECT_NEAR(student_t_cdf(t, 2.0), 0.5 + t / (2.0 * std::sqrt(2.0 + t * t)), 1e-12);
  }
  EXPECT_NEAR(student_t_cdf(student_t_quantile(0.8, 7.0), 7.0), 0.8, 1e-9);
  // I_x(1, 1) = x; I_x(a, 1) = x^a.
  EXPECT_NEAR(regularized_incomplete_beta(0.3, 1.0, 1.0), 0.3, 1e-12);
  EXPECT_NEAR(regularized_incomplete_beta(0.6, 3.0, 1.0), 0.216, 1e-12);
}

TEST(Stats, BadArgumentsThrow) {
  EXPECT_THROW(student_t_quantile(0.0, 5), InvalidArgument);
  EXPECT_THROW(student_t_quantile(1.0, 5), InvalidArgument);
  EXPECT_THROW(student_t_quantile(0.5, 0), InvalidArgument);
  EXPECT_THROW(student_t_quantile(NAN, 5), InvalidArgument);
  EXPECT_THROW(student_t_cdf(NAN, 5), InvalidArgument);
  EXPECT_THROW(regularized_incomplete_beta(1.5, 1, 1), InvalidArgument);
}

}  // namespace spg
