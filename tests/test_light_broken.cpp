// Power of the light-sampler tests: deliberately broken samplers, one per kind of bug, must be
// flagged by the check meant to catch it (at the suite's per-test level), while the cases the bug
// cannot touch still pass.
#include <catch2/catch.hpp>
#include <map>
#include <set>
#include "light_harness.hpp"

using namespace rendeq;
using namespace rendeq::lighttest;

namespace {

bool spherical_mode(const Light& l, const Vec3& p) { return sampled_solid_angle(l, p) > 0.0; }
bool facing(const Light& l, const Vec3& p) {
  return l.two_sided || glm::dot(DVec3(p) - DVec3(l.p), DVec3(l.n)) > 0.0;
}

// The area fallback's pdf without the Jacobian d^2 / |cos theta_l|: the area density 1/A taken for
// a solid-angle density.
Sampler fallback_without_jacobian(const Light& l) {
  Sampler lib = library_sampler(l);
  return {[=](const Vec3& p, Vec2 u, LightSample& ls) {
            if (!lib.sample(p, u, ls)) return false;
            if (!spherical_mode(l, p)) ls.pdf = 1.f / l.area;
            return true;
          },
          [=](const Vec3& p, const Vec3& wi, float d, const Vec3& n) {
            if (spherical_mode(l, p)) return lib.pdf(p, wi, d, n);
            return facing(l, p) ? 1.f / l.area : 0.f;
          }};
}

// The area fallback's pdf without the cosine: d^2 / A.
Sampler fallback_without_cosine(const Light& l) {
  Sampler lib = library_sampler(l);
  auto pdf = [=](const Vec3& p, float d) { return facing(l, p) ? d * d / l.area : 0.f; };
  return {[=](const Vec3& p, Vec2 u, LightSample& ls) {
            if (!lib.sample(p, u, ls)) return false;
            if (!spherical_mode(l, p)) ls.pdf = pdf(p, glm::length(ls.p - p));
            return true;
          },
          [=](const Vec3& p, const Vec3& wi, float d, const Vec3& n) {
            return spherical_mode(l, p) ? lib.pdf(p, wi, d, n) : pdf(p, d);
          }};
}

// light_pdf without the fallback rule: 1/omega everywhere, while the sampler falls back to area
// sampling (the MIS pdf of a BSDF-sampled hit would then differ from the sampler's).
Sampler pdf_ignores_fallback(const Light& l) {
  Sampler lib = library_sampler(l);
  return {lib.sample, [=](const Vec3& p, const Vec3&, float, const Vec3&) {
            return facing(l, p) ? float(1.0 / light_solid_angle(l, p)) : 0.f;
          }};
}

// A direction from a broken warp, completed into a sample with pdf 1/omega (solid-angle branch only).
bool sample_from_direction(const Light& l, const Vec3& p, const DVec3& w, LightSample& ls) {
  double t = ray_light(l, DVec3(p), w);
  if (!(t > 0.0)) return false;
  ls.wi = Vec3(w);
  ls.p = Vec3(DVec3(p) + t * w);
  ls.n = l.n;
  ls.pdf = float(1.0 / light_solid_angle(l, p));
  return true;
}

// Arvo's spherical triangle with the point on the arc B-C' uniform in the arc's angle instead of
// its cosine (C' from the library: u.y = 1 gives C' itself).
Sampler triangle_arc_by_angle(const Light& l) {
  Sampler lib = library_sampler(l);
  return {[=](const Vec3& p, Vec2 u, LightSample& ls) {
            if (l.type != Light::Type::kTriangle || !spherical_mode(l, p) || !facing(l, p))
              return lib.sample(p, u, ls);
            DVec3 o(p), a = DVec3(l.p) - o, b = DVec3(l.p1) - o, c = DVec3(l.p2) - o;
            double triple = spherical::triple_product(a, b - a, c - a);
            spherical::Triangle st;
            if (!spherical::make_triangle(a, b, c, triple, spherical::triangle_solid_angle(a, b, c, triple), st))
              return false;
            DVec3 cp = spherical::sample_triangle(st, Vec2(u.x, 1.f));
            double arc = std::acos(std::clamp(glm::dot(cp, st.B), -1.0, 1.0)), th = u.y * arc;
            DVec3 tan = glm::normalize(cp - glm::dot(cp, st.B) * st.B);
            return sample_from_direction(l, p, std::cos(th) * st.B + std::sin(th) * tan, ls);
          },
          lib.pdf};
}

// The spherical rectangle with the height y linear in u.y instead of h = y / sqrt(x^2 + y^2 + z0^2).
Sampler rectangle_height_linear(const Light& l) {
  Sampler lib = library_sampler(l);
  return {[=](const Vec3& p, Vec2 u, LightSample& ls) {
            if (l.type != Light::Type::kQuad || !spherical_mode(l, p) || !facing(l, p)) return lib.sample(p, u, ls);
            DVec3 p0(l.p), e0 = DVec3(l.p1) - p0, e1 = DVec3(l.p3) - p0;
            spherical::Rectangle r = spherical::rectangle_in_frame(p0 - DVec3(p), l.ex, l.ey,
                                                                   glm::cross(l.ex, l.ey), l.lx, l.ly);
            spherical::make_rectangle(r, light_solid_angle(l, p));
            spherical::DVec2 xy = spherical::sample_rectangle(r, u);
            double a = (xy.x - r.x0) / (r.x1 - r.x0), b = u.y;
            return sample_from_direction(l, p, glm::normalize(p0 + a * e0 + b * e1 - DVec3(p)), ls);
          },
          lib.pdf};
}

struct Variant {
  const char* name;
  Sampler (*make)(const Light&);
  std::set<std::string> must_fail;  // case names ("triangle far", ...) that must fail
  const char* check;                // the check that must flag them
};

}  // namespace

TEST_CASE("broken light samplers are caught", "[lights][broken]") {
  const double level = bsdftest::sidak_level(kAlpha, statistical_cases(1.0).size() * 3);
  const std::vector<Variant> variants = {
      {"fallback without d^2/cos", fallback_without_jacobian,
       {"triangle far", "rectangle far", "triangle distant", "rectangle distant", "triangle touching", "rectangle touching"}, "mass"},
      {"fallback without 1/cos", fallback_without_cosine,
       {"triangle far", "rectangle far", "triangle distant", "rectangle distant", "triangle touching", "rectangle touching"}, "mass"},
      {"light_pdf ignores the fallback", pdf_ignores_fallback,
       {"triangle far", "rectangle far", "triangle distant", "rectangle distant", "triangle touching", "rectangle touching"}, "pdf"},
      {"triangle arc uniform in angle", triangle_arc_by_angle,
       {"triangle near", "triangle oblique", "triangle behind"}, "chi2"},
      {"rectangle height linear", rectangle_height_linear,
       {"rectangle near", "rectangle oblique", "rectangle behind"}, "chi2"},
  };
  std::uint64_t seed = 1000;
  for (const Variant& v : variants)
    for (const Case& c : statistical_cases(1.0)) {
      Result r = run_case(c, v.make(c.light), level, seed++);
      bool must = v.must_fail.count(c.name) > 0;
      INFO(v.name << ", " << c.name << ": " << r.summary());
      if (must) CHECK(r.failed(v.check));
      // Where the bug cannot act (the other branch, the other light type) everything passes.
      const std::string type = c.name.substr(0, c.name.find(' ')), first = *v.must_fail.begin();
      const bool sampler_bug = std::string(v.check) == "chi2", spherical = spherical_mode(c.light, c.p_ref);
      const bool untouched = sampler_bug ? type != first.substr(0, first.find(' ')) || !spherical : spherical;
      if (untouched) CHECK(r.failures.empty());
    }
}
