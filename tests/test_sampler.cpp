// The samplers (math/rng.hpp, math/sobol.hpp): the net property of every stream, uniformity of the
// scramble, independence between slots, bounces, pixels and replicas, and a broken variant caught.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>
#include "rendeq/math/rng.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {

// The points of one 2D slot of one bounce of one pixel for the samples of one replica:
// sample indices replica, replica + 2, replica + 4, ...
std::vector<Vec2> stream2(std::uint64_t seed, std::uint64_t pixel, std::uint32_t bounce, Dim d, int replica,
                          std::uint64_t first, int n) {
  std::vector<Vec2> pts;
  for (int k = 0; k < n; ++k) {
    BounceSampler s(SamplerKind::kSobol, seed, pixel, (first + std::uint64_t(k)) * kReplicas + replica, bounce);
    pts.push_back(s.get2(d));
  }
  return pts;
}

// Every elementary interval of area 2^-m holds exactly one of the 2^m points: a (0,m,2)-net in base 2
// [Niederreiter 1992, def. 4.1].
bool is_net(const std::vector<Vec2>& pts, int m) {
  const std::size_t n = std::size_t(1) << m;
  if (pts.size() != n) return false;
  for (int a = 0; a <= m; ++a) {
    const int b = m - a;
    std::vector<int> count(n, 0);
    for (const Vec2& p : pts) {
      std::size_t i = std::size_t(p.x * float(1 << a)), j = std::size_t(p.y * float(1 << b));
      if (++count[(i << b) | j] > 1) return false;
    }
  }
  return true;
}

// Upper quantile of the chi-square distribution (the BRDF tester's, bsdf/test_stats.hpp).
double chi2_quantile(double df, double alpha) { return bsdftest::chi2_upper_quantile(alpha, df); }

}  // namespace

TEST_CASE("sobol: every 2D slot of every bounce and replica is a (0,m,2)-net at each power of two", "[sampler][sanitize]") {
  int nets = 0;
  for (std::uint64_t seed : {0ull, 7ull})
    for (std::uint64_t pixel : {0ull, 12345ull})
      for (std::uint32_t bounce : {0u, 3u})
        for (Dim d : {kDimFilmX, kDimLightU, kDimBsdfU})
          for (int replica = 0; replica < kReplicas; ++replica)
            for (int m = 0; m <= 10; m += 2) {
              // The first 2^m points and an aligned later block (a pass that starts at 2^m * 3).
              CHECK(is_net(stream2(seed, pixel, bounce, d, replica, 0, 1 << m), m));
              CHECK(is_net(stream2(seed, pixel, bounce, d, replica, std::uint64_t(3) << m, 1 << m), m));
              nets += 2;
            }
  CHECK(nets == 2 * 2 * 2 * 3 * 2 * 6 * 2);
}

TEST_CASE("sobol: the dimension-1 tables equal the direction-number recurrence", "[sampler][sanitize]") {
  for (std::uint32_t i = 0; i < (1u << 16); ++i) REQUIRE(sobol::sobol_dim1_reversed(i) == sobol::reverse_bits(sobol::sobol_dim1(i)));
  for (std::uint32_t i : {0x12345678u, 0xffffffffu, 0x80000001u})
    CHECK(sobol::sobol_dim1_reversed(i) == sobol::reverse_bits(sobol::sobol_dim1(i)));
  // The first points of dimension 1 [Joe & Kuo 2008]: 0, 1/2, 3/4, 1/4.
  CHECK(sobol::sobol_dim1(1) == 0x80000000u);
  CHECK(sobol::sobol_dim1(2) == 0xC0000000u);
  CHECK(sobol::sobol_dim1(3) == 0x40000000u);
}

TEST_CASE("sobol: the light pick and the lobe together form a (0,m,2)-net", "[sampler][sanitize]") {
  for (int m : {2, 5, 8}) {
    std::vector<Vec2> pts;
    for (int k = 0; k < (1 << m); ++k) {
      BounceSampler s(SamplerKind::kSobol, 9, 31, std::uint64_t(k) * kReplicas, 1);
      pts.push_back(Vec2(s.get(kDimLightPick), s.get(kDimLobe)));
    }
    CHECK(is_net(pts, m));
  }
}

TEST_CASE("sobol: every 1D slot is stratified at each power of two", "[sampler][sanitize]") {
  for (Dim d : {kDimLightPick, kDimLobe, kDimRoulette})
    for (int m : {1, 4, 9}) {
      std::vector<int> count(std::size_t(1) << m, 0);
      for (int k = 0; k < (1 << m); ++k) {
        BounceSampler s(SamplerKind::kSobol, 5, 77, std::uint64_t(k) * kReplicas + 1, 2);
        ++count[std::size_t(s.get(d) * float(1 << m))];
      }
      for (int c : count) CHECK(c == 1);
    }
}

TEST_CASE("sobol: the scramble makes each point uniform (chi-square over pixels)", "[sampler]") {
  // The point of sample 5 of slot BsdfU, bounce 1, over 64 k pixels: uniform on an 8x8 grid.
  // Significance 0.01, Sidak-corrected over the 2 slots tested.
  const int k = 8, n = 1 << 16;
  const double crit = chi2_quantile(k * k - 1, sidak(0.01, 2));
  for (Dim d : {kDimFilmX, kDimBsdfU}) {
    std::vector<double> cell(k * k, 0.0);
    for (int p = 0; p < n; ++p) {
      Vec2 u = BounceSampler(SamplerKind::kSobol, 3, std::uint64_t(p), 5, 1).get2(d);
      cell[std::size_t(int(u.x * k) * k + int(u.y * k))] += 1;
    }
    double chi2 = 0, e = double(n) / (k * k);
    for (double c : cell) chi2 += (c - e) * (c - e) / e;
    INFO("slot " << d << " chi2 " << chi2 << " critical " << crit);
    CHECK(chi2 < crit);
  }
}

namespace {
// Chi-square statistic of n pairs (a, b) against the uniform distribution on a k x k grid;
// k^2 - 1 degrees of freedom [Pearson 1900].
double uniform_chi2(const std::vector<float>& a, const std::vector<float>& b, int k) {
  std::vector<double> cell(std::size_t(k * k), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    cell[std::size_t(std::min(k - 1, int(a[i] * float(k))) * k + std::min(k - 1, int(b[i] * float(k))))] += 1;
  const double e = double(a.size()) / double(k * k);
  double chi2 = 0;
  for (double c : cell) chi2 += (c - e) * (c - e) / e;
  return chi2;
}
}  // namespace

TEST_CASE("sobol: slots, bounces, pixels and replicas are independent streams", "[sampler]") {
  // Two streams' values at the same sample index, over 64 k pixels (independent scrambles, so the
  // pairs are i.i.d. under independence): a chi-square test of the joint against the uniform
  // distribution on a 16x16 grid, significance 0.01, Sidak-corrected over the pairs and indices.
  // (Over the samples of one pixel the pairs are not i.i.d.: both streams are nested permutations of
  // the same index, and the statistic's null distribution is wider than chi-square's.) Identical or
  // mirrored streams (the correlated-PCG-streams bug of an earlier version) give chi2 in the thousands.
  const int n = 1 << 16, k = 16;
  struct Pair {
    const char* what;
    std::uint64_t pix_b;
    std::uint32_t bounce_a, bounce_b;
    Dim da, db;
    int replica_b;
  };
  const Pair pairs[] = {{"x of two slots", 0, 0, 0, kDimLightU, kDimBsdfU, 0},
                        {"1D slots", 0, 0, 0, kDimLightPick, kDimRoulette, 0},
                        {"bounce 0 and 1", 0, 0, 1, kDimBsdfU, kDimBsdfU, 0},
                        {"bounce 1 and 9", 0, 1, 9, kDimLightU, kDimLightU, 0},
                        {"pixel and next", 1, 0, 0, kDimFilmX, kDimFilmX, 0},
                        {"replicas", 0, 0, 0, kDimBsdfU, kDimBsdfU, 1}};
  const std::uint64_t indices[] = {0, 5, 1000};
  const double crit = chi2_quantile(k * k - 1, sidak(0.01, double(std::size(pairs) * std::size(indices))));
  for (const Pair& p : pairs)
    for (std::uint64_t idx : indices) {
      std::vector<float> a, b;
      for (int q = 0; q < n; ++q) {
        const std::uint64_t pixel = 2 * std::uint64_t(q);  // pairs (pixel, pixel + 1) stay disjoint
        const std::uint64_t s = idx * kReplicas;
        BounceSampler sa(SamplerKind::kSobol, 11, pixel, s, p.bounce_a);
        BounceSampler sb(SamplerKind::kSobol, 11, pixel + p.pix_b, s + std::uint64_t(p.replica_b), p.bounce_b);
        const bool one_d = p.da == kDimLightPick;
        a.push_back(one_d ? sa.get(p.da) : sa.get2(p.da).x);
        b.push_back(one_d ? sb.get(p.db) : sb.get2(p.db).x);
      }
      double chi2 = uniform_chi2(a, b, k);
      INFO(p.what << ", index " << idx << ": chi2 " << chi2 << ", critical " << crit);
      CHECK(chi2 < crit);
    }
}

TEST_CASE("sobol: the independence test catches streams that share a scramble", "[sampler]") {
  // Broken variant, over 64 k pixels with random seeds: two streams with the same seeds (as if the
  // bounce or the slot were left out of the hash), read at the same index and at the next one.
  const int n = 1 << 16, k = 16;
  pcg32 rng(2024);
  std::vector<float> a, b, c;
  for (int q = 0; q < n; ++q) {
    sobol::StreamSeeds same{rng(), rng(), rng()};
    std::uint32_t x, y;
    sobol::point2(5, same, x, y);
    a.push_back(sobol::bits_to_unit(x));
    b.push_back(sobol::bits_to_unit(x));
    sobol::point2(4, same, x, y);  // indices 4 and 5: one aligned pair, so never in the same half
    c.push_back(sobol::bits_to_unit(x));
  }
  const double crit = chi2_quantile(k * k - 1, 0.01);
  CHECK(uniform_chi2(a, b, k) > crit);
  CHECK(uniform_chi2(a, c, k) > crit);
}

TEST_CASE("independent sampler: the same numbers as before (PCG32 per bounce)", "[sampler][sanitize]") {
  // The slots of one bounce are the first kDims outputs of one PCG32 generator.
  BounceSampler s(SamplerKind::kIndependent, 1, 2, 3, 4);
  std::uint64_t key = mix64(1 ^ mix64(2 * 0x9E3779B97F4A7C15ULL ^ mix64(3 + 0x632BE59BD9B4E019ULL)));
  key = mix64(key ^ (0xD1B54A32D192ED03ULL * 5));
  pcg32 rng(key);
  for (int d = 0; d < kDims; ++d) CHECK(s.get(Dim(d)) == to_unit_float(rng()));
}
