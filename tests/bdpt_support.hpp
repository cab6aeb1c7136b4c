#pragma once
// Helpers of the bidirectional tests (test_bdpt.cpp): region and block means whose standard errors
// come from independent replicas, not from per-pixel variances, because bdpt's splats make pixels
// correlated (one light subpath lands in several pixels), and Welch's t-test between two such
// estimates.
#include <cmath>
#include <vector>
#include "support.hpp"

namespace rendeq::test {

// The regularized incomplete beta function I_x(a, b) by its continued fraction (modified Lentz)
// [Press et al., "Numerical Recipes", 3rd ed., sec. 6.4, betai/betacf].
inline double incomplete_beta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  if (x > (a + 1) / (a + b + 2)) return 1 - incomplete_beta(b, a, 1 - x);
  const double lbeta = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  const double front = std::exp(std::log(x) * a + std::log(1 - x) * b + lbeta) / a;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  d = 1 / (std::fabs(d) < 1e-300 ? 1e-300 : d);
  double f = d;
  for (int m = 1; m < 300; ++m) {
    for (int k = 0; k < 2; ++k) {
      const double num = k == 0 ? m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m))
                                : -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
      d = 1 + num * d;
      d = 1 / (std::fabs(d) < 1e-300 ? 1e-300 : d);
      c = 1 + num / c;
      if (std::fabs(c) < 1e-300) c = 1e-300;
      f *= c * d;
    }
  }
  return front * f;
}
// Two-sided p-value of Student's t with nu degrees of freedom: I_{nu/(nu+t^2)}(nu/2, 1/2).
inline double t_two_sided_p(double t, double nu) { return incomplete_beta(nu / 2, 0.5, nu / (nu + t * t)); }

// Per block and channel: the mean over R independent renders' 2R replicas (the even and odd
// samples, math/rng.hpp), its standard error from the replicas' spread, 2R - 1 degrees of freedom.
struct ReplicaBlocks {
  int nbx = 0, nby = 0, block = 0;
  double dof = 0;
  std::vector<double> mean, se;  // index (by * nbx + bx) * 3 + c
};
// `bdpt`: the kernel of bdpt and lighttrace (null: the product's; bdpt_variants.hpp).
inline ReplicaBlocks replica_blocks(const Scene& scene, RenderSettings st, int R, int block, PathKernel bdpt = nullptr) {
  const int W = scene.camera.width, H = scene.camera.height;
  ReplicaBlocks rb;
  rb.block = block, rb.nbx = (W + block - 1) / block, rb.nby = (H + block - 1) / block;
  const std::size_t nb = std::size_t(rb.nbx) * rb.nby * 3;
  std::vector<std::vector<double>> reps;
  const std::uint64_t seed = st.seed;
  for (int r = 0; r < R; ++r) {
    st.seed = seed + 0x9E3779B97F4A7C15ULL * std::uint64_t(r);
    const RenderResult one = render(scene, st, bdpt);
    const int n = st.spp;
    std::vector<double> a(nb, 0.0), b(nb, 0.0), k(nb, 0.0);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const PixelSums& p = one.film.sums(std::size_t(y) * W + x);
        const std::size_t j = (std::size_t(y / block) * rb.nbx + std::size_t(x / block)) * 3;
        for (int c = 0; c < 3; ++c) {
          a[j + c] += from_fixed(p.s[c] - p.odd[c], Film::kValueBits) / double(n - n / 2);
          b[j + c] += from_fixed(p.odd[c], Film::kValueBits) / double(n / 2);
          k[j + c] += 1;
        }
      }
    for (std::size_t j = 0; j < nb; ++j) a[j] /= k[j], b[j] /= k[j];
    reps.push_back(std::move(a));
    reps.push_back(std::move(b));
  }
  const double m = double(reps.size());
  rb.dof = m - 1;
  rb.mean.assign(nb, 0.0);
  rb.se.assign(nb, 0.0);
  for (std::size_t j = 0; j < nb; ++j) {
    for (const auto& rep : reps) rb.mean[j] += rep[j] / m;
    double v = 0;
    for (const auto& rep : reps) v += (rep[j] - rb.mean[j]) * (rep[j] - rb.mean[j]);
    rb.se[j] = std::sqrt(v / (m - 1) / m);
  }
  return rb;
}

// Welch's t-test of every block and channel of a against b [Welch 1947; Satterthwaite 1946 for the
// degrees of freedom]: the smallest two-sided p-value and where.
struct WelchResult {
  double p_min = 1, t = 0;
  std::size_t where = 0;
  std::size_t tests = 0;
};
inline WelchResult welch_blocks(const ReplicaBlocks& a, const ReplicaBlocks& b) {
  WelchResult w;
  for (std::size_t j = 0; j < a.mean.size(); ++j) {
    const double va = a.se[j] * a.se[j], vb = b.se[j] * b.se[j];
    if (!(va + vb > 0)) continue;
    const double t = (a.mean[j] - b.mean[j]) / std::sqrt(va + vb);
    const double nu = (va + vb) * (va + vb) / (va * va / a.dof + vb * vb / b.dof);
    const double p = t_two_sided_p(t, nu);
    ++w.tests;
    if (p < w.p_min) w = WelchResult{p, t, j, w.tests};
  }
  return w;
}

}  // namespace rendeq::test
