// Distribution functions of the statistical tests (include/rendeq/bsdf/test_stats.hpp).
#include "rendeq/bsdf/test_stats.hpp"
#include <algorithm>
#include <cmath>
#include <limits>

namespace rendeq::bsdftest {

namespace {
constexpr int kMaxIter = 100000;
constexpr double kEps = 1e-15;
constexpr double kFpMin = std::numeric_limits<double>::min() / kEps;

// Series for P(a, x), good for x < a + 1 [Press et al., Numerical Recipes in C, 2nd ed., sec. 6.2, gser].
double gamma_p_series(double a, double x) {
  double ap = a, del = 1.0 / a, sum = del;
  for (int n = 0; n < kMaxIter; ++n) {
    ap += 1.0;
    del *= x / ap;
    sum += del;
    if (std::fabs(del) < std::fabs(sum) * kEps) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction for Q(a, x) by the modified Lentz method, good for x >= a + 1
// [Press et al., Numerical Recipes in C, 2nd ed., sec. 6.2, gcf].
double gamma_q_fraction(double a, double x) {
  double b = x + 1.0 - a, c = 1.0 / kFpMin, d = 1.0 / b, h = d;
  for (int i = 1; i < kMaxIter; ++i) {
    double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < kFpMin) d = kFpMin;
    c = b + an / c;
    if (std::fabs(c) < kFpMin) c = kFpMin;
    d = 1.0 / d;
    double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < kEps) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}
}  // namespace

double gamma_q(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return 1.0;
  if (std::isinf(x)) return 0.0;
  // Choice of series or continued fraction [Press et al., Numerical Recipes in C, 2nd ed., sec. 6.2, gammq].
  return x < a + 1.0 ? 1.0 - gamma_p_series(a, x) : gamma_q_fraction(a, x);
}

double chi2_sf(double chi2, double dof) {
  // P(X >= chi2) for X ~ chi-square(dof) is Q(dof/2, chi2/2) [Press et al., NR in C, 2nd ed., eq. 6.2.18].
  if (dof <= 0.0) return 1.0;
  return gamma_q(0.5 * dof, 0.5 * std::max(chi2, 0.0));
}

double chi2_upper_quantile(double p, double dof) {
  // chi2_sf falls from 1 at 0 to 0 at infinity: bisection on [0, hi], hi doubled until past p.
  if (!(p > 0.0)) return std::numeric_limits<double>::infinity();
  if (!(p < 1.0) || !(dof > 0.0)) return 0.0;
  double lo = 0.0, hi = std::max(1.0, dof);
  while (chi2_sf(hi, dof) > p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    double mid = 0.5 * (lo + hi);
    if (chi2_sf(mid, dof) > p) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

double normal_upper_quantile(double p) {
  // z with P(Z > z) = p = erfc(z/sqrt 2)/2 [Abramowitz & Stegun 26.2.29], solved by bisection.
  if (!(p > 0.0)) return std::numeric_limits<double>::infinity();
  if (!(p < 1.0)) return -std::numeric_limits<double>::infinity();
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(mid / std::sqrt(2.0)) > p) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

double normal_two_sided_quantile(double p) { return normal_upper_quantile(0.5 * p); }

double sidak_level(double alpha, std::size_t tests) {
  // Per-test level that keeps the family-wise error at alpha for independent tests
  // [Sidak 1967, "Rectangular confidence regions for the means of multivariate normal distributions"].
  if (tests == 0) return alpha;
  return -std::expm1(std::log1p(-alpha) / double(tests));
}

}  // namespace rendeq::bsdftest
