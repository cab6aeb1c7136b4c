// Oracle (issue 14): a convex GGX conductor with F = 1 in a uniform environment L reflects, at a
// point seen at cos(theta_o) = mu, exactly its directional albedo E(mu) times L (one bounce: every
// reflected ray leaves the convex object). At roughness 1 E has the closed form
// 1 - mu ln((1 + mu) / mu) (Ggx::reference_albedo, include/rendeq/bsdf/ggx.hpp). This ties the path
// tracer's GGX sampling, MIS and environment lighting to the BRDF's own albedo.
#include <catch2/catch.hpp>
#include <cmath>
#include "rendeq/bsdf/ggx.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {

// The mean of E(mu) over pixel (px, py)'s footprint on the unit sphere, seen by the orthographic
// camera below (image height 2.4, 24 pixels: 0.1 per pixel, centred on the sphere), by a 16 x 16
// midpoint rule; e is E(mu). False when the footprint reaches r > 0.9 (the rim, where mu varies fast).
template <class F> bool footprint_mean(int px, int py, F&& e, double& out) {
  const double size = 0.1, x0 = -1.2 + px * size, y0 = 1.2 - (py + 1) * size;
  double sum = 0.0;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) {
      const double x = x0 + (i + 0.5) * size / 16, y = y0 + (j + 0.5) * size / 16, r2 = x * x + y * y;
      if (r2 > 0.81) return false;
      sum += e(std::sqrt(1.0 - r2));
    }
  out = sum / 256.0;
  return true;
}

}  // namespace

TEST_CASE("furnace: a GGX sphere with F = 1 at roughness 1 renders its albedo E(mu) times L", "[oracle][render][ggx]") {
  const std::string scene = R"({
    "camera": {"type": "orthographic", "position": [0,0,4], "look_at": [0,0,0], "height": 2.4, "resolution": [24,24]},
    "materials": {"m": {"type": "ggx", "roughness": 1, "reflectance": 1}},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m"}],
    "lights": [{"type": "environment", "radiance": [1, 0.5, 2]}]})";
  RenderSettings st;
  st.sampler = GENERATE(SamplerKind::kSobol, SamplerKind::kIndependent);  // both samplers
  INFO("sampler " << sampler_name(st.sampler));
  st.spp = 256;
  st.seed = 5;
  RenderResult r = render_json(scene, st);
  const Ggx g = Ggx::from_params([] {
    Params p;
    p.set("roughness", {1.0});
    p.set("reflectance", {1.0});
    return p;
  }());
  auto albedo = [&](double mu) { return double(g.reference_albedo(Vec3(0.f, 0.f, float(mu)))->x); };
  // The uncorrelated G1 G1 would give 2 (1 - ln 2) / (1 + mu) (tests/test_ggx_albedo.cpp): rejected.
  auto uncorrelated = [](double mu) { return 2.0 * (1.0 - std::log(2.0)) / (1.0 + mu); };
  const Color L(1.f, 0.5f, 2.f);
  const double z = z_threshold(sidak(0.01, 3));
  int pixels = 0;
  for (int c = 0; c < 3; ++c) {
    double diff = 0.0, diff_unc = 0.0, var = 0.0;
    pixels = 0;
    for (int py = 0; py < 24; ++py)
      for (int px = 0; px < 24; ++px) {
        double e = 0.0, eu = 0.0;
        if (!footprint_mean(px, py, albedo, e) || !footprint_mean(px, py, uncorrelated, eu)) continue;
        diff += r.image.at(px, py)[c] - e * L[c];
        diff_unc += r.image.at(px, py)[c] - eu * L[c];
        var += r.variance.at(px, py)[c];
        ++pixels;
      }
    const double se = std::sqrt(var) / pixels;
    INFO("channel " << c << ": mean difference " << diff / pixels << " +- " << se << " over " << pixels
                    << " pixels; against the uncorrelated G " << diff_unc / pixels);
    REQUIRE(se > 0.0);
    CHECK(std::fabs(diff / pixels) < z * se);
    CHECK(std::fabs(diff_unc / pixels) > z * se);  // the oracle has teeth
  }
  CHECK(pixels > 150);
  CHECK(r.stats.nan_samples == 0);
}
