// Tests of the local models' lighting (integrators/local.hpp): the Phong and Blinn-Phong highlights,
// the halfway vector of an orthographic view, the mapping of physical lights and materials to the
// local coefficients, and ambient light. The rest is in tests/test_local_models.cpp.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>
#include "rendeq/integrators/local.hpp"
#include "rendeq/scene/loader.hpp"
#include "local_models_support.hpp"

using namespace rendeq;
using namespace rendeq::test_local;

namespace {
// Angular width (radians, in the plane of incidence) of the region where the specular term is at
// least half its peak, for a light at 30 degrees from the normal.
double half_width(const LocalModel& model, const LocalMaterial& m) {
  const Vec3 n(0, 0, 1);
  double peak = 0.0;
  std::vector<double> v;
  const int N = 20000;
  for (int i = 0; i <= N; ++i) {
    double a = -M_PI / 2 + M_PI * i / N;
    Vec3 view(float(std::sin(a)), 0.f, float(std::cos(a)));
    double s = model.lighting(Vec3(0.f), n, view, n, m).x;
    v.push_back(s);
    peak = std::max(peak, s);
  }
  int count = 0;
  for (double s : v) count += s >= 0.5 * peak;
  return M_PI * count / N;
}
}  // namespace

TEST_CASE("for equal sigma the Blinn-Phong highlight is wider than Phong's", "[local]") {
  auto s = scene_from(camera_json() + R"(, "materials": {"m": {"type": "phong", "kd": 0, "ks": 1, "shininess": 10}},
    "lights": [{"type": "directional", "direction": [-0.5, 0, -0.8660254], "irradiance": 1}])");
  LocalModel model(*s, LocalSettings{});
  for (float sigma : {5.f, 10.f, 50.f, 200.f}) {
    LocalMaterial m;
    m.cs = Color(1.f);
    m.shininess = sigma;
    m.blinn = false;
    double wp = half_width(model, m);
    m.blinn = true;
    double wb = half_width(model, m);
    INFO("sigma " << sigma << ": Phong " << wp << " rad, Blinn-Phong " << wb << " rad");
    CHECK(wb > 1.5 * wp);
  }
  // In an image: an orthographic view of a sphere, highlight pixels above half their maximum.
  auto img = scene_from(camera_json("orthographic", 64) + R"(,
    "materials": {"m": {"type": "phong", "kd": 0, "ks": 1, "shininess": 20}},
    "shapes": [{"type": "sphere", "center": [0, 1, 0], "radius": 1.4, "material": "m"}],
    "lights": [{"type": "directional", "direction": [-0.3, -0.4, -1], "irradiance": 1}])");
  RenderSettings st;
  st.spp = 1;
  auto count_half = [&](LocalLighting l) {
    LocalSettings ls;
    ls.lighting = l;
    Image im = render_local(*img, st, ls).image;
    float peak = 0.f;
    for (const Color& c : im.px) peak = std::max(peak, c.x);
    int n = 0;
    for (const Color& c : im.px) n += c.x >= 0.5f * peak;
    return n;
  };
  int np = count_half(LocalLighting::kPhong), nb = count_half(LocalLighting::kBlinnPhong);
  INFO("highlight pixels: Phong " << np << ", Blinn-Phong " << nb);
  CHECK(np > 3);
  CHECK(nb > 2 * np);
}

TEST_CASE("orthographic camera and directional light: one halfway vector for the image", "[local]") {
  const std::string rest = R"(, "materials": {"m": {"type": "blinn_phong", "kd": 0.2, "ks": 0.5, "shininess": 30}},
    "shapes": [{"type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "m"}],
    "lights": [{"type": "directional", "direction": [-0.3, -0.4, -1], "irradiance": 1},
               {"type": "point", "position": [0, 3, 3], "intensity": 5}])";
  auto ortho = scene_from(camera_json("orthographic") + rest);
  LocalModel m(*ortho, LocalSettings{});
  REQUIRE(m.lights().size() == 2);
  CHECK(m.lights()[0].const_half);
  CHECK_FALSE(m.lights()[1].const_half);  // a point light's l varies
  Vec3 h = glm::normalize(glm::normalize(Vec3(0.3f, 0.4f, 1.f)) - ortho->camera.forward);
  CHECK(glm::length(m.lights()[0].h - h) < 1e-6f);
  auto pin = scene_from(camera_json() + rest);
  LocalModel mp(*pin, LocalSettings{});
  CHECK_FALSE(mp.lights()[0].const_half);
}

TEST_CASE("physical lights and materials map to the local coefficients", "[local]") {
  auto s = scene_from(camera_json() + R"(,
    "materials": {"l": {"type": "lambert", "albedo": [0.6, 0.5, 0.4]},
                  "mir": {"type": "mirror", "reflectance": 0.9},
                  "ph": {"type": "phong", "kd": 0.3, "ks": 0.5, "shininess": 20},
                  "bp": {"type": "blinn_phong", "kd": 0.3, "ks": 0.5, "shininess": 20}},
    "shapes": [{"type": "quad", "vertices": [[-1, 3, -0.5], [1, 3, -0.5], [1, 3, 0.5], [-1, 3, 0.5]], "material": "l",
                "emission": {"radiance": [4, 3, 2]}},
               {"type": "sphere", "center": [3, 1, 0], "radius": 0.5, "material": "l", "emission": {"radiance": 2}}],
    "lights": [{"type": "environment", "radiance": 0.25}])");
  LocalModel m(*s, LocalSettings{});
  REQUIRE(m.lights().size() == 2);  // the quad (two triangles) is one light; the environment is none
  const LocalLight& q = m.lights()[0];
  CHECK(q.type == LocalLight::Type::kPoint);
  CHECK(glm::length(q.p - Vec3(0, 3, 0)) < 1e-6f);
  // The quad's vertices wind so that its front faces -y (down): I = L A cos(theta) there, 0 above.
  Vec3 down(0, -1, 0);
  CHECK(q.intensity(down).x == Approx(4.f * 2.f));
  Vec3 slant = glm::normalize(Vec3(0.f, -0.5f, std::sqrt(3.f) / 2.f));
  CHECK(q.intensity(slant).y == Approx(3.f * 2.f * 0.5f));
  CHECK(is_black(q.intensity(-down)));
  const LocalLight& sph = m.lights()[1];
  CHECK(glm::length(sph.p - Vec3(3, 1, 0)) < 1e-6f);
  CHECK(sph.intensity(down).x == Approx(2.f * kPi * 0.25f));
  CHECK(sph.intensity(-down).x == Approx(2.f * kPi * 0.25f));

  auto mat = [&](const char* name) {
    for (std::uint32_t i = 0; i < s->materials.size(); ++i)
      if (s->materials[i].name == name) return m.material(i);
    FAIL("no material " << name);
    return LocalMaterial{};
  };
  CHECK(mat("l").cd.x == Approx(0.6f / kPi));
  CHECK(mat("l").ca.x == Approx(0.6f));
  CHECK(is_black(mat("l").cs));
  CHECK(is_black(mat("mir").cd));
  CHECK(mat("mir").shininess == Mirror::kLocalShininess);
  CHECK(mat("mir").cs.x == Approx(0.9f * (Mirror::kLocalShininess + 2.f) / (2.f * kPi)));
  CHECK_FALSE(mat("ph").blinn);
  CHECK(mat("bp").blinn);
  CHECK(mat("ph").cs.x == Approx(0.5f * 22.f / (2.f * kPi)));
  CHECK(mat("bp").cs.x == Approx(0.5f * BlinnPhong::normalization(20.0)));
  LocalSettings classic;
  classic.normalized_specular = false;
  classic.lighting = LocalLighting::kPhong;
  LocalModel mc(*s, classic);
  for (std::uint32_t i = 0; i < s->materials.size(); ++i)
    if (s->materials[i].name == "bp") {
      CHECK(mc.material(i).cs.x == Approx(0.5f));
      CHECK_FALSE(mc.material(i).blinn);  // --lighting phong overrides the material's own model
    }
  CHECK(is_black(m.ambient_light()));
  LocalSettings env;
  env.ambient = LocalAmbient::kEnvironment;
  CHECK(LocalModel(*s, env).ambient_light().x == Approx(0.25f));
}

TEST_CASE("ambient from the environment reproduces the white furnace", "[local]") {
  auto s = load_scene(std::string(RENDEQ_SOURCE_DIR) + "/scenes/furnace.json", LoadOptions{std::make_pair(32, 32)});
  RenderSettings st;
  st.spp = 1;
  LocalSettings ls;
  ls.ambient = LocalAmbient::kEnvironment;
  Image im = render_local(*s, st, ls).image;
  int sphere = 0;
  for (const Color& c : im.px) {
    bool on_sphere = c.x < 0.9f;
    sphere += on_sphere;
    CHECK(c.x == (on_sphere ? 0.8f : 1.f));
  }
  CHECK(sphere > 100);
  ls.ambient = LocalAmbient::kScene;  // no "local" block: l_a = 0, the sphere is black
  Image dark = render_local(*s, st, ls).image;
  CHECK(dark.at(16, 16).x == 0.f);
}
