// The shading frame (math/frame.hpp) and the tangent every hit carries (scene/intersect.hpp): the
// frame is orthonormal and right-handed for any normal and tangent, keeps the tangent's direction,
// falls back to the tangent-free frame when the tangent is unusable, and a hit's dp/du lies in its
// surface (spheres: around the z axis; triangles: along the first edge).
#include <catch2/catch.hpp>
#include <pcg_random.hpp>
#include "rendeq/math/frame.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/math/warp.hpp"
#include "rendeq/scene/intersect.hpp"
#include "rendeq/scene/loader.hpp"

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
