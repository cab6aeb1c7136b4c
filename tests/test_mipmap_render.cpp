// Mip-mapping in renders (docs/textures.md, "Mip-mapping"): on a strongly minified texture the local
// model at 1 spp aliases less with trilinear lookups than with bilinear ones, measured against a
// supersampled reference (the test fails without mip-maps); the path tracer's camera hits read the same
// footprint as the local model's; trilinear renders stay deterministic.
#include <catch2/catch.hpp>
#include <cmath>
#include "cli_support.hpp"
#include "rendeq/integrators/render.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/scene/loader.hpp"

using namespace rendeq;
using rendeq::testing::TempDir;

namespace {

// A 128 x 128 texture: a checker of 2-texel squares (0.7 and 0.1) times 16-texel tiles of brightness
// 0.5 - 1, on a floor seen towards the horizon (one repeat every 2 units: a texel is 1.6 cm, 3 to
// thousands of texels a pixel), lit by a directional light; no shadows or interreflection, so the
// local model and the path tracer's direct light agree sample by sample.
std::unique_ptr<Scene> floor_scene(const TempDir& d) {
  Image tex(128, 128);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const float shade = 0.5f + 0.5f * float(((x / 16) * 7 + (y / 16) * 3) % 8) / 7.f;
      tex.at(x, y) = Color((((x / 2) + (y / 2)) % 2 == 0 ? 0.7f : 0.1f) * shade);
    }
  write_exr(d.path("fine.exr"), {{"", &tex}});
  return load_scene_from_string(
      R"({"camera": {"position": [0, 1, 0], "look_at": [0, -1.5, -10], "fov": 50, "resolution": [64, 48]},
          "materials": {"floor": {"type": "lambert", "albedo": {"texture": "fine.exr", "scale": [50, 50]}}},
          "shapes": [{"type": "quad", "material": "floor", "vertices": [[-50, 0, 2], [50, 0, 2], [50, 0, -98], [-50, 0, -98]]}],
          "lights": [{"type": "directional", "direction": [0.3, -1, -0.4], "irradiance": 3}]})",
      d.path("floor.json"));
}

double rmse(const Image& a, const Image& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.px.size(); ++i) {
    const Color e = a.px[i] - b.px[i];
    s += double(glm::dot(e, e));
  }
  return std::sqrt(s / (3.0 * double(a.px.size())));
}

RenderResult local_render(const Scene& s, TextureFilter f, int spp, std::uint64_t seed) {
  RenderSettings st;
  st.integrator = IntegratorKind::kLocal, st.texture_filter = f, st.spp = spp, st.seed = seed, st.threads = 2;
  return render(s, st);
}

}  // namespace

TEST_CASE("mip-maps: the local model at 1 spp aliases less on a minified texture", "[texture][mipmap][local]") {
  TempDir d("mipmap-render");
  auto s = floor_scene(d);
  // The reference: 256 jittered samples per pixel, bilinear (the pixel's box-filtered texture; the local
  // model equals the path tracer here). Its own error is about 1/16 of a 1-spp render's.
  const Image ref = local_render(*s, TextureFilter::kBilinear, 256, 99).image;
  // Deterministic renders (fixed seeds), so no significance level: the margin is the measured gap.
  // Measured: RMSE at 1 spp bilinear 0.120, trilinear 0.0286 (4.2x lower); the threshold 0.06 lies
  // between them, a factor of 2 from each.
  const double e_bi = rmse(local_render(*s, TextureFilter::kBilinear, 1, 7).image, ref);
  const double e_tri = rmse(local_render(*s, TextureFilter::kTrilinear, 1, 7).image, ref);
  const double e_auto = rmse(local_render(*s, TextureFilter::kAuto, 1, 7).image, ref);  // the local default: trilinear
  INFO("RMSE at 1 spp: bilinear " << e_bi << ", trilinear " << e_tri);
  constexpr double kThreshold = 0.06;
  CHECK(e_tri < kThreshold);
  CHECK(e_auto == e_tri);
  CHECK_FALSE(e_bi < kThreshold);  // without mip-maps the same check fails
}

TEST_CASE("mip-maps: the path tracer's camera hits read the local model's footprint, deterministically", "[texture][mipmap][render]") {
  TempDir d("mipmap-path");
  auto s = floor_scene(d);
  RenderSettings st;
  st.spp = 1, st.seed = 3, st.max_depth = 1, st.threads = 1;
  st.texture_filter = TextureFilter::kTrilinear;
  const RenderResult path = render(*s, st);
  const RenderResult lm = local_render(*s, TextureFilter::kTrilinear, 1, 3);
  st.texture_filter = TextureFilter::kAuto;  // the path tracer's default: bilinear
  const RenderResult path_bi = render(*s, st);
  int differ = 0;
  for (std::size_t i = 0; i < path.image.px.size(); ++i) {
    const Color a = path.image.px[i], b = lm.image.px[i];
    CHECK(glm::length(a - b) <= 1e-5f * (1.f + glm::length(b)));  // Lambert: albedo / pi E cos, in both
    differ += path_bi.image.px[i] != a;
  }
  CHECK(differ > int(path.image.px.size()) / 2);  // bilinear reads other values on most of the floor
  st.texture_filter = TextureFilter::kTrilinear;
  st.threads = 2;
  CHECK(render(*s, st).image.px == path.image.px);
}
