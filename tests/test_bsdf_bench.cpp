// Not run by ctest (hidden): the cost of one sample() + eval_pdf() of GGX, the rough and smooth
// dielectric against Phong (issue 14: GGX at most 2x Phong), in ns per call pair, on a fixed set of
// directions. `rendeq_tests "[bench]"`; the numbers are quoted in docs/brdf-tests.md, "Results for
// the built-in BRDFs" as measured medians, not asserted here.
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include "rendeq/bsdf/list.hpp"
#include "rendeq/math/rng.hpp"

using namespace rendeq;

namespace {

template <class B> double ns_per_pair(const B& b, int n) {
  pcg32 rng(7);
  std::vector<Vec3> wo(1024);
  std::vector<Vec2> u(1024);
  std::vector<float> ul(1024);
  for (int i = 0; i < 1024; ++i) {
    const float c = 0.05f + 0.95f * to_unit_float(rng()), p = 6.2831853f * to_unit_float(rng()), s = std::sqrt(1.f - c * c);
    wo[i] = Vec3(s * std::cos(p), s * std::sin(p), c);
    u[i] = Vec2(to_unit_float(rng()), to_unit_float(rng()));
    ul[i] = to_unit_float(rng());
  }
  float sink = 0.f;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) {
    const int i = k & 1023;
    const BsdfSample s = b.sample(wo[i], ul[i], u[i]);
    const BsdfEval e = b.eval_pdf(wo[i], s.wi);  // what MIS asks at a sampled direction
    sink += s.weight.x + e.pdf;
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n;
  if (sink == 12345.f) std::printf(" ");  // keep the loop
  return ns;
}

}  // namespace

TEST_CASE("bench: sample + eval_pdf of GGX and the dielectric against Phong", "[.][bench]") {
  const int n = 2000000;
  const Phong phong = Phong::from_params(make_params({{"kd", {0.5}}, {"ks", {0.5}}, {"shininess", {100.0}}}));
  const Ggx ggx = Ggx::from_params(make_params({{"roughness", {0.3}}, {"reflectance", {0.95, 0.64, 0.54}}}));
  const Dielectric rough = Dielectric::from_params(make_params({{"ior", {1.5}}, {"roughness", {0.3}}}));
  const Dielectric smooth = Dielectric::from_params(make_params({{"ior", {1.5}}}));
  for (int rep = 0; rep < 5; ++rep) {
    const double p = ns_per_pair(phong, n), g = ns_per_pair(ggx, n), r = ns_per_pair(rough, n), s = ns_per_pair(smooth, n);
    std::printf("run %d: phong %.1f ns, ggx %.1f ns (%.2fx), rough dielectric %.1f ns (%.2fx), smooth dielectric %.1f ns\n",
                rep, p, g, g / p, r, r / p, s);
  }
}
