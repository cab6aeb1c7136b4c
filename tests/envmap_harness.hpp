#pragma once
// Statistical test of environment-map samplers (EnvironmentMap::sample / pdf), shared by
// tests/test_envmap.cpp (the library's sampler must pass) and tests/test_envmap_broken.cpp
// (deliberately broken samplers must fail):
//  1. chi-square: sampled world directions, taken back into the map's frame (R^T) and its (u, v),
//     histogrammed on kRows x kCols cells of whole texels against the integral of pdf() over each
//     cell, int pdf(R w(u, v)) 2 pi^2 sin(pi v) du dv texel by texel (adaptive quadrature; within a
//     texel a correct pdf times sin theta is constant, so the expected counts are exact even for a
//     map whose texels differ by 10^5, where quadrature over world cells would miss the edges), cells
//     expecting fewer than 5 samples pooled (src/bsdftest's statistic);
//  2. mass: the sum of the cells' integrals, the integral of pdf() over the sphere, is 1;
//  3. consistency: each sample's pdf equals pdf() at its direction (relative kPdfTol), except at most
//     kEdgeFraction of the samples (a sample within float rounding of a texel edge may be looked up in
//     the neighbouring texel); nothing is NaN.
#include <pcg_random.hpp>
#include <functional>
#include <string>
#include <vector>
#include "rendeq/bsdf/testing.hpp"
#include "rendeq/scene/envmap.hpp"

namespace rendeq::envtest {

inline constexpr double kAlpha = 0.01;  // family-wise, Sidak-corrected over the library's cases
inline constexpr double kMassTol = 1e-4;
inline constexpr double kPdfTol = 1e-4;
inline constexpr double kEdgeFraction = 1e-4;
inline constexpr std::uint64_t kSamples = 200000;
inline constexpr int kRows = 16, kCols = 32;  // the test maps are 64 x 32: cells of 2 x 2 texels

struct Sampler {
  std::function<bool(Vec2 u, Vec3& w, float& pdf)> sample;
  std::function<float(const Vec3& w)> pdf;
};

inline Sampler library_sampler(const EnvironmentMap& m) {
  return {[&m](Vec2 u, Vec3& w, float& pdf) {
            Color L;
            return m.sample(u, w, L, pdf);
          },
          [&m](const Vec3& w) { return m.pdf(w); }};
}

struct Result {
  bsdftest::ChiSquare chi2;
  double mass = 0.0, mass_error = 0.0;
  std::uint64_t returned = 0, bad = 0, mismatched = 0;
  std::vector<std::string> failures;
  bool failed(const std::string& f) const {
    for (const auto& x : failures)
      if (x == f) return true;
    return false;
  }
  std::string summary() const {
    std::string s = "chi2 " + std::to_string(chi2.statistic) + " dof " + std::to_string(chi2.dof) + " p " +
                    std::to_string(chi2.p_value) + ", mass " + std::to_string(mass) + " +- " +
                    std::to_string(mass_error) + ", returned " + std::to_string(returned) + ", bad " +
                    std::to_string(bad) + ", pdf mismatches " + std::to_string(mismatched) + "; failed:";
    for (const auto& f : failures) s += " " + f;
    return s;
  }
};

// The map's size (W x H, multiples of kCols x kRows) and rotation R (map to world) place the cells.
inline Result run_case(const Sampler& s, int W, int H, const glm::mat3& R, double level, std::uint64_t seed,
                       std::uint64_t samples = kSamples) {
  Result r;
  bsdftest::Histogram h;
  h.rings = kRows, h.sectors = kCols;
  h.expected.assign(std::size_t(kRows) * kCols, 0.0);
  h.observed.assign(h.expected.size(), 0.0);
  const double n = double(samples), tol = 0.01 * std::sqrt(n / double(h.expected.size())) / n;
  const bsdftest::Density f = [&](double u, double v) {
    return double(s.pdf(R * EnvironmentMap::uv_to_direction(Vec2(float(u), float(v))))) * 2.0 * M_PI * M_PI *
           std::sin(M_PI * v);
  };
  const int tx = W / kCols, ty = H / kRows;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i)
      h.expected[std::size_t(j / ty) * kCols + std::size_t(i / tx)] += bsdftest::integrate_rect(
          f, double(i) / W, double(i + 1) / W, double(j) / H, double(j + 1) / H, tol / (tx * ty), 14, &h.quad_error);
  for (double e : h.expected) h.pdf_mass += e;
  pcg32 rng(seed, 0x2545f4914f6cdd1dull);
  for (std::uint64_t k = 0; k < samples; ++k) {
    const Vec2 u(bsdftest::next_float(rng), bsdftest::next_float(rng));
    Vec3 w;
    float pdf = 0.f;
    if (!s.sample(u, w, pdf)) {
      ++h.rejected;
      continue;
    }
    ++r.returned;
    if (!is_finite(w) || !std::isfinite(pdf) || !(pdf > 0.f) || std::fabs(glm::length(w) - 1.f) > 1e-5f) {
      ++r.bad;
      continue;
    }
    const double q = s.pdf(w);
    if (!(std::fabs(q - pdf) <= kPdfTol * pdf)) ++r.mismatched;
    const Vec2 uv = EnvironmentMap::direction_to_uv(glm::transpose(R) * w);
    const int row = std::clamp(int(uv.y * kRows), 0, kRows - 1), col = std::clamp(int(uv.x * kCols), 0, kCols - 1);
    h.observed[std::size_t(row) * kCols + std::size_t(col)] += 1.0;
  }
  h.samples = samples;
  r.chi2 = bsdftest::chi_square(h);
  r.mass = h.pdf_mass;
  r.mass_error = h.quad_error;
  if (!(r.chi2.p_value >= level)) r.failures.push_back("chi2");
  if (!(std::fabs(r.mass - 1.0) <= kMassTol + r.mass_error)) r.failures.push_back("mass");
  if (!(double(r.mismatched) <= kEdgeFraction * n)) r.failures.push_back("pdf");
  if (r.bad > 0) r.failures.push_back("nan");
  return r;
}

// The test maps (W x H = 64 x 32): smooth (a gradient times a wide bump), peaky (a dim constant, one
// texel 1e5 times brighter and a bright texel in the top row, at the pole).
inline Image smooth_map() {
  Image img(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const float u = (x + 0.5f) / 64.f, v = (y + 0.5f) / 32.f;
      const float bump = std::exp(-((u - 0.3f) * (u - 0.3f) + (v - 0.4f) * (v - 0.4f)) / 0.02f);
      img.at(x, y) = Color(0.2f + v, 0.5f + 0.4f * std::sin(6.28f * u), 1.f) * (0.3f + 3.f * bump);
    }
  return img;
}
inline Image peaky_map() {
  Image img(64, 32);
  for (Color& c : img.px) c = Color(0.01f);
  img.at(40, 9) = Color(1000.f, 900.f, 800.f);
  img.at(5, 0) = Color(30.f);
  return img;
}

}  // namespace rendeq::envtest
