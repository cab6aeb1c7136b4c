// Power of the environment-map sampler test (tests/envmap_harness.hpp): deliberately broken
// samplers, one per kind of bug, are flagged at the library cases' per-test level.
#include <catch2/catch.hpp>
#include "envmap_harness.hpp"
#include "rendeq/bsdf/test_stats.hpp"

using namespace rendeq;
using namespace rendeq::envtest;

namespace {
float sin_theta(const Vec3& w) { return std::sqrt(std::max(0.f, w.x * w.x + w.z * w.z)); }

// The solid-angle pdf without the lat-long Jacobian's 1/sin theta: pdf_uv / (2 pi^2), in sample()
// and pdf() alike (self-consistent, wrong).
Sampler without_sin_jacobian(const EnvironmentMap& m) {
  Sampler lib = library_sampler(m);
  return {[lib](Vec2 u, Vec3& w, float& pdf) {
            if (!lib.sample(u, w, pdf)) return false;
            pdf *= sin_theta(w);
            return true;
          },
          [lib](const Vec3& w) { return lib.pdf(w) * sin_theta(w); }};
}

// Directions drawn by luminance alone (the distribution built without sin theta), reported with the
// library's pdf.
Sampler distribution_without_sin(const EnvironmentMap& m, const Image& img) {
  auto d = std::make_shared<PiecewiseConstant2D>(img.width, img.height,
                                                 [&img](int x, int y) { return double(luminance(img.at(x, y))); });
  Sampler lib = library_sampler(m);
  return {[d, lib](Vec2 u, Vec3& w, float& pdf) {
            Vec2 uv;
            float p;
            int c, r;
            if (!d->sample(u, uv, p, c, r)) return false;
            w = EnvironmentMap::uv_to_direction(uv);
            pdf = lib.pdf(w);
            return pdf > 0.f;
          },
          lib.pdf};
}

// pdf() looking up the row upside down (v -> 1 - v) while sample() is the library's.
Sampler pdf_rows_flipped(const EnvironmentMap& m) {
  Sampler lib = library_sampler(m);
  return {lib.sample, [lib](const Vec3& w) { return lib.pdf(Vec3(w.x, -w.y, w.z)); }};
}
}  // namespace

TEST_CASE("broken environment samplers are caught", "[envmap][chi2][broken]") {
  const double level = bsdftest::sidak_level(kAlpha, 3);  // the library cases' level (tests/test_envmap.cpp)
  const Image smooth = smooth_map(), peaky = peaky_map();
  const EnvironmentMap ms(smooth, 1.f, glm::mat3(1.f), "s.exr"), mp(peaky, 1.f, glm::mat3(1.f), "p.exr");
  SECTION("pdf without 1/sin theta: mass and chi-square") {
    for (const EnvironmentMap* m : {&ms, &mp}) {
      const Result r = run_case(without_sin_jacobian(*m), 64, 32, glm::mat3(1.f), level, 21);
      INFO(r.summary());
      CHECK(r.failed("mass"));
      CHECK(r.failed("chi2"));
    }
  }
  SECTION("distribution without sin theta: chi-square and pdf consistency") {
    const Result r = run_case(distribution_without_sin(ms, smooth), 64, 32, glm::mat3(1.f), level, 22);
    INFO(r.summary());
    CHECK(r.failed("chi2"));
  }
  SECTION("pdf looking up flipped rows: chi-square and consistency") {
    const Result r = run_case(pdf_rows_flipped(mp), 64, 32, glm::mat3(1.f), level, 23);
    INFO(r.summary());
    CHECK(r.failed("chi2"));
    CHECK(r.failed("pdf"));
  }
}
