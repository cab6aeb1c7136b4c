#pragma once
// GGX's own microfacet pieces (bsdf/ggx.hpp): the distribution it shares with other BRDFs
// (TrowbridgeReitz, bsdf/microfacet.hpp), the exact Fresnel term of a conductor and the quadrature
// of its reference albedo.
#include <algorithm>
#include <cmath>
#include <complex>
#include "rendeq/bsdf/microfacet.hpp"
#include "rendeq/math/vec.hpp"

namespace rendeq {

using GgxMicrofacets = TrowbridgeReitz;

// The exact unpolarised Fresnel reflectance of a conductor of complex index eta + i k (relative to the
// outside) for light at cos(theta_i) = c in [0, 1]: Snell's law and the Fresnel equations with complex
// eta, R = (|r_par|^2 + |r_perp|^2) / 2, r_par = (eta c - c_t) / (eta c + c_t), r_perp = (c - eta c_t) /
// (c + eta c_t), c_t = sqrt(1 - sin^2(theta_i) / eta^2) [pbrt-v4, sec. 9.3.6, FrComplex, eq. 9.4-9.5 with
// complex eta; Born & Wolf, "Principles of Optics", sec. 14.2]. At normal incidence R = ((n - 1)^2 + k^2) /
// ((n + 1)^2 + k^2); R -> 1 at grazing incidence.
inline double fresnel_conductor(double c, double eta, double k) {
  using C = std::complex<double>;
  c = std::clamp(c, 0.0, 1.0);
  const C e(eta, k);
  const double sin2_i = 1.0 - c * c;
  const C sin2_t = sin2_i / (e * e), ct = std::sqrt(C(1.0) - sin2_t);
  const C r_par = (e * c - ct) / (e * c + ct), r_perp = (c - e * ct) / (c + e * ct);
  return 0.5 * (std::norm(r_par) + std::norm(r_perp));
}

// B(mu_o) of Ggx::reference_albedo: the integral of (1 - wo.h)^5 mu_i / (2 pi (mu_o + mu_i)) over the
// hemisphere of wi, by tensor 8-point Gauss-Legendre [Abramowitz & Stegun, table 25.4] on 8 equal
// pieces of phi in [0, pi] (twice: the integrand is even in phi) and pieces of mu_i that double in
// length from mu_o / 16 (the integrand's scale near mu_i = 0 is mu_o). Relative error < 1e-7 against
// adaptive quadrature at every tested angle (tests/test_bsdf_broken.cpp).
inline double ggx_albedo_b(double mu_o) {
  static constexpr double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static constexpr double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  const double sin_o = std::sqrt(std::max(0.0, 1.0 - mu_o * mu_o));
  auto g = [&](double mu_i, double phi) {
    const double sin_i = std::sqrt(std::max(0.0, 1.0 - mu_i * mu_i));
    const double c = std::sqrt(std::max(0.0, 0.5 * (1.0 + sin_o * sin_i * std::cos(phi) + mu_o * mu_i)));
    const double m = 1.0 - c, m2 = m * m;
    return m2 * m2 * m * mu_i / (2.0 * M_PI * (mu_o + mu_i));
  };
  double sum = 0.0;
  for (double m0 = 0.0, m1 = mu_o / 16.0; m0 < 1.0; m0 = m1, m1 = std::min(1.0, 2.0 * m1))
    for (int p = 0; p < 8; ++p) {
      const double p0 = M_PI * p / 8.0, hp = M_PI / 16.0, cp = p0 + hp, hm = 0.5 * (m1 - m0), cm = 0.5 * (m0 + m1);
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) {
          const double xi = i < 4 ? -x[3 - i] : x[i - 4], wi = i < 4 ? w[3 - i] : w[i - 4];
          const double xj = j < 4 ? -x[3 - j] : x[j - 4], wj = j < 4 ? w[3 - j] : w[j - 4];
          sum += wi * wj * hm * hp * g(cm + hm * xi, cp + hp * xj);
        }
    }
  return 2.0 * sum;
}

}  // namespace rendeq
