// The environment map's sampling (docs/lights.md, "Environment maps"): its orientation, the
// piecewise-constant distributions, the chi-square of sampled directions against the pdf for a
// smooth and a peaky map (tests/envmap_harness.hpp; broken samplers: tests/test_envmap_broken.cpp).
#include <catch2/catch.hpp>
#include "envmap_harness.hpp"
#include "rendeq/bsdf/test_stats.hpp"

using namespace rendeq;
using namespace rendeq::envtest;

namespace {
bool near(const Vec3& a, const Vec3& b, float tol = 1e-6f) { return glm::length(a - b) <= tol; }
glm::mat3 rotation_x(float deg) {
  const float a = glm::radians(deg), c = std::cos(a), s = std::sin(a);
  return glm::mat3(Vec3(1, 0, 0), Vec3(0, c, s), Vec3(0, -s, c));  // columns
}
}  // namespace

TEST_CASE("environment map orientation: top +Y, centre -Z, u = 0.75 +X", "[envmap][sanitize]") {
  CHECK(near(EnvironmentMap::uv_to_direction({0.5f, 0.5f}), Vec3(0, 0, -1)));
  CHECK(near(EnvironmentMap::uv_to_direction({0.75f, 0.5f}), Vec3(1, 0, 0)));
  CHECK(near(EnvironmentMap::uv_to_direction({0.25f, 0.5f}), Vec3(-1, 0, 0)));
  CHECK(near(EnvironmentMap::uv_to_direction({0.f, 0.5f}), Vec3(0, 0, 1)));
  CHECK(near(EnvironmentMap::uv_to_direction({0.3f, 0.f}), Vec3(0, 1, 0)));
  CHECK(near(EnvironmentMap::uv_to_direction({0.3f, 1.f}), Vec3(0, -1, 0), 1e-6f));
  for (Vec2 uv : {Vec2(0.1f, 0.2f), Vec2(0.6f, 0.7f), Vec2(0.99f, 0.5f), Vec2(0.5f, 0.01f)}) {
    const Vec2 back = EnvironmentMap::direction_to_uv(EnvironmentMap::uv_to_direction(uv));
    CHECK(std::fabs(back.x - uv.x) < 1e-5f);
    CHECK(std::fabs(back.y - uv.y) < 1e-5f);
  }
  // One bright texel at the centre, the map rotated by 90 degrees about +X: -Z turns to +Y.
  Image img(8, 4);
  img.at(4, 2) = img.at(3, 2) = img.at(4, 1) = img.at(3, 1) = Color(1.f);
  const EnvironmentMap m(img, 2.f, rotation_x(90.f), "t.exr");
  CHECK(m.radiance(glm::normalize(Vec3(0.01f, 1.f, 0.01f))) == Color(2.f));
  CHECK(m.radiance(Vec3(0, 0, -1)) == Color(0.f));
}

TEST_CASE("environment map mean: solid-angle weighted", "[envmap][sanitize]") {
  Image half(16, 8);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 16; ++x) half.at(x, y) = Color(1.f, 2.f, 4.f);  // the upper hemisphere
  const EnvironmentMap m(half, 1.f, glm::mat3(1.f), "h.exr");
  CHECK(m.mean().x == Approx(0.5).epsilon(1e-6));
  CHECK(m.mean().z == Approx(2.0).epsilon(1e-6));
  Image one(3, 1);
  for (Color& c : one.px) c = Color(0.7f);
  CHECK(EnvironmentMap(one, 1.f, glm::mat3(1.f), "c.exr").mean().y == Approx(0.7).epsilon(1e-6));
}

TEST_CASE("piecewise-constant distributions: zero rows, a black map, one row", "[envmap][sanitize]") {
  const double f[4] = {0.0, 1.0, 0.0, 3.0};
  PiecewiseConstant1D d(f, 4);
  float pdf;
  int bin;
  CHECK(d.sample(0.1f, pdf, bin) == Approx(0.35).margin(1e-6));
  CHECK(bin == 1);
  CHECK(pdf == Approx(1.0));
  d.sample(0.25f, pdf, bin);
  CHECK(bin == 3);  // the empty bin 2 is skipped
  CHECK(d.pdf_bin(2) == 0.f);
  // A map with black rows and a black map: no NaN, black samples refused, pdf 0.
  Image img(4, 4);
  img.at(1, 2) = Color(1.f);
  const EnvironmentMap m(img, 1.f, glm::mat3(1.f), "z.exr");
  pcg32 rng(1);
  for (int k = 0; k < 1000; ++k) {
    Vec3 w;
    Color L;
    float p;
    REQUIRE(m.sample({bsdftest::next_float(rng), bsdftest::next_float(rng)}, w, L, p));
    CHECK(L == Color(1.f));
    CHECK(p == Approx(m.pdf(w)).epsilon(1e-4));
  }
  CHECK(m.pdf(Vec3(0, 1, 0)) == 0.f);  // a pole: sin theta = 0, no NaN
  const EnvironmentMap black(Image(4, 2), 1.f, glm::mat3(1.f), "b.exr");
  Vec3 w;
  Color L;
  float p;
  CHECK_FALSE(black.sample({0.5f, 0.5f}, w, L, p));
  CHECK(black.pdf(Vec3(1, 0, 0)) == 0.f);
  Image row(5, 1);
  row.at(2, 0) = Color(3.f);
  const EnvironmentMap r1(row, 1.f, glm::mat3(1.f), "r.exr");
  REQUIRE(r1.sample({0.5f, 0.3f}, w, L, p));
  CHECK(std::isfinite(p));
  CHECK(p == Approx(r1.pdf(w)).epsilon(1e-4));
}

TEST_CASE("environment map sampling: chi-square against its pdf (smooth, peaky, rotated peaky)", "[envmap][chi2]") {
  const double level = bsdftest::sidak_level(kAlpha, 3);
  struct C {
    const char* name;
    Image img;
    glm::mat3 R;
  };
  const C cases[] = {{"smooth", smooth_map(), glm::mat3(1.f)},
                     {"peaky", peaky_map(), glm::mat3(1.f)},
                     {"peaky rotated 50 degrees about x", peaky_map(), rotation_x(50.f)}};
  std::uint64_t seed = 11;
  for (const C& c : cases) {
    const EnvironmentMap m(c.img, 1.f, c.R, "m.exr");
    const Result r = run_case(library_sampler(m), 64, 32, c.R, level, seed++);
    INFO(c.name << ": " << r.summary());
    CHECK(r.failures.empty());
  }
}
