#include "spg/core/stats.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "spg/core/error.hpp"

namespace spg {
namespace {

// Continued fraction for the incomplete beta (modified Lentz), valid for x < (a+1)/(a+b+2).
double beta_cf(double x, double a, double b) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-15;
  const double qab = a + b;
  const double qap = a + 1.0;
  const double qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) {
    d = kTiny;
  }
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 500; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) {
      d = kTiny;
    }
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) {
      c = kTiny;
    }
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) {
      d = kTiny;
    }
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) {
      c = kTiny;
    }
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < kEps) {
      break;
    }
  }
  return h;
}

}  // namespace

double regularized_incomplete_beta(double x, double a, double b) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0) || !(x <= 1.0) || !std::isfinite(a) ||
      !std::isfinite(b)) {
    throw InvalidArgument("INVALID_ARGUMENT",
                          "regularized_incomplete_beta: need a > 0, b > 0, 0 <= x <= 1");
  }
  if (x == 0.0) {
    return 0.0;
  }
  if (x == 1.0) {
    return 1.0;
  }
  const double ln_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(ln_front);
  if (x < (a + 1.0) / (a + b + 2.0)) {
    return front * beta_cf(x, a, b) / a;
  }
  return 1.0 - front * beta_cf(1.0 - x, b, a) / b;
}

double student_t_cdf(double t, double dof) {
  if (!(dof > 0.0) || std::isnan(t) || !std::isfinite(dof)) {
    throw InvalidArgument("INVALID_ARGUMENT", "student_t_cdf: need finite dof > 0 and t not NaN");
  }
  if (std::isinf(t)) {
    return t > 0 ? 1.0 : 0.0;
  }
  const double x = dof / (dof + t * t);
  const double tail = 0.5 * regularized_incomplete_beta(x, 0.5 * dof, 0.5);
  return t > 0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double dof) {
  if (!(p > 0.0) || !(p < 1.0) || !(dof > 0.0) || !std::isfinite(dof)) {
    throw InvalidArgument("INVALID_ARGUMENT",
                          "student_t_quantile: need 0 < p < 1 and finite dof > 0, got p=" +
                              std::to_string(p) + " dof=" + std::to_string(dof));
  }
  if (p == 0.5) {
    return 0.0;
  }
  if (p < 0.5) {
    return -student_t_quantile(1.0 - p, dof);
  }
  // Bracket [0, hi] with cdf(hi) >= p, then bisect.
  double lo = 0.0;
  double hi = 1.0;
  while (student_t_cdf(hi, dof) < p) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e12) {
      return std::numeric_limits<double>::infinity();
    }
  }
  for (int i = 0; i < 200 && hi - lo > 1e-12 * (1.0 + hi); ++i) {
    const double mid = 0.5 * (lo + hi);
    if (student_t_cdf(mid, dof) < p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace spg
