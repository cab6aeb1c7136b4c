// The shading frame (math/frame.hpp) and the tangent every hit carries (scene/intersect.hpp): the
// frame is orthonormal and right-handed for any normal and tangent, keeps the tangent's direction,
// falls back to the tangent-free frame when the tangent is unusable, and a hit's dp/du lies in its
// surface (spheres: around the z axis; triangles: dp/du of their texture coordinates, shared by a
// quad's two triangles and by an instance and its copy, and none on a mesh without uvs).
#include <catch2/catch.hpp>
#include <algorithm>
#include <pcg_random.hpp>
#include "rendeq/math/frame.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/math/warp.hpp"
#include "rendeq/scene/intersect.hpp"
#include "rendeq/scene/loader.hpp"
#include "rendeq/scene/texcoord.hpp"
#include "cli_support.hpp"

using namespace rendeq;

namespace {
void check_orthonormal(const Frame& f) {
  CHECK(glm::length(f.x) == Approx(1.f).epsilon(1e-5));
  CHECK(glm::length(f.y) == Approx(1.f).epsilon(1e-5));
  CHECK(std::abs(glm::dot(f.x, f.y)) < 1e-5f);
  CHECK(std::abs(glm::dot(f.x, f.z)) < 1e-5f);
  CHECK(std::abs(glm::dot(f.y, f.z)) < 1e-5f);
  CHECK(glm::dot(glm::cross(f.x, f.y), f.z) == Approx(1.f).epsilon(1e-5));  // right-handed
}
}  // namespace

TEST_CASE("frame: from_z_tangent is orthonormal and keeps the tangent's direction", "[frame][sanitize]") {
  pcg32 rng(3);
  auto u = [&] { return to_unit_float(rng()); };
  for (int i = 0; i < 10000; ++i) {
    const Vec3 n = warp::uniform_sphere(Vec2(u(), u()));
    const Vec3 t = warp::uniform_sphere(Vec2(u(), u())) * std::exp2(float(int(rng() % 80) - 40));  // any scale
    INFO(i);
    const Frame f = Frame::from_z_tangent(n, t);
    check_orthonormal(f);
    CHECK(f.z == n);
    const Vec3 tp = t - glm::dot(n, t) * n;
    if (glm::length(tp) > 0.05f * glm::length(t)) CHECK(glm::dot(f.x, glm::normalize(tp)) == Approx(1.f).epsilon(1e-5));
    // Local <-> world round trip.
    const Vec3 v = warp::uniform_sphere(Vec2(u(), u()));
    const Vec3 back = f.to_world(f.to_local(v));
    for (int c = 0; c < 3; ++c) CHECK(back[c] == Approx(v[c]).margin(1e-5));
  }
}

TEST_CASE("frame: an unusable tangent gives the tangent-free frame", "[frame][sanitize]") {
  const Vec3 n = glm::normalize(Vec3(0.2f, -0.5f, 0.8f));
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (const Vec3& t : {Vec3(0.f), n, -3.f * n, n + Vec3(1e-5f, 0.f, 0.f), Vec3(nan, 0.f, 0.f), Vec3(inf, 1.f, 0.f)}) {
    INFO(t.x << " " << t.y << " " << t.z);
    const Frame f = Frame::from_z_tangent(n, t), g = Frame::from_z(n);
    CHECK(f.x == g.x);
    CHECK(f.y == g.y);
    CHECK(f.z == g.z);
  }
}

TEST_CASE("frame: a hit's dp/du lies in its surface", "[frame][sanitize]") {
  const std::string text = R"({"camera": {"type": "pinhole", "position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0],
      "fov": 40, "resolution": [8, 8]},
    "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1},
               {"type": "quad", "vertices": [[-2, -2, -3], [2, -2, -3], [2, 2, -3], [-2, 2, -3]]}]})";
  auto scene = load_scene_from_string(text, "frame.json");
  pcg32 rng(5);
  auto u = [&] { return to_unit_float(rng()); };
  int spheres = 0, quads = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 d = glm::normalize(Vec3(u() - 0.5f, u() - 0.5f, -1.f));
    SurfaceHit hit;
    if (!intersect(*scene, Ray{Vec3(0.f, 0.f, 5.f), d, kInf}, hit)) continue;
    INFO(i);
    const float len = glm::length(hit.dpdu);
    REQUIRE(len > 0.f);
    CHECK(std::abs(glm::dot(hit.dpdu, hit.ng)) < 1e-4f * len);
    if (hit.p.z > -2.9f) {
      ++spheres;
      CHECK(hit.dpdu.z == 0.f);  // around the z axis
    } else {
      ++quads;
    }
  }
  CHECK(spheres > 100);
  CHECK(quads > 100);
}

TEST_CASE("frame: a quad's two triangles share their tangent, dp/du of the quad's uvs", "[frame][aniso]") {
  // A tilted quad, split along v0-v2 into (v0, v1, v2) and (v0, v2, v3), uv (0,0) (1,0) (1,1) (0,1) at
  // its corners: dp/du is v1 - v0 on the first triangle and v2 - v3 on the second, the same direction
  // on a parallelogram (the first edge would give the diagonal v2 - v0 on the second: the seam of an
  // anisotropic BRDF). First a parallelogram, then a non-planar quad.
  const Vec3 v0(-1.f, -1.2f, -0.3f), a(2.1f, 0.3f, 0.5f), b(-0.05f, 2.f, -0.3f);
  const Vec3 corners[2][4] = {{v0, v0 + a, v0 + a + b, v0 + b},
                              {v0, v0 + a, v0 + a + b + Vec3(0.1f, 0.f, 0.4f), v0 + b}};
  for (const auto& v : corners) {
    auto point = [](const Vec3& p) { return "[" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + "]"; };
    const std::string text = R"({"camera": {"type": "pinhole", "position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0],
        "fov": 40, "resolution": [8, 8]},
      "shapes": [{"type": "quad", "vertices": [)" + point(v[0]) + ", " + point(v[1]) + ", " + point(v[2]) + ", " + point(v[3]) + "]}]}";
    auto scene = load_scene_from_string(text, "quad.json");
    int hits[2] = {0, 0};
    pcg32 rng(9);
    auto u = [&] { return to_unit_float(rng()); };
    for (int i = 0; i < 400; ++i) {
      SurfaceHit hit;
      const Vec3 target(2.f * u() - 1.f, 2.f * u() - 1.f, 0.f);
      if (!intersect(*scene, Ray{Vec3(0.f, 0.f, 5.f), glm::normalize(target - Vec3(0.f, 0.f, 5.f)), kInf}, hit)) continue;
      ++hits[hit.prim & 1];
      INFO("triangle " << hit.prim);
      const Vec3 want = glm::normalize(hit.prim == 0 ? v[1] - v[0] : v[2] - v[3]);
      CHECK(glm::dot(glm::normalize(hit.dpdu), want) > 1.f - 1e-5f);
      if (v[2] == v0 + a + b) CHECK(glm::dot(glm::normalize(hit.dpdu), glm::normalize(a)) > 1.f - 1e-5f);
    }
    CHECK(hits[0] > 50);
    CHECK(hits[1] > 50);
  }
}

TEST_CASE("frame: dp/du of a triangle's uvs, and none for a mesh without uvs", "[frame][aniso]") {
  // p = p2 + (u - u2) dp/du + (v - v2) dp/dv with dp/du = (2, 0, 0), dp/dv = (0, 0, 3), uvs in any order.
  const Vec3 dpdu(2.f, 0.f, 0.f), dpdv(0.f, 0.f, 3.f), o(1.f, 2.f, 3.f);
  const Vec2 uv[3] = {Vec2(0.1f, 0.7f), Vec2(0.9f, 0.2f), Vec2(0.4f, 0.95f)};
  Vec3 p[3];
  for (int k = 0; k < 3; ++k) p[k] = o + uv[k].x * dpdu + uv[k].y * dpdv;
  const Vec3 got = triangle_dpdu(p[0], p[1], p[2], uv[0], uv[1], uv[2]);
  CHECK(got.x == Approx(2.f).epsilon(1e-5));
  CHECK(std::abs(got.y) < 1e-5f);
  CHECK(std::abs(got.z) < 1e-5f);
  // Collinear uvs: no tangent (the frame falls back to the normal's).
  CHECK(triangle_dpdu(p[0], p[1], p[2], Vec2(0.f), Vec2(0.5f), Vec2(1.f)) == Vec3(0.f));
  // A mesh without uvs: no tangent on any triangle, so coplanar triangles share their frame.
  rendeq::testing::TempDir t("frame-no-uv");
  t.write("m.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n");
  const std::string path = t.write("s.json", R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [{"type": "mesh", "file": "m.obj"}]})");
  auto scene = load_scene(path);
  for (float x : {0.5f, -0.5f}) {
    SurfaceHit hit;
    REQUIRE(intersect(*scene, Ray{Vec3(x, -0.2f * x, 5.f), Vec3(0.f, 0.f, -1.f), kInf}, hit));
    CHECK(hit.dpdu == Vec3(0.f));
  }
  auto others = [](const Scene& sc) {  // warnings besides "no lights" (these scenes have none)
    return std::count_if(sc.warnings.begin(), sc.warnings.end(), [](const std::string& w) { return w.find("no lights") == std::string::npos; });
  };
  CHECK(others(*scene) == 0);
  // An anisotropic material there is said to turn arbitrarily; on a quad (it has uvs) it is not.
  const std::string aniso = R"({"type": "ggx", "roughness_u": 0.1, "roughness_v": 0.3})";
  auto warned = load_scene(t.write("a.json", R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [{"type": "mesh", "file": "m.obj", "material": )" + aniso + "}]}"));
  REQUIRE(others(*warned) == 1);
  CHECK(warned->warnings[0].find("/shapes/0: material") != std::string::npos);
  CHECK(warned->warnings[0].find("is anisotropic but this shape has no texture coordinates") != std::string::npos);
  auto quad = load_scene(t.write("q.json", R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [{"type": "quad", "vertices": [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], "material": )" + aniso + "}]}"));
  CHECK(others(*quad) == 0);
}
