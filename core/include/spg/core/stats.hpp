#pragma once
// Small statistics helpers used by the SPA fit (pure, no dependencies beyond std).
namespace spg {

/// Regularized incomplete beta function I_x(a, b), a, b > 0, 0 <= x <= 1 (continued fraction).
/// Throws InvalidArgument ("INVALID_ARGUMENT") outside the domain.
double regularized_incomplete_beta(double x, double a, double b);

/// Cumulative distribution of Student's t with dof > 0 degrees of freedom.
double student_t_cdf(double t, double dof);

/// Quantile of Student's t: the t with cdf(t) = p, 0 < p < 1, dof > 0 (bisection on the cdf,
/// accurate to ~1e-10). E.g. student_t_quantile(0.975, 10) = 2.228.
double student_t_quantile(double p, double dof);

}  // namespace spg
