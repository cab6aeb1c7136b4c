// The Cook-Torrance local model (integrators/local.cpp, docs/local-models.md, "The lighting models"):
// for GGX it is the BRDF's own eval under a point light, so it must equal the unshadowed direct path
// tracer; the roughness mapping of the other BRDFs; the refused classic form; GGX at alpha = 1e-4.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include "rendeq/integrators/local.hpp"
#include "local_models_support.hpp"

using namespace rendeq;
using namespace rendeq::test_local;

namespace {

std::string ggx_scene(const std::string& floor, const std::string& ball) {
  return camera_json() + R"(, "materials": {"floor": )" + floor + R"(, "ball": )" + ball + R"(},
  "shapes": [
    {"type": "quad", "vertices": [[-3, 0, -3], [-3, 0, 3], [3, 0, 3], [3, 0, -3]], "material": "floor"},
    {"type": "sphere", "center": [0.2, 0.8, 0.2], "radius": 0.8, "material": "ball"}
  ],
  "lights": [{"type": "point", "position": [1.2, 3.0, 2.0], "intensity": [12, 10, 9]}])";
}

// Largest |a - b| relative to b, where b is above `floor` times the image's brightest value (below
// it both are float rounding of nearly nothing).
double max_rel_diff(const Image& a, const Image& b, double floor) {
  double peak = 0.0;
  for (const Color& c : b.px) peak = std::max(peak, double(max_component(c)));
  double m = 0.0;
  for (std::size_t i = 0; i < a.px.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double x = a.px[i][c], y = b.px[i][c];
      m = std::max(m, std::fabs(x - y) / std::max(floor * peak, std::fabs(y)));
    }
  return m;
}

RenderSettings settings(IntegratorKind k) {
  RenderSettings st;
  st.integrator = k;
  st.effects.shadows = false;
  st.spp = 2;
  st.seed = 5;
  return st;
}

Image local_image(const Scene& s, LocalLighting lighting, bool normalized = true) {
  LocalSettings ls;
  ls.lighting = lighting;
  ls.normalized_specular = normalized;
  return render_local(s, settings(IntegratorKind::kLocal), ls).image;
}

bool all_finite(const Image& im) {
  for (const Color& c : im.px)
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) return false;
  return true;
}

}  // namespace

TEST_CASE("local Cook-Torrance equals the unshadowed direct path tracer on GGX", "[local][cook-torrance]") {
  auto s = scene_from(ggx_scene(R"({"type": "ggx", "roughness": 0.5, "reflectance": [0.95, 0.64, 0.54]})",
                                R"({"type": "ggx", "roughness": 0.15, "reflectance": [0.9, 0.9, 0.9]})"));
  const Image pt = render(*s, settings(IntegratorKind::kDirect)).image;
  const Image ct = local_image(*s, LocalLighting::kMaterial);
  std::size_t lit = 0;
  for (const Color& c : pt.px) lit += max_component(c) > 0.f;
  REQUIRE(lit > pt.px.size() / 3);  // the test sees the floor and the sphere
  // Both evaluate GGX in double from float directions, in differently built tangent frames; at
  // alpha = 0.15, D amplifies a float rounding of the directions (~1e-7) by about 1/alpha^2
  // (measured: 4.9e-7).
  const double d = max_rel_diff(ct, pt, 1e-4);
  INFO("largest relative difference " << d);
  CHECK(d <= 1e-5);
  CHECK(max_rel_diff(local_image(*s, LocalLighting::kCookTorrance), ct, 0.0) == 0.0);  // GGX's own model
  // The comparison has teeth: the Blinn-Phong counterpart (no cosine, no Fresnel, a Blinn lobe) differs.
  CHECK(max_rel_diff(local_image(*s, LocalLighting::kBlinnPhong), pt, 1e-4) > 0.1);
}

TEST_CASE("Cook-Torrance lighting of any BRDF maps Phong and Blinn-Phong exponents to GGX roughness", "[local][cook-torrance]") {
  // alpha = sqrt(2 / (sigma' + 2)) with sigma' = sigma (Blinn-Phong) or 4 sigma (Phong): 30 and 7.5
  // both give alpha = 0.25 exactly, the GGX material below.
  const std::string ggx = R"({"type": "ggx", "roughness": 0.25, "reflectance": 0.8})";
  auto g = scene_from(ggx_scene(ggx, ggx));
  auto b = scene_from(ggx_scene(R"({"type": "blinn_phong", "kd": 0, "ks": 0.8, "shininess": 30})",
                                R"({"type": "blinn_phong", "kd": 0, "ks": 0.8, "shininess": 30})"));
  auto p = scene_from(ggx_scene(R"({"type": "phong", "kd": 0, "ks": 0.8, "shininess": 7.5})",
                                R"({"type": "phong", "kd": 0, "ks": 0.8, "shininess": 7.5})"));
  const Image want = local_image(*g, LocalLighting::kMaterial);
  CHECK(max_rel_diff(local_image(*b, LocalLighting::kCookTorrance), want, 0.0) == 0.0);
  CHECK(max_rel_diff(local_image(*p, LocalLighting::kCookTorrance), want, 0.0) == 0.0);
  // A Phong exponent taken as a Blinn-Phong one would be a wider lobe: caught.
  auto p30 = scene_from(ggx_scene(R"({"type": "phong", "kd": 0, "ks": 0.8, "shininess": 30})",
                                  R"({"type": "phong", "kd": 0, "ks": 0.8, "shininess": 30})"));
  CHECK(max_rel_diff(local_image(*p30, LocalLighting::kCookTorrance), want, 1e-4) > 0.1);
}

TEST_CASE("Cook-Torrance has no classic specular, GGX falls back to Blinn-Phong there", "[local][cook-torrance]") {
  const std::string ggx = R"({"type": "ggx", "roughness": 0.3, "reflectance": 0.9})";
  auto s = scene_from(ggx_scene(ggx, ggx));
  CHECK_THROWS_WITH(local_image(*s, LocalLighting::kCookTorrance, false), Catch::Contains("classic"));
  const Image classic = local_image(*s, LocalLighting::kMaterial, false);
  CHECK(max_rel_diff(classic, local_image(*s, LocalLighting::kBlinnPhong, false), 0.0) == 0.0);
}

TEST_CASE("GGX at roughness 1e-4 under a point light: finite, local and path traced", "[local][cook-torrance][hard]") {
  const std::string ggx = R"({"type": "ggx", "roughness": 0.0001, "reflectance": 1})";
  auto s = scene_from(ggx_scene(ggx, ggx));
  CHECK(all_finite(local_image(*s, LocalLighting::kMaterial)));
  CHECK(all_finite(render(*s, settings(IntegratorKind::kDirect)).image));
  RenderSettings path = settings(IntegratorKind::kPath);
  path.effects.shadows = true;
  CHECK(all_finite(render(*s, path).image));
}
