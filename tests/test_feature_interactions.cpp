// Where the new features meet each other and the integrators (issues 15 and 18): textures under every
// integrator, on instances, on rotated spheres and on Assimp meshes (environment maps and instances,
// and a scene with all of them: tests/test_feature_interactions_scenes.cpp). Statistical comparisons:
// Welch's t on replica block means (bdpt_support.hpp), family-wise level 1 %, Bonferroni over every
// block and channel of the test; each is shown to catch a deliberately different scene.
#include <catch2/catch.hpp>
#include <cstring>
#include <regex>
#include <nlohmann/json.hpp>
#include "bdpt_support.hpp"
#include "cli_support.hpp"
#include "interactions_support.hpp"
#include "rendeq/integrators/bdpt.hpp"
#include "rendeq/integrators/effects.hpp"
#include "rendeq/io/output.hpp"

using namespace rendeq;
using namespace rendeq::test;
using rendeq::testing::TempDir;
using namespace rendeq::test::interactions;

namespace {

// An orthographic view of the square [-1, 1]^2 in z = 0 (16 x 16 pixels of 1/8) lit by a directional
// light straight down (E = 2): a Lambert surface of albedo a shows exactly a E / pi. The checker's
// cells (scale 4: 1/2 wide) fall on pixel edges, so every pixel sees one cell.
std::string flat_scene(const std::string& shapes, const std::string& extra_materials = "") {
  return R"({"camera": {"type": "orthographic", "position": [0,0,5], "look_at": [0,0,0], "height": 2, "resolution": [16,16]},
    "materials": {"tex": )" + std::string(kChecker) + extra_materials + R"(},
    "shapes": [)" + shapes + R"(],
    "lights": [{"type": "directional", "direction": [0,0,-1], "irradiance": 2}]})";
}
const std::string kTexQuad = R"({"type": "quad", "name": "q", "material": "tex", "vertices": [[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]]})";

std::string load_error(const TempDir& d, const std::string& json) {
  LoadOptions lo;
  lo.commit = false;
  try {
    load_scene_from_string(json, d.path("scene.json"), lo);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// Every pixel is 0.2 E/pi or 0.8 E/pi (relative 1e-5) and both occur; the count of the bright ones.
int checker_pixels(const Image& img, int& bad) {
  const double lo = 0.2 * 2 / M_PI, hi = 0.8 * 2 / M_PI;
  int bright = 0;
  bad = 0;
  for (const Color& c : img.px)
    for (int k = 0; k < 3; ++k) {
      if (std::fabs(c[k] - hi) < 1e-5 * hi) bright += k == 0;
      else if (std::fabs(c[k] - lo) >= 1e-5 * lo) ++bad;
    }
  return bright;
}

}  // namespace

TEST_CASE("a textured material: path, direct, local and bdpt read the texture, lighttrace renders it",
          "[interactions][texture]") {
  auto s = load_scene_from_string(flat_scene(kTexQuad), "test-scene.json");
  RenderSettings st;
  st.spp = 4, st.seed = 3, st.threads = 2;
  // bdpt: with an orthographic camera and a directional light only its s = 1 strategy sees the quad,
  // weight 1, so it too is exact (its vertices carry the BRDF at the hit, bsdf_at).
  for (IntegratorKind k : {IntegratorKind::kPath, IntegratorKind::kDirect, IntegratorKind::kLocal, IntegratorKind::kBdpt}) {
    st.integrator = k;
    int bad = 0;
    const int bright = checker_pixels(render(*s, st).image, bad);
    INFO(enum_name(k) << ": bright pixels " << bright << ", pixels of neither value " << bad);
    CHECK(bad == 0);
    CHECK(bright == 128);  // half of the 16 x 16: an untextured render has 0 or 256
  }
  // Flat and Gouraud take the material at the centroid / corners: not per pixel, but not refused.
  for (LocalShading sh : {LocalShading::kFlat, LocalShading::kGouraud}) {
    st.integrator = IntegratorKind::kLocal, st.local.shading = sh;
    CHECK_NOTHROW(render(*s, st));
  }
  // A pinhole camera and a point light (light tracing refuses an orthographic camera and a directional
  // light for their own reasons).
  std::string pj = std::regex_replace(flat_scene(kTexQuad), std::regex(R"x("type": "orthographic", (.*)"height": 2)x"), "$1\"fov\": 30");
  pj = std::regex_replace(pj, std::regex(R"x(\{"type": "directional"[^}]*\})x"), R"({"type": "point", "position": [0,0,2], "intensity": 5})");
  auto pinhole = load_scene_from_string(pj, "test-scene.json");
  // Their agreement with path on a textured scene: tests/test_bdpt_textures.cpp.
  for (IntegratorKind k : {IntegratorKind::kBdpt, IntegratorKind::kLightTrace}) {
    st.integrator = k;
    const std::string e = render_error(*pinhole, st);
    INFO(e);
    CHECK(e.empty());
  }
}

TEST_CASE("integrator auto chooses bdpt for caustics on a textured floor, not for a material no shape uses",
          "[interactions][auto]") {
  // A point light and a mirror sphere: caustics, bdpt's case, with a textured floor (bdpt reads textures).
  const std::string mirror = R"({"type": "sphere", "center": [0,0,0.5], "radius": 0.4, "material": "mirror"})";
  auto caustic = load_scene_from_string(
      R"({"camera": {"position": [0,-3,3], "look_at": [0,0,0], "fov": 40, "resolution": [8,8]},
          "materials": {"tex": )" + std::string(kChecker) + R"(, "mirror": {"type": "mirror"}},
          "shapes": [)" + kTexQuad + "," + mirror + R"(],
          "lights": [{"type": "point", "position": [1,-1,2], "intensity": 5}]})",
      "test-scene.json");
  const IntegratorChoice c = choose_integrator(*caustic);
  INFO(c.reason);
  CHECK(c.kind == IntegratorKind::kBdpt);
  RenderSettings st;
  st.spp = 2, st.integrator = IntegratorKind::kAuto;
  CHECK(render_error(*caustic, st).empty());
  // The same without the texture: bdpt too.
  auto plain = load_scene_from_string(
      R"({"camera": {"position": [0,-3,3], "look_at": [0,0,0], "fov": 40, "resolution": [8,8]},
          "materials": {"mirror": {"type": "mirror"}},
          "shapes": [{"type": "quad", "vertices": [[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]]},)" + mirror + R"(],
          "lights": [{"type": "point", "position": [1,-1,2], "intensity": 5}]})",
      "test-scene.json");
  CHECK(choose_integrator(*plain).kind == IntegratorKind::kBdpt);
  // A mirror material that no shape uses is no sharp surface.
  auto unused = load_scene_from_string(
      R"({"camera": {"position": [0,-3,3], "look_at": [0,0,0], "fov": 40, "resolution": [8,8]},
          "materials": {"mirror": {"type": "mirror"}},
          "shapes": [{"type": "quad", "vertices": [[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]]}],
          "lights": [{"type": "point", "position": [1,-1,2], "intensity": 5}]})",
      "test-scene.json");
  CHECK(choose_integrator(*unused).kind == IntegratorKind::kPath);
}

TEST_CASE("a textured instance reads the copied shape's texture coordinates", "[interactions][texture][instance]") {
  // The quad rotated 90 degrees about z and moved by one cell, as an instance and as a copy of its
  // vertices in the same order (the same texture coordinates at the same corners).
  const std::string tr = R"({"rotate": {"axis": [0,0,1], "angle": 90}, "translate": [0.5, 0, 0]})";
  auto inst = load_scene_from_string(
      flat_scene(R"({"type": "quad", "name": "q", "visible": false, "material": "tex",
                     "vertices": [[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]]},
                    {"type": "instance", "of": "q", "transform": )" + tr + "}"),
      "test-scene.json");
  // (x, y) -> (-y + 0.5, x): the corners of the copy.
  auto copy = load_scene_from_string(
      flat_scene(R"({"type": "quad", "material": "tex", "vertices": [[1.5,-1,0],[1.5,1,0],[-0.5,1,0],[-0.5,-1,0]]})"),
      "test-scene.json");
  // The broken case: the same copy with its corners listed from another one (texture turned by 90
  // degrees), which a wrong instance texture lookup would look like.
  auto turned = load_scene_from_string(
      flat_scene(R"({"type": "quad", "material": "tex", "vertices": [[1.5,1,0],[-0.5,1,0],[-0.5,-1,0],[1.5,-1,0]]})"),
      "test-scene.json");
  RenderSettings st;
  st.spp = 4, st.seed = 5, st.threads = 2;
  const Image a = render(*inst, st).image, b = render(*copy, st).image, c = render(*turned, st).image;
  auto differing = [](const Image& x, const Image& y) {
    int n = 0;
    for (std::size_t i = 0; i < x.px.size(); ++i)
      n += std::fabs(x.px[i].x - y.px[i].x) > 1e-4f * std::max(std::fabs(y.px[i].x), 1e-3f);
    return n;
  };
  int bad = 0;
  CHECK(checker_pixels(b, bad) == 96);  // 12 of 16 columns covered, half of them bright
  CHECK(differing(a, b) == 0);
  CHECK(differing(c, b) > 50);  // the broken case differs
}

TEST_CASE("a textured instance of a shape without texture coordinates is refused", "[interactions][texture][instance]") {
  // Before the fix in instance_shape.cpp, the instance's override material was not checked as a shape's
  // own is (Loader::check_shape_uvs): every hit silently read the texel at (0, 0).
  TempDir d("interactions-inst-uv");
  const std::string e = load_error(
      d, flat_scene(R"({"type": "triangles", "name": "t", "visible": false, "vertices": [[-1,-1,0],[1,-1,0],[1,1,0]],
                        "indices": [0,1,2]}, {"type": "instance", "of": "t", "material": "tex"})"));
  INFO(e);
  CHECK(e.find("/shapes/1/material") != std::string::npos);
  CHECK(e.find("no texture coordinates") != std::string::npos);
  // The same instance untextured loads.
  CHECK(load_error(d, flat_scene(R"({"type": "triangles", "name": "t", "visible": false,
                                     "vertices": [[-1,-1,0],[1,-1,0],[1,1,0]], "indices": [0,1,2]},
                                    {"type": "instance", "of": "t"})")) == "");
}

// A PLY quad with per-vertex s, t: rendeq's Assimp reader keeps them (src/scene/mesh_assimp.cpp), so a
// textured PLY loads; without s, t it is refused. The message first blamed an OBJ ("its OBJ needs a 'vt'
// on every face"); b45d0ea named the file type; now it names what the PLY lacks.
TEST_CASE("a textured PLY mesh reads its s, t, and without them is refused with a message about its own format",
          "[interactions][texture]") {
  TempDir d("interactions-ply");
  d.write("q.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                   "property float s\nproperty float t\nelement face 1\nproperty list uchar int vertex_indices\n"
                   "end_header\n-1 -1 0 0 0\n1 -1 0 1 0\n1 1 0 1 1\n-1 1 0 0 1\n4 0 1 2 3\n");
  CHECK(load_error(d, flat_scene(R"({"type": "mesh", "file": "q.ply", "material": "tex"})")) == "");
  d.write("n.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\n"
                   "end_header\n-1 -1 0\n1 -1 0\n1 1 0\n-1 1 0\n4 0 1 2 3\n");
  const std::string e = load_error(d, flat_scene(R"({"type": "mesh", "file": "n.ply", "material": "tex"})"));
  INFO(e);
  REQUIRE(!e.empty());
  CHECK(e.find("no texture coordinates") != std::string::npos);
  CHECK(e.find("PLY file has no vertex properties s, t") != std::string::npos);
  CHECK(e.find("OBJ") == std::string::npos);
}

// integrator_warnings (light_trace_warnings, src/integrators/bdpt.cpp) warned of every delta material for lighttrace, used or
// not: a mirror material that no shape uses gave the warning "renders it black where the camera sees
// it" for a scene with no mirror at all; now only the materials shapes use.
TEST_CASE("lighttrace says nothing of a mirror material that no shape uses", "[interactions][bdpt]") {
  auto s = load_scene_from_string(
      R"({"camera": {"position": [0,0,4], "look_at": [0,0,0], "fov": 40, "resolution": [8,8]},
          "materials": {"mirror": {"type": "mirror"}},
          "shapes": [{"type": "quad", "vertices": [[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]]}],
          "lights": [{"type": "point", "position": [0,1,2], "intensity": 5}]})",
      "test-scene.json");
  const std::vector<std::string> w = integrator_warnings(*s, IntegratorKind::kLightTrace);
  INFO((w.empty() ? "" : w[0]));
  CHECK(w.empty());
}

// A sphere's "transform" may rotate it (scene_builder.hpp, shape_sphere); its texture coordinates
// were taken from the world-space normal about +z (texcoord.cpp, sphere_st), so a textured sphere
// rotated 90 degrees about x rendered bit for bit as the unrotated one. Fixed by ff55437 (the sphere
// keeps its rotation for its texture coordinates).
TEST_CASE("a rotated textured sphere turns its texture", "[interactions][texture]") {
  auto sphere = [](const std::string& transform) {
    return load_scene_from_string(
        R"({"camera": {"type": "orthographic", "position": [0,0,5], "look_at": [0,0,0], "height": 2.4, "resolution": [16,16]},
            "materials": {"tex": {"type": "lambert", "albedo": {"checker": {"a": 0.2, "b": 0.8}, "scale": [8, 4]}}},
            "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "tex")" + transform + R"(}],
            "lights": [{"type": "directional", "direction": [0,0,-1], "irradiance": 2}]})",
        "test-scene.json");
  };
  RenderSettings st;
  st.spp = 4, st.seed = 9;
  const Image a = render(*sphere(""), st).image;
  const Image b = render(*sphere(R"(, "transform": {"rotate": {"axis": [1,0,0], "angle": 90}})"), st).image;
  CHECK(std::memcmp(a.px.data(), b.px.data(), a.px.size() * sizeof(Color)) != 0);
}
