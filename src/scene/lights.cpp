#include "rendeq/scene/lights.hpp"
#include "rendeq/math/frame.hpp"
#include "rendeq/math/spherical.hpp"
#include "rendeq/math/warp.hpp"
#include "rendeq/scene/envmap.hpp"

namespace rendeq {

namespace {
// Solid-angle density from an area density: p_w = p_A d^2 / |cos theta_l| [Veach 1997, eq. 8.10];
// 0 where it overflows (edge-on, where the sampler returns no sample), as pbrt-v4's Triangle::PDF.
float area_to_solid_angle(float pdf_area, float dist, float cos_l) {
  float c = std::fabs(cos_l);
  float p = c > 0.f ? pdf_area * dist * dist / c : 0.f;
  return std::isfinite(p) ? p : 0.f;
}

// A one-sided planar light emits nothing towards a point behind or in its plane.
bool faces(const Light& l, const Vec3& p_ref) {
  return l.two_sided || glm::dot(DVec3(p_ref) - DVec3(l.p), DVec3(l.n)) > 0.0;
}

// A triangle light relative to p_ref: vertices a, b, c, edges e1, e2, a.(e1 x e2) and the solid angle.
struct TriangleView {
  DVec3 a, b, c, e1, e2;
  double triple, omega;
};
TriangleView view_triangle(const Light& l, const Vec3& p_ref) {
  TriangleView v;
  DVec3 o(p_ref), p0(l.p), p1(l.p1), p2(l.p2);
  v.a = p0 - o, v.b = p1 - o, v.c = p2 - o, v.e1 = p1 - p0, v.e2 = p2 - p0;
  v.triple = spherical::triple_product(v.a, v.e1, v.e2);
  v.omega = spherical::triangle_solid_angle(v.a, v.b, v.c, v.triple);
  return v;
}

// The quad light seen from p_ref in the frame of its edges (ex, ey, n in double).
spherical::Rectangle view_quad(const Light& l, const Vec3& p_ref) {
  return spherical::rectangle_in_frame(DVec3(l.p) - DVec3(p_ref), l.ex, l.ey, glm::cross(l.ex, l.ey), l.lx, l.ly);
}

// Barycentrics (b1, b2) of the point where the ray p_ref + t w meets the triangle's plane, clamped
// to the triangle [Moller & Trumbore 1997, by Cramer's rule on p - v0 = b1 e1 + b2 e2].
Vec2 barycentrics_along(const TriangleView& v, const DVec3& w) {
  DVec3 n = glm::cross(v.e1, v.e2);
  double n2 = glm::dot(n, n), wn = glm::dot(w, n);
  if (!(n2 > 0.0) || wn == 0.0) return Vec2(1.f / 3.f);
  DVec3 rel = (glm::dot(v.a, n) / wn) * w - v.a;  // the hit point minus v0
  double b1 = std::max(0.0, glm::dot(glm::cross(rel, v.e2), n) / n2);
  double b2 = std::max(0.0, glm::dot(glm::cross(v.e1, rel), n) / n2);
  if (!std::isfinite(b1) || !std::isfinite(b2)) return Vec2(1.f / 3.f);
  if (b1 + b2 > 1.0) b1 /= b1 + b2, b2 = 1.0 - b1;
  return Vec2(float(b1), float(b2));
}

// The rest of a triangle or quad sample from its point p (error p_err): direction, radiance and
// pdf, which is 1/omega for solid-angle sampling (omega > 0) and converted from 1/area otherwise.
bool finish_planar(const Light& l, const Vec3& p_ref, const Vec3& p, const Vec3& p_err, double omega,
                   LightSample& ls) {
  ls.p = p, ls.p_err = p_err, ls.n = l.n;
  Vec3 d = p - p_ref;
  float dist = glm::length(d);
  if (!(dist > 0.f)) return false;
  ls.wi = d * (1.f / dist);
  ls.Li = area_emission(l, l.n, -ls.wi);
  if (is_black(ls.Li)) return false;
  ls.pdf = omega > 0.0 ? float(1.0 / omega) : area_to_solid_angle(1.f / l.area, dist, glm::dot(l.n, ls.wi));
  return ls.pdf > 0.f && std::isfinite(ls.pdf);
}

bool sample_triangle_light(const Light& l, const Vec3& p_ref, Vec2 u, LightSample& ls) {
  if (!faces(l, p_ref)) return false;
  float b0, b1, b2;
  double omega = 0.0;
  TriangleView v;
  if (solid_angle_pays(l, p_ref) && spherical::use_solid_angle((v = view_triangle(l, p_ref)).omega)) {
    spherical::Triangle st;
    if (!spherical::make_triangle(v.a, v.b, v.c, v.triple, v.omega, st)) return false;
    Vec2 b = barycentrics_along(v, spherical::sample_triangle(st, u));
    b1 = b.x, b2 = b.y, b0 = 1.f - b1 - b2;
    omega = v.omega;
  } else {
    Vec2 b = warp::uniform_triangle(u);
    b0 = b.x, b1 = b.y, b2 = 1.f - b0 - b1;
  }
  Vec3 p = b0 * l.p + b1 * l.p1 + b2 * l.p2;
  Vec3 err = interpolation_error(glm::abs(b0 * l.p), glm::abs(b1 * l.p1), glm::abs(b2 * l.p2));
  return finish_planar(l, p_ref, p, err, omega, ls);
}

bool sample_quad_light(const Light& l, const Vec3& p_ref, Vec2 u, LightSample& ls) {
  if (!faces(l, p_ref)) return false;
  double a = u.x, b = u.y, omega = 0.0;
  spherical::Rectangle r;
  if (solid_angle_pays(l, p_ref) && spherical::use_solid_angle(omega = spherical::solid_angle(r = view_quad(l, p_ref)))) {
    spherical::make_rectangle(r, omega);
    spherical::DVec2 xy = spherical::sample_rectangle(r, u);
    a = std::clamp((xy.x - r.x0) / l.lx, 0.0, 1.0);
    b = std::clamp((xy.y - r.y0) / l.ly, 0.0, 1.0);
    if (!(a == a && b == b)) return false;
  } else {
    omega = 0.0;  // area sampling
  }
  // v0 + a e0 + b e1 on the mesh triangle that holds it, (v0,v1,v2) if a >= b, else (v0,v2,v3), so
  // that the point and its error box are those of a hit on the mesh.
  float w0, w1, w2;
  const Vec3 *q1, *q2;
  if (a >= b) w0 = float(1.0 - a), w1 = float(a - b), w2 = float(b), q1 = &l.p1, q2 = &l.p2;
  else w0 = float(1.0 - b), w1 = float(a), w2 = float(b - a), q1 = &l.p2, q2 = &l.p3;
  Vec3 p = w0 * l.p + w1 * *q1 + w2 * *q2;
  Vec3 err = interpolation_error(glm::abs(w0 * l.p), glm::abs(w1 * *q1), glm::abs(w2 * *q2));
  return finish_planar(l, p_ref, p, err, omega, ls);
}

// 1 - cos(theta_max) of the cone a sphere subtends, stable for distant spheres: sin^2/(1+cos).
float sphere_cone_one_minus_cos(double dist2, double r) {
  double sin2 = r * r / dist2;
  double cos_max = std::sqrt(std::max(0.0, 1.0 - sin2));
  return float(sin2 / (1.0 + cos_max));
}
}  // namespace

bool sample_light(const Scene& s, int li, const Vec3& p_ref, Vec2 u, LightSample& ls) {
  const Light& l = s.lights[li];
  ls = LightSample{};
  switch (l.type) {
    case Light::Type::kPoint: {
      Vec3 d = l.p - p_ref;
      float d2 = glm::dot(d, d);
      if (!(d2 > 0.f)) return false;
      ls.wi = d / std::sqrt(d2);
      ls.Li = l.value / d2;  // inverse-square law: E = I/d^2 [pbrt-v4, sec. 12.1]
      ls.pdf = 1.f;
      ls.delta = true;
      ls.p = l.p;
      return true;
    }
    case Light::Type::kDirectional:
      ls.wi = -l.n;
      ls.Li = l.value;
      ls.pdf = 1.f;
      ls.delta = ls.infinite = true;
      return true;
    case Light::Type::kEnvironment:
      ls.infinite = true;
      if (s.environment_map) return s.environment_map->sample(u, ls.wi, ls.Li, ls.pdf);
      ls.wi = warp::uniform_sphere(u);
      ls.Li = l.value;
      ls.pdf = warp::uniform_sphere_pdf();
      return true;
    case Light::Type::kTriangle: return sample_triangle_light(l, p_ref, u, ls);
    case Light::Type::kQuad: return sample_quad_light(l, p_ref, u, ls);
    case Light::Type::kSphere: {
      DVec3 c(l.p), pr(p_ref);
      double r = l.radius;
      DVec3 dc = c - pr;
      double dist2 = glm::dot(dc, dc);
      DVec3 pl;
      if (dist2 > r * r * (1.0 + 1e-6)) {
        // Outside: sample the cone the sphere subtends uniformly [pbrt-v4, sec. 6.2.4].
        float omc = sphere_cone_one_minus_cos(dist2, r);
        Vec3 axis = Vec3(dc / std::sqrt(dist2));
        Vec3 w = Frame::from_z(axis).to_world(warp::uniform_cone(u, omc));
        DVec3 wd(w);
        double tc = glm::dot(dc, wd);
        double h2 = dist2 - tc * tc;  // squared distance from centre to the ray
        double t = tc - std::sqrt(std::max(0.0, r * r - h2));
        pl = pr + t * wd;
        ls.pdf = warp::uniform_cone_pdf(omc);
      } else {
        // Inside (or on): sample the sphere's area uniformly.
        pl = c + r * DVec3(warp::uniform_sphere(u));
        ls.pdf = -1.f;  // set below, once the distance is known
      }
      DVec3 nl = glm::normalize(pl - c);
      pl = c + r * nl;
      ls.p = Vec3(pl);
      ls.p_err = interpolation_error(glm::abs(ls.p), Vec3(0.f), Vec3(0.f));
      ls.n = Vec3(nl);
      DVec3 d = pl - pr;
      double dist = glm::length(d);
      if (!(dist > 0.0)) return false;
      ls.wi = Vec3(d / dist);
      if (ls.pdf < 0.f) ls.pdf = area_to_solid_angle(1.f / l.area, float(dist), glm::dot(ls.n, ls.wi));
      ls.Li = area_emission(l, ls.n, -ls.wi);
      if (is_black(ls.Li)) return false;
      return ls.pdf > 0.f && std::isfinite(ls.pdf);
    }
  }
  return false;
}

float light_pdf(const Scene& s, int li, const Vec3& p_ref, const Vec3& wi, float dist, const Vec3& n_light) {
  const Light& l = s.lights[li];
  switch (l.type) {
    case Light::Type::kPoint:
    case Light::Type::kDirectional: return 0.f;
    case Light::Type::kEnvironment: return s.environment_map ? s.environment_map->pdf(wi) : warp::uniform_sphere_pdf();
    case Light::Type::kTriangle:
    case Light::Type::kQuad: {
      // The sampler's rule, decided at p_ref alone: uniform in solid angle, or by area.
      if (!faces(l, p_ref)) return 0.f;
      const double omega = sampled_solid_angle(l, p_ref);
      if (omega > 0.0) return float(1.0 / omega);
      return area_to_solid_angle(1.f / l.area, dist, glm::dot(n_light, wi));
    }
    case Light::Type::kSphere: {
      DVec3 dc = DVec3(l.p) - DVec3(p_ref);
      double dist2 = glm::dot(dc, dc);
      double r = l.radius;
      if (dist2 > r * r * (1.0 + 1e-6)) return warp::uniform_cone_pdf(sphere_cone_one_minus_cos(dist2, r));
      return area_to_solid_angle(1.f / l.area, dist, glm::dot(n_light, wi));
    }
  }
  return 0.f;
}

Color environment_radiance(const Scene& s, const Vec3& w) {
  if (s.environment < 0) return Color(0.f);
  return s.environment_map ? s.environment_map->radiance(w) : s.lights[s.environment].value;
}


float approx_solid_angle(const Light& l, const Vec3& p_ref) {
  const Vec3 d = l.centroid - p_ref;
  const float d2 = glm::dot(d, d);
  return l.area * std::fabs(glm::dot(l.n, d)) / (d2 * std::sqrt(d2));
}

bool solid_angle_pays(const Light& l, const Vec3& p_ref) {
  const Vec3 d = l.centroid - p_ref;
  if (!(glm::dot(d, d) >= kNearRadii * kNearRadii * l.radius2)) return true;  // near: parts of the light are close
  return !(approx_solid_angle(l, p_ref) < kSolidAngleRule);
}

double sampled_solid_angle(const Light& l, const Vec3& p_ref) {
  if (!solid_angle_pays(l, p_ref)) return 0.0;
  const double omega = light_solid_angle(l, p_ref);
  return spherical::use_solid_angle(omega) ? omega : 0.0;
}

double light_solid_angle(const Light& l, const Vec3& p_ref) {
  if (l.type == Light::Type::kTriangle) return view_triangle(l, p_ref).omega;
  if (l.type == Light::Type::kQuad) return spherical::solid_angle(view_quad(l, p_ref));
  return 0.0;
}

DVec3 light_centroid(const Light& l) {
  if (l.type == Light::Type::kQuad) return 0.25 * (DVec3(l.p) + DVec3(l.p1) + DVec3(l.p2) + DVec3(l.p3));
  return (DVec3(l.p) + DVec3(l.p1) + DVec3(l.p2)) / 3.0;
}

namespace {
// The centroid c of a triangle or quad light and the square of its radius about c (the largest
// distance to a corner).
Vec3 planar_centroid(const Light& l, float& r2) {
  if (l.type == Light::Type::kQuad) {
    const Vec3 diag = l.p2 - l.p;
    r2 = 0.25f * glm::dot(diag, diag);
    return l.p + 0.5f * diag;
  }
  const Vec3 c = (l.p + l.p1 + l.p2) * (1.f / 3.f);
  const Vec3 a = l.p - c, b = l.p1 - c, e = l.p2 - c;
  r2 = std::max(glm::dot(a, a), std::max(glm::dot(b, b), glm::dot(e, e)));
  return c;
}
}  // namespace

bool make_triangle_light(const Vec3& a, const Vec3& b, const Vec3& c, const Emission& em, Light& l) {
  DVec3 n = glm::cross(DVec3(b) - DVec3(a), DVec3(c) - DVec3(a));
  double len = glm::length(n);
  if (!(len > 0.0)) return false;
  l = Light{};
  l.type = Light::Type::kTriangle;
  l.value = em.radiance;
  l.two_sided = em.two_sided;
  l.p = a, l.p1 = b, l.p2 = c;
  l.n = std::isfinite(len) ? Vec3(n / len) : Vec3(0.f);
  l.area = float(0.5 * len);
  l.centroid = planar_centroid(l, l.radius2);
  return true;
}

bool make_quad_light(const Vec3 (&v)[4], const Emission& em, Light& l) {
  DVec3 v0(v[0]), e0 = DVec3(v[1]) - v0, e1 = DVec3(v[3]) - v0, diag = DVec3(v[2]) - v0;
  double l0 = glm::length(e0), l1 = glm::length(e1);
  if (!(l0 > 0.0 && l1 > 0.0) || !std::isfinite(l0 * l1)) return false;
  if (std::fabs(glm::dot(e0, e1)) > kRectangleTol * l0 * l1) return false;           // a right angle
  if (glm::length(diag - e0 - e1) > kRectangleTol * std::max(l0, l1)) return false;  // a parallelogram
  DVec3 n = glm::cross(e0, e1);
  double len = glm::length(n);
  if (!(len > 0.0) || !std::isfinite(len)) return false;
  l = Light{};
  l.type = Light::Type::kQuad;
  l.value = em.radiance;
  l.two_sided = em.two_sided;
  l.p = v[0], l.p1 = v[1], l.p2 = v[2], l.p3 = v[3];
  l.n = Vec3(n / len);
  l.area = float(len);
  l.ex = e0 / l0;
  l.ey = glm::cross(n / len, l.ex);
  l.lx = l0, l.ly = glm::dot(e1, l.ey);
  l.centroid = planar_centroid(l, l.radius2);
  return true;
}

}  // namespace rendeq
