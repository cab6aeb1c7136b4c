// Analytic oracles for the path tracer (shared/notes/brdf-facts.md, "Analytic scenes"). Each
// tolerance is a z-score on the estimator's own standard error, at level 0.01 with a Sidak
// correction over the checks of the test case. Each runs with both samplers (sobol and independent).
#include <catch2/catch.hpp>
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;

TEST_CASE("furnace: a convex Lambert object of albedo rho in environment L renders rho*L", "[oracle][render]") {
  // A sphere filling the middle of the image; a centred window lies entirely on it.
  const std::string scene = R"({
    "camera": {"position": [0,0,4], "look_at": [0,0,0], "fov": 40, "resolution": [32,32]},
    "materials": {"m": {"type": "lambert", "albedo": [0.8, 0.5, 0.2]}},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m"}],
    "lights": [{"type": "environment", "radiance": [1, 2, 0.5]}]})";
  RenderSettings st;
  st.sampler = GENERATE(SamplerKind::kSobol, SamplerKind::kIndependent);  // both samplers
  INFO("sampler " << sampler_name(st.sampler));
  st.spp = 64;
  st.seed = 7;
  RenderResult r = render_json(scene, st);
  const Color expect = Color(0.8f, 0.5f, 0.2f) * Color(1.f, 2.f, 0.5f);
  const double z = z_threshold(sidak(0.01, 3));
  for (int c = 0; c < 3; ++c) {
    RegionStat s = region(r, 12, 12, 20, 20, c);
    INFO("channel " << c << " mean " << s.mean << " se " << s.se);
    REQUIRE(s.se > 0);
    CHECK(std::fabs(s.mean - expect[c]) < z * s.se);
  }
  // The environment seen directly is exact: the corner pixels miss the sphere.
  CHECK(r.image.at(0, 0).y == 2.f);
  CHECK(r.stats.nan_samples == 0);
}

TEST_CASE("closed Lambert sphere of albedo rho emitting Le has radiance Le/(1-rho) inside", "[oracle][render]") {
  const std::string scene = R"({
    "camera": {"position": [0,0,0.2], "look_at": [0,0,-1], "fov": 60, "resolution": [16,16]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5}},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m",
                "emission": {"radiance": [1, 0.5, 2], "two_sided": true}}]})";
  RenderSettings st;
  st.sampler = GENERATE(SamplerKind::kSobol, SamplerKind::kIndependent);  // both samplers
  INFO("sampler " << sampler_name(st.sampler));
  st.spp = 256;
  st.seed = 3;
  RenderResult r = render_json(scene, st);
  const Color expect = Color(1.f, 0.5f, 2.f) / (1.f - 0.5f);
  const double z = z_threshold(sidak(0.01, 3));
  for (int c = 0; c < 3; ++c) {
    RegionStat s = region(r, 0, 0, 16, 16, c);
    INFO("channel " << c << " mean " << s.mean << " se " << s.se << " expected " << expect[c]);
    CHECK(std::fabs(s.mean - expect[c]) < z * s.se);
  }
}

TEST_CASE("point light at the centre of a Lambert sphere: rho I/(pi R^2)/(1-rho)", "[oracle][render]") {
  // pbrt-v4's integrator test: Kd = 0.5, I = pi, R = 1 gives exactly 1; cut at depth D it is
  // 1 - 2^-D. Long paths matter here: 4096 spp resolve a 0.1% bias (the sum of depths >= 10), which
  // is how correlated random streams across bounces were caught (they lost 0.28%).
  const std::string scene = R"({
    "camera": {"position": [0,0,0.3], "look_at": [0,0,-1], "fov": 60, "resolution": [16,16]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5}},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m"}],
    "lights": [{"type": "point", "position": [0,0,0], "intensity": 3.14159265358979}]})";
  RenderSettings st;
  st.sampler = GENERATE(SamplerKind::kSobol, SamplerKind::kIndependent);  // both samplers
  INFO("sampler " << sampler_name(st.sampler));
  st.spp = 4096;
  st.seed = 11;
  const double z = z_threshold(sidak(0.01, 2));
  RenderResult r = render_json(scene, st);
  RegionStat s = region(r, 0, 0, 16, 16, 1);
  INFO("unlimited depth: mean " << s.mean << " se " << s.se);
  CHECK(std::fabs(s.mean - 1.0) < z * s.se);
  st.max_depth = 8;
  RenderResult r8 = render_json(scene, st);
  RegionStat s8 = region(r8, 0, 0, 16, 16, 1);
  INFO("depth 8: mean " << s8.mean << " se " << s8.se);
  CHECK(std::fabs(s8.mean - (1.0 - 1.0 / 256.0)) < z * s8.se);
  st.spp = 16;

  // Direct lighting only (max depth 1) is rho I/(pi R^2) = 0.5 exactly for every sample.
  st.max_depth = 1;
  RenderResult d = render_json(scene, st);
  CHECK(d.image.at(8, 8).y == Approx(0.5).epsilon(1e-5));
}

TEST_CASE("Lambert plane under a point light: (rho/pi) I/h^2 at the foot point", "[oracle][render]") {
  // An orthographic 1x1 camera with a footprint of 1e-3 h looks straight down at the foot point;
  // the radiance varies as cos^3 over the footprint, a relative change below 1e-6.
  const std::string scene = R"({
    "camera": {"type": "orthographic", "position": [0,5,0], "look_at": [0,0,0], "up": [0,0,-1],
               "height": 0.002, "resolution": [1,1]},
    "materials": {"m": {"type": "lambert", "albedo": [0.7, 0.3, 0.9]}},
    "shapes": [{"type": "quad", "vertices": [[-10,0,-10],[-10,0,10],[10,0,10],[10,0,-10]], "material": "m"}],
    "lights": [{"type": "point", "position": [0,2,0], "intensity": [10, 20, 5]}]})";
  RenderSettings st;
  st.sampler = GENERATE(SamplerKind::kSobol, SamplerKind::kIndependent);  // both samplers
  INFO("sampler " << sampler_name(st.sampler));
  st.spp = 16;
  RenderResult r = render_json(scene, st);
  const Color expect = Color(0.7f, 0.3f, 0.9f) / kPi * Color(10.f, 20.f, 5.f) / 4.f;
  for (int c = 0; c < 3; ++c) CHECK(r.image.at(0, 0)[c] == Approx(expect[c]).epsilon(1e-5));
}
