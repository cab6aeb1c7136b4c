// The environment map in the integrators (docs/lights.md, "Environment maps"): a constant map renders
// the constant environment's image (furnace), a map with one bright texel renders the directional
// light it approximates, bdpt agrees with path under a peaky map, the local models' ambient is the
// map's mean. Statistical checks: block z-tests at family-wise 1 % (Sidak over the blocks).
#include <catch2/catch.hpp>
#include "cli_support.hpp"
#include "rendeq/integrators/effects.hpp"
#include "rendeq/integrators/local.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/scene/envmap.hpp"
#include "rendeq/scene/loader.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;
using rendeq::testing::TempDir;

namespace {

std::unique_ptr<Scene> load_in(const TempDir& d, const std::string& json) {
  return load_scene_from_string(json, d.path("scene.json"));
}

// A Lambert sphere of albedo 0.8 seen by an orthographic camera (16 x 16 pixels, 0.15 each).
std::string furnace_scene(const std::string& light) {
  return R"({"camera": {"type": "orthographic", "position": [0,0,4], "look_at": [0,0,0], "height": 2.4,
             "resolution": [16,16]},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": {"type": "lambert", "albedo": 0.8}}],
    "lights": [)" + light + "]}";
}

}  // namespace

TEST_CASE("furnace: a constant environment map renders the constant environment's image", "[envmap][render]") {
  TempDir d("envmap-furnace");
  Image ones(32, 16);
  for (Color& c : ones.px) c = Color(1.f, 0.5f, 2.f);
  write_exr(d.path("const.exr"), {{"", &ones}});
  RenderSettings st;
  st.spp = 64;
  st.seed = 3;
  st.sampler = SamplerKind::kIndependent;  // independent pixels: per-pixel variances add up
  auto map = load_in(d, furnace_scene(R"({"type": "environment", "file": "const.exr"})"));
  auto cst = load_in(d, furnace_scene(R"({"type": "environment", "radiance": [1, 0.5, 2]})"));
  REQUIRE(map->environment_map);
  CHECK(map->lights[0].value.y == Approx(0.5).epsilon(1e-6));  // the mean
  const RenderResult a = render(*map, st);
  st.seed = 4;
  const RenderResult b = render(*cst, st);
  const BlockZ z = block_z(a, b, 4);  // 16 blocks x 3 channels
  INFO("largest |z| " << z.z << " at block " << z.bx << "," << z.by << " channel " << z.c);
  CHECK(z.z < z_threshold(sidak(0.01, 48)));
  // And the analytic value: 0.8 L inside the sphere's silhouette (pixels wholly inside r < 0.95).
  double diff = 0, var = 0;
  int n = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const double cx = -1.2 + 0.15 * (x + 0.5), cy = 1.2 - 0.15 * (y + 0.5);
      if (std::hypot(std::fabs(cx) + 0.075, std::fabs(cy) + 0.075) > 0.95) continue;
      diff += a.image.at(x, y).z - 0.8 * 2.0, var += a.variance.at(x, y).z, ++n;
    }
  INFO(n << " pixels, mean difference " << diff / n << " +- " << std::sqrt(var) / n);
  CHECK(std::fabs(diff / n) < z_threshold(0.01) * std::sqrt(var) / n);
  CHECK(a.stats.nan_samples == 0);
}

TEST_CASE("a map with one bright texel renders the directional light it approximates", "[envmap][render]") {
  // Texel (i, j) of a 128 x 64 map, the map rotated 35 degrees about +X. The floor (normal +Y)
  // receives E = L int_texel max(0, (R w).y) d omega, here by a 200 x 200 midpoint rule over the
  // texel (d omega = 2 pi^2 sin theta du dv); the directional light travels against the texel
  // centre's direction with the irradiance E / cos(theta_c) (E on the floor).
  const int W = 128, H = 64, ti = 70, tj = 20;
  const float L = 5000.f, angle = 35.f;
  TempDir d("envmap-texel");
  Image img(W, H);
  img.at(ti, tj) = Color(L);
  write_exr(d.path("texel.exr"), {{"", &img}});
  const float a = glm::radians(angle);
  const glm::mat3 R(Vec3(1, 0, 0), Vec3(0, std::cos(a), std::sin(a)), Vec3(0, -std::sin(a), std::cos(a)));
  double E = 0.0;
  const int K = 200;
  for (int p = 0; p < K; ++p)
    for (int q = 0; q < K; ++q) {
      const double u = (ti + (p + 0.5) / K) / W, v = (tj + (q + 0.5) / K) / H;
      const Vec3 w = R * EnvironmentMap::uv_to_direction(Vec2(float(u), float(v)));
      E += std::max(0.0, double(w.y)) * 2.0 * M_PI * M_PI * std::sin(M_PI * v) / (double(K) * K * W * H);
    }
  E *= L;
  const Vec3 wc = R * EnvironmentMap::uv_to_direction(Vec2((ti + 0.5f) / W, (tj + 0.5f) / H));
  REQUIRE(wc.y > 0.3f);
  const std::string floor = R"({"camera": {"type": "orthographic", "position": [0,5,0], "look_at": [0,0,0],
      "up": [0,0,-1], "height": 2, "resolution": [8,8]},
    "shapes": [{"type": "quad", "vertices": [[-50,0,-50], [-50,0,50], [50,0,50], [50,0,-50]],
                "material": {"type": "lambert", "albedo": 0.5}}], "lights": [)";
  auto map = load_in(d, floor + R"({"type": "environment", "file": "texel.exr", "rotate": {"axis": [1,0,0], "angle": 35}}]})");
  const std::string dir = "[" + std::to_string(-wc.x) + "," + std::to_string(-wc.y) + "," + std::to_string(-wc.z) + "]";
  auto direc = load_in(d, floor + R"({"type": "directional", "direction": )" + dir + R"(, "irradiance": )" +
                              std::to_string(E / wc.y) + "}]}");
  RenderSettings st;
  st.spp = 16;
  st.seed = 9;
  st.sampler = SamplerKind::kIndependent;
  const RenderResult rm = render(*map, st), rd = render(*direc, st);
  const double expected = 0.5 / M_PI * E;  // Lambert: rho / pi E
  double sum = 0, var = 0;
  for (std::size_t k = 0; k < rm.image.px.size(); ++k) sum += rm.image.px[k].x, var += rm.variance.px[k].x;
  const double n = double(rm.image.px.size()), mean = sum / n, se = std::sqrt(var) / n;
  INFO("map " << mean << " +- " << se << ", directional " << rd.image.at(3, 3).x << ", expected " << expected);
  CHECK(rd.image.at(3, 3).x == Approx(expected).epsilon(2e-3));  // the directional light is exact
  CHECK(std::fabs(mean - expected) < z_threshold(0.01) * se + 1e-4 * expected);
  CHECK(rm.stats.nan_samples == 0);
}

TEST_CASE("bdpt and path agree under a peaky environment map", "[envmap][render][bdpt]") {
  TempDir d("envmap-bdpt");
  Image img(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) img.at(x, y) = y < 16 ? Color(0.3f, 0.4f, 0.8f) : Color(0.1f);
  img.at(44, 8) = Color(3000.f, 2800.f, 2500.f);
  write_exr(d.path("sky.exr"), {{"", &img}});
  auto s = load_in(d, R"({"camera": {"position": [0,1.5,4], "look_at": [0,0.4,0], "fov": 40, "resolution": [16,16]},
    "shapes": [{"type": "quad", "vertices": [[-3,0,-3], [-3,0,3], [3,0,3], [3,0,-3]], "material": {"type": "lambert", "albedo": 0.6}},
               {"type": "sphere", "center": [0,0.5,0], "radius": 0.5, "material": {"type": "phong", "kd": 0.4, "ks": 0.3, "shininess": 40}}],
    "lights": [{"type": "environment", "file": "sky.exr", "scale": 0.5, "rotate": [{"axis": [0,1,0], "angle": 20}]}]})");
  RenderSettings st;
  st.spp = 64;
  st.sampler = SamplerKind::kIndependent;
  st.seed = 1;
  const RenderResult p = render(*s, st);
  st.integrator = IntegratorKind::kBdpt;
  st.seed = 2;
  const RenderResult b = render(*s, st);
  const BlockZ z = block_z(p, b, 4);
  INFO("largest |z| " << z.z << " at block " << z.bx << "," << z.by << " channel " << z.c << ", chi2/dof " << z.chi2_per_dof);
  CHECK(z.z < z_threshold(sidak(0.01, 48)));
  CHECK(p.stats.nan_samples == 0);
  CHECK(b.stats.nan_samples == 0);
}

TEST_CASE("local models: the map is the background and its mean the ambient light", "[envmap][local]") {
  // The upper half of the map (1, 2, 4), the lower half 0: mean (0.5, 1, 2). A Lambert sphere of
  // albedo 0.8 lit by the ambient term alone shows kd l_a = 0.8 (0.5, 1, 2); rays that miss show the map.
  TempDir d("envmap-local");
  Image half(16, 8);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 16; ++x) half.at(x, y) = Color(1.f, 2.f, 4.f);
  write_exr(d.path("half.exr"), {{"", &half}});
  auto s = load_in(d, furnace_scene(R"({"type": "environment", "file": "half.exr"})"));
  RenderSettings st;
  st.spp = 1;
  LocalSettings ls;
  ls.ambient = LocalAmbient::kEnvironment;
  const Image im = render_local(*s, st, ls).image;
  CHECK(im.at(8, 8).x == Approx(0.8 * 0.5).epsilon(1e-5));
  CHECK(im.at(8, 8).z == Approx(0.8 * 2.0).epsilon(1e-5));
  CHECK(im.at(0, 0) == Color(0.f));  // the orthographic camera looks along -Z: the horizon, lower row
  CHECK(im.at(0, 0) == s->environment_map->radiance(Vec3(0, 0, -1)));
}

TEST_CASE("the effect plan names an environment map and keeps NEE and MIS for it", "[envmap][effects]") {
  TempDir d("envmap-plan");
  Image img(8, 4);
  img.at(5, 1) = Color(10.f);
  write_exr(d.path("m.exr"), {{"", &img}});
  auto s = load_in(d, furnace_scene(R"({"type": "environment", "file": "m.exr"})"));
  const EffectPlan p = plan_effects(*s, Estimator::kMis, -1, {});
  CHECK(p.environment);
  CHECK(p.nee);
  CHECK(p.mis);
  bool named = false;
  for (const auto& r : p.rules)
    if (r.name == "lights") named = r.decision == "environment-map" && r.reason.find("luminance x sin theta") != std::string::npos;
  CHECK(named);
}
