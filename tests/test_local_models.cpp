// Tests of the local models (integrators/local.hpp): the matched conventions against the path
// tracer, the three shading modes, sphere tessellation, threads and the command line. The lighting
// formulas (specular models, halfway vector, light and material mapping, ambient) are in
// tests/test_local_models_lighting.cpp.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include "rendeq/film/metrics.hpp"
#include "rendeq/integrators/local.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/scene/intersect.hpp"
#include "rendeq/scene/loader.hpp"
#include "rendeq/scene/tessellate.hpp"
#include "local_models_support.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test_local;
namespace fs = std::filesystem;

namespace {

// Lambert only: floor, back wall, a box and an exact sphere.
std::string lambert_shapes() {
  return R"(
  "materials": {"white": {"type": "lambert", "albedo": [0.8, 0.7, 0.6]},
                "red": {"type": "lambert", "albedo": [0.7, 0.1, 0.1]}},
  "shapes": [
    {"type": "quad", "vertices": [[-3, 0, -3], [-3, 0, 3], [3, 0, 3], [3, 0, -3]], "material": "white"},
    {"type": "quad", "vertices": [[-3, 0, -2], [3, 0, -2], [3, 4, -2], [-3, 4, -2]], "material": "white"},
    {"type": "box", "material": "red", "transform": {"scale": [0.6, 0.8, 0.6], "rotate": {"axis": [0, 1, 0], "angle": 30}, "translate": [-1, 0.4, 0]}},
    {"type": "sphere", "center": [0.9, 0.7, 0.3], "radius": 0.7, "material": "red"}
  ])";
}

double max_rel_diff(const Image& a, const Image& b, double floor = 1e-6) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.px.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      double x = a.px[i][c], y = b.px[i][c];
      m = std::max(m, std::fabs(x - y) / std::max(floor, std::fabs(y)));
    }
  return m;
}

double lit_fraction(const Image& a) {
  std::size_t n = 0;
  for (const Color& c : a.px) n += max_component(c) > 0.f;
  return double(n) / double(a.px.size());
}

void check_matches_direct_unshadowed(const Scene& scene) {
  RenderSettings st;
  st.integrator = IntegratorKind::kDirect;
  st.effects.shadows = false;
  st.spp = 2;
  st.seed = 11;
  RenderResult pt = render(scene, st);
  LocalSettings ls;
  ls.shading = LocalShading::kPhong;
  st.integrator = IntegratorKind::kLocal;
  RenderResult lo = render_local(scene, st, ls);
  REQUIRE(lit_fraction(pt.image) > 0.3);  // the test sees something
  double d = max_rel_diff(lo.image, pt.image);
  INFO("largest relative difference " << d);
  CHECK(d <= 1e-6);
  // The comparison has teeth: the same scene with shadows differs.
  st.integrator = IntegratorKind::kDirect;
  st.effects.shadows = true;
  RenderResult shadowed = render(scene, st);
  CHECK(max_rel_diff(lo.image, shadowed.image) > 0.1);
}

}  // namespace

TEST_CASE("local diffuse equals the unshadowed direct path tracer, point light", "[local]") {
  auto s = scene_from(camera_json() + "," + lambert_shapes() +
                      R"(, "lights": [{"type": "point", "position": [1.5, 3.5, 2.5], "intensity": [8, 6, 5]}])");
  check_matches_direct_unshadowed(*s);
}

TEST_CASE("local diffuse equals the unshadowed direct path tracer, directional light, orthographic", "[local]") {
  auto s = scene_from(camera_json("orthographic") + "," + lambert_shapes() +
                      R"(, "lights": [{"type": "directional", "direction": [-0.5, -0.8, -1], "irradiance": [2, 1.5, 1]}])");
  check_matches_direct_unshadowed(*s);
}

TEST_CASE("local diffuse equals the unshadowed direct path tracer with interpolated vertex normals", "[local]") {
  // A bumpy height field in OBJ with smooth vertex normals (Phong shading interpolates them).
  fs::path dir = rendeq::test::test_temp_path("rendeq_test_local_obj");
  fs::create_directories(dir);
  {
    std::ofstream obj(dir / "bump.obj");
    const int N = 6;
    auto h = [](double x, double z) { return 0.3 * std::sin(2 * x) * std::cos(2 * z); };
    for (int i = 0; i <= N; ++i)
      for (int j = 0; j <= N; ++j) {
        double x = -1.5 + 3.0 * i / N, z = -1.5 + 3.0 * j / N;
        obj << "v " << x << " " << h(x, z) + 0.5 << " " << z << "\n";
        double dx = 0.6 * std::cos(2 * x) * std::cos(2 * z), dz = -0.6 * std::sin(2 * x) * std::sin(2 * z);
        obj << "vn " << -dx << " 1 " << -dz << "\n";
      }
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        int a = i * (N + 1) + j + 1, b = a + 1, c = a + N + 1, d = c + 1;
        obj << "f " << a << "//" << a << " " << b << "//" << b << " " << d << "//" << d << "\n";
        obj << "f " << a << "//" << a << " " << d << "//" << d << " " << c << "//" << c << "\n";
      }
  }
  // The scene is named in the OBJ's directory: a scene reads only files under its own
  // (docs/scene-format.md, "Files a scene reads").
  auto s = load_scene_from_string("{" + camera_json() + R"(, "materials": {"w": {"type": "lambert", "albedo": 0.75}},
    "shapes": [{"type": "mesh", "file": "bump.obj", "material": "w"}],
    "lights": [{"type": "point", "position": [1, 3, 2], "intensity": 10}]})", (dir / "scene.json").string());
  REQUIRE(!s->meshes[0].n.empty());
  RenderSettings st;
  st.integrator = IntegratorKind::kDirect;
  st.effects.shadows = false;
  st.spp = 2;
  RenderResult pt = render(*s, st);
  RenderResult lo = render_local(*s, st, LocalSettings{});
  REQUIRE(lit_fraction(pt.image) > 0.1);
  CHECK(max_rel_diff(lo.image, pt.image) <= 1e-6);
}

TEST_CASE("flat shading is constant over each triangle", "[local]") {
  auto s = scene_from(camera_json() + R"(,
    "materials": {"p": {"type": "phong", "kd": [0.5, 0.3, 0.2], "ks": 0.3, "shininess": 20}},
    "shapes": [{"type": "sphere", "center": [0, 0.8, 0], "radius": 1, "material": "p"},
               {"type": "quad", "vertices": [[-3, 0, -3], [-3, 0, 3], [3, 0, 3], [3, 0, -3]], "material": "p"}],
    "lights": [{"type": "point", "position": [2, 4, 3], "intensity": 20}])");
  RenderSettings st;
  st.spp = 1;
  st.seed = 3;
  auto values_per_triangle = [&](LocalShading shading) {
    LocalSettings ls;
    ls.shading = shading;
    ls.tessellation = 6;
    LocalModel model(*s, ls);
    RenderResult r = render_local(*s, st, ls);
    std::map<std::pair<unsigned, unsigned>, std::set<std::tuple<float, float, float>>> groups;
    const Camera& cam = s->camera;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        std::uint64_t pixel = std::uint64_t(y) * cam.width + x;
        BounceSampler film(st.sampler, st.seed, pixel, 0, 0);
        const Vec2 j = film.get2(kDimFilmX);
        SurfaceHit hit;
        if (!intersect(model.geometry(), cam.generate(x + j.x, y + j.y), hit)) continue;
        const Color& c = r.image.at(x, y);
        groups[{hit.geom, hit.prim}].insert({c.x, c.y, c.z});
      }
    return groups;
  };
  auto flat = values_per_triangle(LocalShading::kFlat);
  REQUIRE(flat.size() > 30);
  std::set<std::tuple<float, float, float>> distinct;
  for (auto& [tri, vals] : flat) {
    INFO("geometry " << tri.first << " triangle " << tri.second);
    CHECK(vals.size() == 1);
    distinct.insert(*vals.begin());
  }
  CHECK(distinct.size() > 20);  // and not one colour for everything
  // Teeth: Phong shading of the same triangles is not constant.
  auto phong = values_per_triangle(LocalShading::kPhong);
  std::size_t varying = 0;
  for (auto& [tri, vals] : phong) varying += vals.size() > 1;
  CHECK(varying > 10);
}

TEST_CASE("Gouraud shading equals Phong shading at the vertices", "[local]") {
  auto s = scene_from(camera_json() + R"(,
    "materials": {"p": {"type": "phong", "kd": [0.5, 0.3, 0.2], "ks": 0.4, "shininess": 15},
                  "b": {"type": "blinn_phong", "kd": [0.1, 0.3, 0.5], "ks": 0.4, "shininess": 40}},
    "shapes": [{"type": "sphere", "center": [-0.8, 0.8, 0], "radius": 0.7, "material": "p"},
               {"type": "sphere", "center": [0.8, 0.8, 0], "radius": 0.7, "material": "b"}],
    "local": {"ambient": [0.05, 0.05, 0.1]},
    "lights": [{"type": "point", "position": [2, 4, 3], "intensity": 20},
               {"type": "directional", "direction": [1, -1, -1], "irradiance": 0.5}])");
  for (LocalLighting lighting : {LocalLighting::kMaterial, LocalLighting::kPhong, LocalLighting::kBlinnPhong}) {
    LocalSettings ls;
    ls.lighting = lighting;
    ls.tessellation = 8;
    ls.shading = LocalShading::kGouraud;
    LocalModel gouraud(*s, ls);
    ls.shading = LocalShading::kPhong;
    LocalModel phong(*s, ls);
    REQUIRE(gouraud.geometry().meshes.size() == 2);
    double worst = 0.0, centre_diff = 0.0;
    int lit = 0;
    for (std::uint32_t mi = 0; mi < 2; ++mi) {
      const Mesh& m = gouraud.geometry().meshes[mi];
      for (std::uint32_t t = 0; t < m.idx.size() / 3; ++t) {
        for (int k = 0; k < 3; ++k) {
          Vec3 b(0.f);
          b[k] = 1.f;
          Vec3 wo = gouraud.view_dir(m.p[m.idx[3 * t + k]]);
          Color cg = gouraud.shade_triangle(mi, t, b, wo), cp = phong.shade_triangle(mi, t, b, wo);
          lit += max_component(cp) > 0.2f;
          for (int c = 0; c < 3; ++c) worst = std::max(worst, double(std::fabs(cg[c] - cp[c])) / std::max(1e-6f, cp[c]));
        }
        Vec3 b(1.f / 3.f);
        Vec3 p = (m.p[m.idx[3 * t]] + m.p[m.idx[3 * t + 1]] + m.p[m.idx[3 * t + 2]]) / 3.f;
        Vec3 wo = gouraud.view_dir(p);
        centre_diff = std::max(centre_diff, double(max_component(glm::abs(gouraud.shade_triangle(mi, t, b, wo) -
                                                                          phong.shade_triangle(mi, t, b, wo)))));
      }
    }
    INFO("lighting " << enum_name(lighting));
    CHECK(lit > 50);
    CHECK(worst <= 1e-6);
    CHECK(centre_diff > 1e-2);  // inside the triangles they differ
  }
}

TEST_CASE("Phong shading of a tessellated sphere converges to the exact sphere", "[local]") {
  auto s = scene_from(camera_json("pinhole", 48) + R"(,
    "materials": {"p": {"type": "phong", "kd": [0.5, 0.3, 0.2], "ks": 0.3, "shininess": 30}},
    "shapes": [{"type": "sphere", "center": [0, 0.8, 0], "radius": 1.1, "material": "p"}],
    "lights": [{"type": "point", "position": [2, 4, 3], "intensity": 20}])");
  RenderSettings st;
  st.spp = 2;
  LocalSettings ls;
  ls.shading = LocalShading::kPhong;
  ls.tessellation = 0;
  RenderResult exact = render_local(*s, st, ls);
  double prev = 1e30;
  std::vector<double> errs;
  for (int bands : {3, 6, 12, 24, 48, 96}) {
    ls.tessellation = bands;
    RenderResult r = render_local(*s, st, ls);
    double e = compare_images(r.image, exact.image).overall.rmse;
    errs.push_back(e);
    INFO("bands " << bands << " RMSE " << e);
    CHECK(e < prev);
    prev = e;
  }
  CHECK(errs.back() < 0.05 * errs.front());
  std::string line;
  for (double e : errs) line += " " + std::to_string(e);
  WARN("RMSE vs exact sphere, bands 3..96:" << line);
}

TEST_CASE("the tessellated sphere faces outward and lies on the sphere", "[local]") {
  Sphere sp{DVec3(1, 2, 3), 2.0, 0, -1, "s"};
  Mesh m = tessellate_sphere(sp, 5);
  CHECK(m.idx.size() / 3 == std::size_t(4 * 5 * 4));
  for (std::size_t t = 0; t < m.idx.size() / 3; ++t) {
    const Vec3 &a = m.p[m.idx[3 * t]], &b = m.p[m.idx[3 * t + 1]], &c = m.p[m.idx[3 * t + 2]];
    Vec3 n = glm::normalize(glm::cross(b - a, c - a));
    CHECK(glm::dot(n, (a + b + c) / 3.f - Vec3(sp.center)) > 0.f);
    CHECK(glm::dot(n, m.ng[t]) > 0.999f);
  }
  for (std::size_t i = 0; i < m.p.size(); ++i) {
    CHECK(glm::length(m.p[i] - Vec3(sp.center)) == Approx(2.0).epsilon(1e-6));
    CHECK(glm::length(m.n[i]) == Approx(1.0).epsilon(1e-6));
  }
  CHECK_THROWS(tessellate_sphere(sp, 1));
}

TEST_CASE("local renders do not depend on the thread count", "[local]") {
  auto s = load_scene(std::string(RENDEQ_SOURCE_DIR) + "/scenes/cornell-box-spheres.json", LoadOptions{std::make_pair(40, 40)});
  for (LocalShading sh : {LocalShading::kFlat, LocalShading::kGouraud, LocalShading::kPhong}) {
    RenderSettings st;
    st.spp = 2;
    LocalSettings ls;
    ls.shading = sh;
    ls.tessellation = 8;
    st.threads = 1;
    Image a = render_local(*s, st, ls).image;
    st.threads = 2;
    Image b = render_local(*s, st, ls).image;
    CHECK(a.px == b.px);
    CHECK(lit_fraction(a) > 0.5);
  }
}

TEST_CASE("rendeq render --integrator local on the command line", "[local]") {
  const std::string bin = RENDEQ_BINARY, scn = std::string(RENDEQ_SOURCE_DIR) + "/scenes/cornell-box-spheres.json";
  fs::path out = rendeq::test::test_temp_path("rendeq_test_local_cli.exr");
  auto run = [&](const std::string& args) {
    return std::system((bin + " render " + scn + " -q --resolution 24x24 --spp 1 -o " + out.string() + " " + args +
                        " > /dev/null 2>&1").c_str());
  };
  fs::remove(out);
  CHECK(run("--integrator local --lighting blinn-phong --shading gouraud --tessellation 6") == 0);
  CHECK(fs::exists(out));
  CHECK(WEXITSTATUS(run("--integrator local --shading smooth")) == 2);
  CHECK(WEXITSTATUS(run("--integrator local --tessellation 1")) == 2);
  CHECK(WEXITSTATUS(run("--shading flat")) == 2);  // needs --integrator local
}
