// Area lights sampled by solid angle (spherical triangles and rectangles, with the area fallback):
// statistical tests of sample_light against light_pdf (tests/light_harness.hpp), closed-form solid
// angles, robustness, the loader's quad lights, and NEE against BSDF sampling in a render.
#include <catch2/catch.hpp>
#include "light_harness.hpp"
#include "rendeq/scene/loader.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::lighttest;

namespace {

constexpr double kScales[] = {1.0, 1e-4, 1e5};

// T = the chi-square tests of the suite below: every statistical case at every scale.
std::size_t suite_tests() { return statistical_cases(1.0).size() * std::size(kScales); }

Light quad_light(DVec3 c, DVec3 ex, DVec3 ey, bool two_sided = false) {
  Vec3 v[4] = {Vec3(c), Vec3(c + ex), Vec3(c + ex + ey), Vec3(c + ey)};
  Light l;
  REQUIRE(make_quad_light(v, Emission{Color(1.f), two_sided}, l));
  return l;
}

}  // namespace

TEST_CASE("light samplers: chi-square, mass and pdf consistency, near to far, grazing, behind", "[lights]") {
  const double level = bsdftest::sidak_level(kAlpha, suite_tests());
  std::uint64_t seed = 1;
  for (double scale : kScales)
    for (const Case& c : statistical_cases(scale)) {
      Result r = run_case(c, library_sampler(c.light), level, seed++);
      INFO(c.name << " at scale " << scale << " (per-test level " << level << "): " << r.summary());
      CHECK(r.failures.empty());
      CHECK(r.returned == r.samples);  // front-facing (or two-sided): every sample contributes
    }
}

TEST_CASE("light samplers: the rule (solid angle where it pays, area elsewhere) is the same in sampler and pdf", "[lights]") {
  // The cases cover every branch: solid-angle sampling, area sampling by the cheap rule (the light
  // looks small: first-order solid angle below kSolidAngleRule), and the exact solid angle's own
  // fallback above kMaxSolidAngle.
  int spherical = 0, by_rule = 0, small = 0, huge = 0;
  for (const Case& c : statistical_cases(1.0)) {
    const double omega = light_solid_angle(c.light, c.p_ref);
    INFO(c.name << ": omega " << omega << ", first order " << approx_solid_angle(c.light, c.p_ref));
    if (!solid_angle_pays(c.light, c.p_ref)) ++by_rule;
    else (omega < spherical::kMinSolidAngle ? small : omega > spherical::kMaxSolidAngle ? huge : spherical) += 1;
    CHECK((sampled_solid_angle(c.light, c.p_ref) > 0.0) == (solid_angle_pays(c.light, c.p_ref) && spherical::use_solid_angle(omega)));
    if (c.name.find("far") != std::string::npos || c.name.find("distant") != std::string::npos)
      CHECK_FALSE(solid_angle_pays(c.light, c.p_ref));
    if (c.name.find("touching") != std::string::npos) CHECK(omega > spherical::kMaxSolidAngle);
    if (c.name.find("near") != std::string::npos) CHECK(sampled_solid_angle(c.light, c.p_ref) > 0.0);
  }
  CHECK(spherical >= 4);
  CHECK(by_rule >= 4);
  CHECK(huge == 2);
  CHECK(small == 0);  // a light that small in solid angle is below the rule too
  // The first-order solid angle is the exact one in the far field.
  Light far = quad_light({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  for (double d : {1e2, 1e3, 1e4})
    CHECK(approx_solid_angle(far, Vec3(0.5f, 0.5f, float(d))) == Approx(light_solid_angle(far, Vec3(0.5f, 0.5f, float(d)))).epsilon(1e-3));
  // Below the rule light_pdf is the area density d^2 / (A |cos|) (here A = 1, cos = 1 at the centre).
  {
    Scene s;
    s.lights.push_back(far);
    const Vec3 p(0.5f, 0.5f, 10.f);
    REQUIRE_FALSE(solid_angle_pays(far, p));
    CHECK(light_pdf(s, 0, p, Vec3(0, 0, -1), 10.f, far.n) == Approx(100.f).epsilon(1e-6));
  }
  // In the solid-angle branch the pdf is 1/omega whatever the direction.
  Light q = quad_light({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  Scene s;
  s.lights.push_back(q);
  Vec3 p(0.3f, 0.4f, 0.5f);  // in front of it: its normal is (1,0,0) x (0,1,0) = +z
  double omega = light_solid_angle(q, p);
  REQUIRE(spherical::use_solid_angle(omega));
  CHECK(light_pdf(s, 0, p, glm::normalize(Vec3(0.1f, 0.2f, -0.5f)), 0.5f, q.n) == float(1.0 / omega));
}

TEST_CASE("light samplers: a one-sided light seen from behind or edge-on gives nothing", "[lights]") {
  for (const Case& c0 : statistical_cases(1.0)) {
    if (c0.name.find("behind") == std::string::npos) continue;
    Case c = c0;
    c.light.two_sided = false;
    Scene s;
    s.lights.push_back(c.light);
    pcg32 rng(7);
    for (int i = 0; i < 1000; ++i) {
      LightSample ls;
      CHECK_FALSE(sample_light(s, 0, c.p_ref, Vec2(bsdftest::next_float(rng), bsdftest::next_float(rng)), ls));
    }
    double err = 0;
    CHECK(surface_mass(c.light, c.p_ref, library_sampler(c.light), err) == 0.0);
  }
  // Exactly in the plane of a one-sided light (z = 0, exact coordinates): no sample, pdf 0.
  Light lights[2];
  lights[0] = quad_light({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  make_triangle_light(Vec3(0), Vec3(1, 0, 0), Vec3(0, 1, 0), Emission{Color(1.f), false}, lights[1]);
  for (const Light& l : lights) {
    Scene s;
    s.lights.push_back(l);
    for (Vec3 p : {Vec3(2.f, 0.5f, 0.f), Vec3(0.25f, 0.25f, 0.f), Vec3(-1.f, -3.f, 0.f)}) {
      LightSample ls;
      CHECK_FALSE(sample_light(s, 0, p, Vec2(0.3f, 0.6f), ls));
      CHECK(light_pdf(s, 0, p, glm::normalize(Vec3(light_centroid(l)) - p), 1.f, l.n) == 0.f);
    }
  }
}

TEST_CASE("solid angles: closed forms, the far field, and the quad as two triangles", "[lights]") {
  // The octant triangle (1,0,0), (0,1,0), (0,0,1) subtends pi/2 at the origin.
  DVec3 a(1, 0, 0), b(0, 1, 0), c(0, 0, 1);
  CHECK(spherical::triangle_solid_angle(a, b, c, spherical::triple_product(a, b - a, c - a)) ==
        Approx(M_PI / 2).epsilon(1e-14));
  // A rectangle a x b seen from height h above a corner: atan(ab / (h sqrt(a^2 + b^2 + h^2)))
  // [Gardner & Knoll 1956 / the standard closed form for a rectangle's solid angle].
  for (double h : {0.01, 0.3, 1.0, 7.0, 1e3}) {
    double x = 0.7, y = 0.4;
    Light q = quad_light({0, 0, 0}, {x, 0, 0}, {0, y, 0});
    double exact = std::atan(x * y / (h * std::sqrt(x * x + y * y + h * h)));
    INFO("h = " << h);
    CHECK(light_solid_angle(q, Vec3(0, 0, float(h))) == Approx(exact).epsilon(1e-6));
  }
  // The quad equals the sum of its two triangles, from any side and distance; and in the far field
  // omega = A cos(theta) / d^2 (1 + O((size/d)^2)), where the plain a.(b x c) would cancel.
  Light q = quad_light({0.2, -0.1, 0.3}, {0.9, 0.2, 0}, {-0.2 * 0.6, 0.9 * 0.6, 0.1});
  Vec3 tri1[3] = {q.p, q.p1, q.p2}, tri2[3] = {q.p, q.p2, q.p3};
  for (Vec3 d : {Vec3(0.1f, 0.2f, 0.9f), Vec3(-3.f, 1.f, 0.2f), Vec3(0.f, 0.f, -1.f)})
    for (float dist : {0.05f, 1.f, 30.f, 1e4f}) {
      Vec3 p = Vec3(light_centroid(q)) + dist * glm::normalize(d);
      Light t1, t2;
      make_triangle_light(tri1[0], tri1[1], tri1[2], Emission{Color(1.f), true}, t1);
      make_triangle_light(tri2[0], tri2[1], tri2[2], Emission{Color(1.f), true}, t2);
      double oq = light_solid_angle(q, p), ot = light_solid_angle(t1, p) + light_solid_angle(t2, p);
      INFO("distance " << dist << ": quad " << oq << ", two triangles " << ot);
      CHECK(oq == Approx(ot).epsilon(1e-6));  // the quad's v2 is rounded to float; the rectangle is exact
      if (dist >= 1e4f) {
        DVec3 r = DVec3(p) - light_centroid(q);
        double far = q.area * std::fabs(glm::dot(glm::normalize(r), DVec3(q.n))) / glm::dot(r, r);
        CHECK(oq == Approx(far).epsilon(1e-6));
        CHECK(ot == Approx(far).epsilon(1e-6));
      }
    }
}

TEST_CASE("light samplers: the warps are continuous in u (stratified points stay stratified)", "[lights]") {
  // The largest angle between the directions of neighbouring u on a grid of step h: a continuous
  // warp's shrinks with h (at least as sqrt(h): Arvo's map is Hoelder-1/2 at vertex B, where the
  // line u.y = 0 collapses), a jump (a piecewise map whose pieces do not meet) keeps its size.
  for (const Case& c : statistical_cases(1.0)) {
    // Area sampling 0.002 above the light: the direction turns by ~1 rad within a grid step there.
    if (light_solid_angle(c.light, c.p_ref) > spherical::kMaxSolidAngle) continue;
    Scene s;
    s.lights.push_back(c.light);
    int failed = 0;
    auto max_step = [&](int n) {
      double worst = 0;
      std::vector<Vec3> prev(n + 1), cur(n + 1);
      for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
          Vec2 u(std::min(float(i) / n, 0.99999994f), std::min(float(j) / n, 0.99999994f));
          LightSample ls;
          failed += !sample_light(s, 0, c.p_ref, u, ls);
          if (i > 0) worst = std::max(worst, double(glm::length(ls.wi - cur[i - 1])));
          if (j > 0) worst = std::max(worst, double(glm::length(ls.wi - prev[i])));
          cur[i] = ls.wi;
        }
        std::swap(prev, cur);
      }
      return worst;
    };
    double coarse = max_step(64), fine = max_step(256);
    INFO(c.name << ": largest step " << coarse << " at h = 1/64, " << fine << " at h = 1/256");
    CHECK(failed == 0);
    CHECK(fine < 0.6 * coarse);
  }
}

TEST_CASE("light samplers never return NaN: degenerate, in-plane, on-vertex, tiny and far", "[lights]") {
  std::vector<Light> lights;
  for (double scale : {1e-4, 1.0, 1e5}) {
    for (bool two : {false, true}) {
      lights.push_back(quad_light(DVec3(scale), DVec3(scale, 0, 0), DVec3(0, 2 * scale, 0), two));
      Light t;
      make_triangle_light(Vec3(0), Vec3(float(scale), 0, 0), Vec3(0, float(scale), 0), Emission{Color(1.f), two}, t);
      lights.push_back(t);
      // A needle: nearly collinear vertices.
      make_triangle_light(Vec3(0), Vec3(float(scale), 0, 0), Vec3(float(2 * scale), float(1e-6 * scale), 0),
                          Emission{Color(1.f), two}, t);
      lights.push_back(t);
    }
  }
  const Vec2 us[] = {Vec2(0.f), Vec2(0.99999994f), Vec2(0.f, 0.99999994f), Vec2(0.99999994f, 0.f), Vec2(0.5f)};
  for (const Light& l : lights) {
    Scene s;
    s.lights.push_back(l);
    float size = glm::length(l.p1 - l.p);
    Vec3 c = Vec3(light_centroid(l));
    std::vector<Vec3> refs = {l.p, l.p1, c, c + 1e-7f * size * l.n, c - 1e-7f * size * l.n,
                              c + 2.f * (l.p1 - l.p),                            // in the plane, outside
                              l.p + 0.5f * (l.p1 - l.p) + 1e-3f * size * l.n,  // over an edge
                              c + 1e6f * size * glm::normalize(l.n + Vec3(0.3f)), c + 3e-3f * size * l.n};
    for (const Vec3& p : refs)
      for (Vec2 u : us) {
        LightSample ls;
        bool ok = sample_light(s, 0, p, u, ls);
        float q = light_pdf(s, 0, p, glm::normalize(c - p + Vec3(1e-30f)), glm::length(c - p), l.n);
        CHECK(std::isfinite(q));
        CHECK(std::isfinite(light_solid_angle(l, p)));
        if (!ok) continue;
        INFO("light type " << int(l.type) << " size " << size << " p " << p.x << " " << p.y << " " << p.z);
        CHECK(is_finite(ls.wi));
        CHECK(is_finite(ls.p));
        CHECK(std::isfinite(ls.pdf));
        CHECK(ls.pdf > 0.f);
      }
  }
}

TEST_CASE("the loader makes one light of an emitting rectangle, two of any other quad", "[lights]") {
  auto load = [](const std::string& shape) {
    return load_scene_from_string(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
      "shapes": [)" + shape + "]}",
                                  "quads.json");
  };
  const std::string em = R"(, "emission": {"radiance": 2})";
  auto rect = load(R"({"type": "quad", "vertices": [[0,0,0], [2,0,0], [2,1,0], [0,1,0]])" + em + "}");
  REQUIRE(rect->lights.size() == 1);
  CHECK(rect->lights[0].type == Light::Type::kQuad);
  CHECK(rect->lights[0].area == Approx(2.f));
  CHECK(rect->meshes[0].light[0] == 0);
  CHECK(rect->meshes[0].light[1] == 0);
  // Scaled along its edges and rotated: still a rectangle.
  auto turned = load(R"({"type": "quad", "vertices": [[0,0,0], [2,0,0], [2,1,0], [0,1,0]], "transform":
      {"scale": [3, 0.5, 1], "rotate": [{"axis": [1, 2, 3], "angle": 33}, {"axis": [0, 1, 0], "angle": 71}]})" +
                     em + "}");
  REQUIRE(turned->lights.size() == 1);
  CHECK(turned->lights[0].type == Light::Type::kQuad);
  CHECK(turned->lights[0].area == Approx(3.f).epsilon(1e-5));
  // A trapezoid, a sheared rectangle (a parallelogram) and a non-planar quad stay two triangles.
  for (const char* v : {"[[0,0,0], [2,0,0], [1.5,1,0], [0,1,0]]", "[[0,0,0], [2,0,0], [2.3,1,0], [0.3,1,0]]",
                        "[[0,0,0], [2,0,0], [2,1,0.01], [0,1,0]]"}) {
    auto s = load(std::string(R"({"type": "quad", "vertices": )") + v + em + "}");
    INFO(v);
    REQUIRE(s->lights.size() == 2);
    CHECK(s->lights[0].type == Light::Type::kTriangle);
    CHECK(s->meshes[0].light[0] != s->meshes[0].light[1]);
  }
  // A box's six faces are rectangles; "triangles" shapes are never merged.
  auto box = load(R"({"type": "box", "transform": {"scale": [1, 2, 3]})" + em + "}");
  CHECK(box->lights.size() == 6);
  auto tris = load(R"({"type": "triangles", "vertices": [[0,0,0], [2,0,0], [2,1,0], [0,1,0]],
      "indices": [0, 1, 2, 0, 2, 3])" + em + "}");
  CHECK(tris->lights.size() == 2);
  // The Cornell box's light is one rectangle.
  auto cb = load_scene(test::source_path("scenes/cornell-box.json"));
  REQUIRE(cb->lights.size() == 1);
  CHECK(cb->lights[0].type == Light::Type::kQuad);
}

TEST_CASE("NEE with solid-angle sampling agrees with BSDF sampling (near-field triangle and rectangle)",
          "[lights][render]") {
  // A Lambert floor lit by a rectangle and a triangle standing on it, 0.01 above it (solid angles up
  // to ~3 sr next to them), direct lighting only: NEE alone and BSDF sampling alone must agree
  // block by block (z on both estimates' standard errors, level 0.01 Sidak-corrected over the blocks).
  const std::string json = R"({
    "camera": {"type": "orthographic", "position": [0, 3, 0], "look_at": [0, 0, 0], "up": [0, 0, 1],
               "height": 2.4, "resolution": [32, 32]},
    "materials": {"m": {"type": "lambert", "albedo": 0.8}},
    "shapes": [
      {"type": "quad", "vertices": [[-1.2,0,-1.2], [-1.2,0,1.2], [1.2,0,1.2], [1.2,0,-1.2]], "material": "m"},
      {"type": "quad", "vertices": [[-0.5,0.01,-0.4], [-0.5,0.01,0.4], [-0.5,0.61,0.4], [-0.5,0.61,-0.4]],
       "emission": {"radiance": 1, "two_sided": true}},
      {"type": "triangles", "vertices": [[0.5,0.01,-0.5], [0.5,0.01,0.5], [0.5,0.7,0.1]], "indices": [0,1,2],
       "emission": {"radiance": 1, "two_sided": true}}]})";
  auto scene = load_scene_from_string(json, "near-lights.json");
  REQUIRE(scene->lights.size() == 2);
  CHECK(scene->lights[0].type == Light::Type::kQuad);
  RenderSettings st;
  st.sampler = GENERATE(SamplerKind::kSobol, SamplerKind::kIndependent);
  INFO("sampler " << sampler_name(st.sampler));
  st.max_depth = 1;
  st.spp = 256;
  st.seed = 11;
  st.estimator = Estimator::kNee;
  RenderResult nee = render(*scene, st);
  st.seed = 12;
  st.estimator = Estimator::kBsdf;
  st.spp = 512;
  RenderResult bsdf = render(*scene, st);
  const int block = 8, nb = 32 / block;  // 64 pixels a block: the variance estimates have many dof
  const double thr = test::z_threshold(test::sidak(0.01, double(nb) * nb));
  double worst = 0;
  for (int j = 0; j < nb; ++j)
    for (int i = 0; i < nb; ++i) {
      auto p = test::region(nee, i * block, j * block, (i + 1) * block, (j + 1) * block, 0);
      auto q = test::region(bsdf, i * block, j * block, (i + 1) * block, (j + 1) * block, 0);
      double se = std::sqrt(p.se * p.se + q.se * q.se);
      worst = std::max(worst, se > 0 ? std::fabs(p.mean - q.mean) / se : (p.mean == q.mean ? 0.0 : 1e30));
    }
  INFO("max |z| NEE vs BSDF " << worst << ", threshold " << thr);
  CHECK(worst < thr);
}
