#pragma once
// The distributions of the statistical tests (src/bsdftest/stats.cpp): the BRDF tester
// (bsdf/testing.hpp), the light-sampler tests and the image tests of the suite (tests/support.hpp)
// take their p-values, quantiles and Sidak levels from here.
#include <cstddef>

namespace rendeq::bsdftest {

// Regularized upper incomplete gamma Q(a, x) = 1 - P(a, x) [Press et al., Numerical Recipes, sec. 6.2].
double gamma_q(double a, double x);
// Upper tail of the chi-square distribution, P(X >= chi2).
double chi2_sf(double chi2, double dof);
// The x with P(X >= x) = p for X chi-square with dof degrees of freedom (chi2_sf inverted).
double chi2_upper_quantile(double p, double dof);
// z with P(Z > z) = p for a standard normal Z.
double normal_upper_quantile(double p);
// z with P(|Z| > z) = p for a standard normal Z (a two-sided threshold).
double normal_two_sided_quantile(double p);
// Sidak per-test level 1 - (1 - alpha)^(1/tests).
double sidak_level(double alpha, std::size_t tests);

}  // namespace rendeq::bsdftest
