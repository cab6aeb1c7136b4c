// Instances (docs/meshes.md, "Instances"): an instance renders as a copy of its mesh with the same
// transform applied to the vertices, rays leaving an instance do not re-hit it, and bad instances are
// errors naming the scene, the JSON pointer and the problem.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <random>
#include "cli_support.hpp"
#include "uv_sphere.hpp"
#include "rendeq/integrators/render.hpp"
#include "rendeq/scene/intersect.hpp"
#include "rendeq/scene/loader.hpp"

using namespace rendeq;

namespace {

// A UV sphere with per-vertex normals (as tests/test_mesh_memory.cpp), slightly squashed so that
// its normals are not its positions.
std::string ball_obj(int slices, int stacks) {
  std::string s;
  char line[128];
  auto vert = [&](double x, double y, double z) {
    std::snprintf(line, sizeof line, "v %.7f %.7f %.7f\nvn %.7f %.7f %.7f\n", x, 0.7 * y, z, x, y / 0.7, z), s += line;
  };
  rendeq::test::uv_sphere(slices, stacks, vert, [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    std::snprintf(line, sizeof line, "f %u//%u %u//%u %u//%u\n", a + 1, a + 1, b + 1, b + 1, c + 1, c + 1), s += line;
  });
  return s;
}

const char* kTransform = R"({"scale": [0.8, 1.3, 0.9], "rotate": [{"axis": [1, 2, 0.5], "angle": 37}],
                             "translate": [0.3, -0.2, 0.1]})";

// A room (floor and back wall) with a quad light and a point light; `shapes` adds the objects.
std::string room(const std::string& shapes) {
  return R"({"camera": {"position": [0, 0.5, 4], "look_at": [0, 0, 0], "fov": 45, "resolution": [40, 32]},
    "materials": {"white": {"type": "lambert", "albedo": [0.7, 0.7, 0.7]},
                  "shiny": {"type": "phong", "kd": [0.3, 0.5, 0.2], "ks": [0.5, 0.3, 0.3], "shininess": 40}},
    "shapes": [)" + shapes + R"(,
      {"type": "quad", "vertices": [[-3, -1.2, 3], [3, -1.2, 3], [3, -1.2, -3], [-3, -1.2, -3]], "material": "white"},
      {"type": "quad", "vertices": [[-3, -1.2, -2], [3, -1.2, -2], [3, 3, -2], [-3, 3, -2]], "material": "white"},
      {"type": "quad", "vertices": [[-0.5, 2.5, -0.5], [0.5, 2.5, -0.5], [0.5, 2.5, 0.5], [-0.5, 2.5, 0.5]],
       "emission": {"radiance": [6, 6, 6]}}],
    "lights": [{"type": "point", "position": [2, 2, 2], "intensity": [3, 3, 3]}]})";
}

RenderResult render_scene(const std::string& path, int max_depth) {
  auto scene = load_scene(path);
  RenderSettings st;
  st.spp = 8;
  st.seed = 7;
  st.threads = 2;
  st.max_depth = max_depth;
  return render(*scene, st);
}

struct Diff {
  double max_rel = 0.0;  // the largest |a - b| / max(|a|, |b|, 1e-3) over pixels and channels
  double mean_rel = 0.0;  // |sum a - sum b| / sum a over the image
  long differing = 0;     // pixels not bit-identical
};
Diff compare(const Image& a, const Image& b) {
  Diff d;
  double sa = 0.0, sb = 0.0;
  for (std::size_t i = 0; i < a.px.size(); ++i) {
    bool same = true;
    for (int c = 0; c < 3; ++c) {
      const double x = a.px[i][c], y = b.px[i][c];
      sa += x, sb += y;
      same = same && x == y;
      d.max_rel = std::max(d.max_rel, std::fabs(x - y) / std::max({std::fabs(x), std::fabs(y), 1e-3}));
    }
    d.differing += !same;
  }
  d.mean_rel = std::fabs(sa - sb) / sa;
  return d;
}

}  // namespace

TEST_CASE("an instance renders as a copy with its transform applied to the vertices", "[instance]") {
  rendeq::testing::TempDir t("instances");
  t.write("ball.obj", ball_obj(48, 24));
  const std::string copy = t.write("copy.json", room(R"({"type": "mesh", "file": "ball.obj", "material": "shiny",
      "transform": )" + std::string(kTransform) + "}"));
  const std::string inst = t.write("inst.json", room(R"({"type": "mesh", "file": "ball.obj", "material": "shiny",
      "name": "ball", "visible": false}, {"type": "instance", "of": "ball", "transform": )" + std::string(kTransform) + "}"));
  auto si = load_scene(inst);
  CHECK(si->instances.size() == 1);
  CHECK(si->cost.instances == 1);
  // Direct light only: the instance's hit points differ from the copy's by rounding (Embree intersects
  // it in its own space), so pixels agree to float tolerance; measured in docs/meshes.md, "Instances".
  for (int depth : {1, -1}) {
    const Diff d = compare(render_scene(copy, depth).image, render_scene(inst, depth).image);
    INFO("depth " << depth << ": max rel " << d.max_rel << ", image rel " << d.mean_rel << ", differing " << d.differing);
    if (depth == 1) CHECK(d.max_rel < 1e-4);  // measured 7.7e-6
    CHECK(d.mean_rel < 1e-6);                 // measured 5.3e-8 (direct), 3.1e-8 (path)
  }
}

TEST_CASE("a shape that is also instanced renders itself bit-identically", "[instance]") {
  rendeq::testing::TempDir t("instances-self");
  t.write("ball.obj", ball_obj(32, 16));
  const std::string one = t.write("one.json", room(R"({"type": "mesh", "file": "ball.obj", "material": "shiny"})"));
  // The instance is far behind the camera, out of every camera and shadow ray of a direct render.
  const std::string both = t.write("both.json", room(R"({"type": "mesh", "file": "ball.obj", "material": "shiny",
      "name": "ball"}, {"type": "instance", "of": "ball", "transform": {"translate": [0, 0, 40]}})"));
  auto s = load_scene(both);
  REQUIRE(s->instances.size() == 2);  // the shape itself (an identity instance) and the copy
  CHECK(s->instances[0].identity);
  CHECK_FALSE(s->instances[1].identity);
  const Diff d = compare(render_scene(one, 1).image, render_scene(both, 1).image);
  CHECK(d.differing == 0);
}

TEST_CASE("rays leaving an instance do not re-hit it", "[instance]") {
  // Far from the origin, scaled and rotated: the hit's error box must hold the instance transform's
  // error (pbrt-v4, sec. 6.8.5) or spawned rays start inside the surface.
  rendeq::testing::TempDir t("instances-offset");
  t.write("ball.obj", ball_obj(24, 12));
  for (const char* tr : {R"({"scale": 300, "rotate": {"axis": [1, 1, 0], "angle": 33}, "translate": [4e4, -3e4, 2e4]})",
                         R"({"scale": [0.01, 0.02, 0.015], "rotate": {"axis": [0, 1, 1], "angle": 71}, "translate": [9e3, 0, 0]})",
                         R"({"matrix": [2, 0.5, 0, 1e5, 0, 1, 0.3, 0, 0.1, 0, 3, -1e5, 0, 0, 0, 1]})"}) {
    const std::string scene = t.write("s.json", R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]},
        "shapes": [{"type": "mesh", "file": "ball.obj", "name": "ball", "visible": false},
                   {"type": "instance", "of": "ball", "transform": )" + std::string(tr) + "}]}");
    auto s = load_scene(scene);
    const Vec3 c = 0.5f * (s->bounds_min + s->bounds_max);
    const float r = glm::length(s->bounds_max - s->bounds_min);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    int hits = 0, rehits = 0;
    for (int i = 0; i < 4000; ++i) {
      Vec3 d(u(rng), u(rng), u(rng));
      if (glm::length(d) < 1e-3f) continue;
      d = glm::normalize(d);
      Ray ray{c - 2.f * r * d, d, kInf};
      SurfaceHit h;
      if (!intersect(*s, ray, h)) continue;
      ++hits;
      for (float side : {1.f, -1.f}) {  // leave to either side, along a random direction there
        Vec3 w = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
        if (side * glm::dot(w, h.ng) < 0.f) w = -w;
        Ray out{offset_ray_origin(h.p, h.p_err, h.ng, w), w, kInf};
        SurfaceHit h2;
        if (intersect(*s, out, h2) && h2.prim == h.prim && h2.t < 1e-3f * r) ++rehits;
      }
    }
    INFO(tr);
    CHECK(hits > 1000);
    CHECK(rehits == 0);
  }
}

TEST_CASE("bad instances are errors naming the place", "[instance][badinput]") {
  rendeq::testing::TempDir t("instances-bad");
  t.write("ball.obj", ball_obj(8, 4));
  auto error = [&](const std::string& shapes) {
    const std::string p = t.write("bad.json", R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]},
        "materials": {"white": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}}, "shapes": [)" + shapes + "]}");
    try {
      load_scene(p);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string ball = R"({"type": "mesh", "file": "ball.obj", "name": "ball"}, )";
  auto expect = [&](const std::string& shapes, std::initializer_list<std::string> parts) {
    const std::string msg = error(shapes);
    INFO(shapes << " -> " << msg);
    CHECK(!msg.empty());
    CHECK(msg.rfind(t.path("bad.json"), 0) == 0);
    for (const auto& part : parts) CHECK(msg.find(part) != std::string::npos);
  };
  expect(ball + R"({"type": "instance", "of": "bal"})", {"/shapes/1/of", "unknown shape name 'bal'", "did you mean 'ball'"});
  expect(R"({"type": "instance", "of": "ball"})", {"/shapes/0/of", "no shape has a 'name'"});
  expect(R"({"type": "sphere", "name": "s"}, {"type": "instance", "of": "s"})", {"/shapes/1/of", "is a sphere"});
  expect(ball + R"({"type": "instance", "of": "ball", "name": "c"}, {"type": "instance", "of": "c"})",
         {"/shapes/2/of", "is an instance"});
  expect(ball + R"({"type": "box", "name": "ball"}, {"type": "instance", "of": "ball"})",
         {"/shapes/2/of", "ambiguous", "/shapes/0", "/shapes/1"});
  expect(R"({"type": "box", "name": "lamp", "emission": {"radiance": [1, 1, 1]}}, {"type": "instance", "of": "lamp"})",
         {"/shapes/1/of", "emits light", "not supported"});
  expect(R"({"type": "box", "name": "b", "visible": false, "emission": {"radiance": [1, 1, 1]}})",
         {"/shapes/0/visible", "cannot emit"});
  expect(ball + R"({"type": "instance", "of": "ball", "transform": {"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 0, 0, 0, 1]}})",
         {"/shapes/1/transform", "singular"});
  expect(ball + R"({"type": "instance", "of": "ball", "transform": {"scale": [1, 1, 1e-9]}})",
         {"/shapes/1/transform", "nearly singular"});
  expect(ball + R"({"type": "instance", "of": "ball", "transform": {"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0.5, 1]}})",
         {"/shapes/1/transform", "affine"});
  expect(ball + R"({"type": "instance", "of": "ball", "transform": {"translate": [1e999, 0, 0]}})", {"bad.json"});
  expect(ball + R"({"type": "instance", "of": "ball", "transform": {"translate": [NaN, 0, 0]}})", {"bad.json"});
  expect(ball + R"({"type": "instance", "of": "ball", "transform": {"scale": 3e38, "translate": [3e38, 0, 0]}})",
         {"/shapes/1/transform", "beyond single precision"});
  expect(ball + R"({"type": "instance", "of": "ball", "emission": {"radiance": [1, 1, 1]}})", {"/shapes/1/emission", "unknown key"});
  expect(ball + R"({"type": "instance", "of": "ball", "material": "whit"})", {"/shapes/1/material", "did you mean 'white'"});
  expect(ball + R"({"type": "instance", "of": 3})", {"/shapes/1/of"});
}

TEST_CASE("a hidden shape no instance copies is a warning", "[instance]") {
  rendeq::testing::TempDir t("instances-hidden");
  const std::string p = t.write("h.json", R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]},
      "shapes": [{"type": "box", "name": "b", "visible": false}, {"type": "box", "visible": false}],
      "lights": [{"type": "point", "position": [0, 2, 0], "intensity": [1, 1, 1]}]})");
  auto s = load_scene(p);
  std::string all;
  for (const auto& w : s->warnings) all += w + "\n";
  INFO(all);
  CHECK(all.find("/shapes/0: shape 'b' has \"visible\": false and no instance copies it") != std::string::npos);
  CHECK(all.find("/shapes/1: a shape with \"visible\": false and no 'name' cannot be instanced") != std::string::npos);
}
