#pragma once
// Statistical tests of area-light samplers (sample_light / light_pdf), shared by
// tests/test_light_sampling.cpp (the library's samplers must pass) and tests/test_light_broken.cpp
// (deliberately broken samplers must fail). For one light and one reference point p_ref:
//  1. chi-square: the sampled points, histogrammed on cells of equal area on the light, against the
//     integral of pdf |cos theta_l| / d^2 over each cell (the solid angle the cell subtends, weighted
//     by the pdf), plus a "no sample" bin; the statistic of src/bsdftest (cells expecting fewer
//     than 5 samples pooled);
//  2. mass: the integral of pdf() over the light's solid angle, computed as the integral over its
//     surface of pdf |cos theta_l| / d^2 dA [Veach 1997, eq. 8.10], is 1 (0 seen from behind a
//     one-sided light);
//  3. consistency: each sample's pdf equals pdf() for its direction (relative kPdfTol), its point
//     lies on the light and wi points at it, nothing is NaN or infinite.
#include <pcg_random.hpp>
#include <functional>
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>
#include "rendeq/bsdf/testing.hpp"
#include "rendeq/math/spherical.hpp"
#include "rendeq/scene/lights.hpp"

namespace rendeq::lighttest {

inline constexpr double kAlpha = 0.01;       // family-wise significance, Sidak-corrected over the suite
inline constexpr double kMassTol = 1e-4;     // |mass - 1| <= this + the quadrature's error estimate
inline constexpr double kPdfTol = 1e-5;      // relative |sample pdf - pdf(wi)|
inline constexpr double kOnLightTol = 1e-5;  // relative to the light's size and distance
inline constexpr std::uint64_t kSamples = 200000;
inline constexpr int kRings = 16, kSectors = 16;

// A sampler under test: the library's, or a broken one.
struct Sampler {
  std::function<bool(const Vec3& p_ref, Vec2 u, LightSample& ls)> sample;
  std::function<float(const Vec3& p_ref, const Vec3& wi, float dist, const Vec3& n)> pdf;
};

inline Sampler library_sampler(const Light& light) {
  auto s = std::make_shared<Scene>();
  s->lights.push_back(light);
  return {[s](const Vec3& p, Vec2 u, LightSample& ls) { return sample_light(*s, 0, p, u, ls); },
          [s](const Vec3& p, const Vec3& wi, float d, const Vec3& n) { return light_pdf(*s, 0, p, wi, d, n); }};
}

// The light's corner and the edges spanning it: (v1 - v0, v2 - v0) for a triangle, (v1 - v0, v3 - v0)
// for a quad.
inline void light_frame(const Light& l, DVec3& p0, DVec3& e1, DVec3& e2) {
  p0 = DVec3(l.p);
  e1 = DVec3(l.p1) - p0;
  e2 = (l.type == Light::Type::kQuad ? DVec3(l.p3) : DVec3(l.p2)) - p0;
}
// Coordinates (a, b) of x - p0 = a e1 + b e2 in the light's plane, by Cramer's rule.
inline glm::dvec2 plane_coords(const DVec3& x, const DVec3& e1, const DVec3& e2) {
  DVec3 n = glm::cross(e1, e2);
  double n2 = glm::dot(n, n);
  return {glm::dot(glm::cross(x, e2), n) / n2, glm::dot(glm::cross(e1, x), n) / n2};
}
inline bool inside(const Light& l, glm::dvec2 ab, double slack) {
  if (ab.x < -slack || ab.y < -slack) return false;
  return l.type == Light::Type::kQuad ? ab.x <= 1.0 + slack && ab.y <= 1.0 + slack : ab.x + ab.y <= 1.0 + slack;
}
// Distance from o along the unit direction w to the light, 0 if the ray misses it.
inline double ray_light(const Light& l, const DVec3& o, const DVec3& w) {
  DVec3 p0, e1, e2;
  light_frame(l, p0, e1, e2);
  DVec3 n = glm::cross(e1, e2);
  double wn = glm::dot(w, n);
  if (wn == 0.0) return 0.0;
  double t = glm::dot(p0 - o, n) / wn;
  if (!(t > 0.0) || !std::isfinite(t)) return 0.0;
  return inside(l, plane_coords((o - p0) + t * w, e1, e2), 0.0) ? t : 0.0;
}

// Mass: the integral of pdf over the light's solid angle as a surface integral over the unit square
// (a quad: x = p0 + a e1 + b e2, dA = |e1 x e2|; a triangle by the Duffy map b1 = a (1 - b), b2 = a b,
// dA = |e1 x e2| a [Duffy 1982, "Quadrature over a pyramid or cube of integrands with a singularity"]).
inline double surface_mass(const Light& l, const Vec3& p_ref, const Sampler& s, double& error) {
  DVec3 p0, e1, e2, o(p_ref);
  light_frame(l, p0, e1, e2);
  DVec3 n = glm::cross(e1, e2);
  double area2 = glm::length(n);
  DVec3 nu = n / area2;
  bsdftest::Density f = [&](double a, double b) {
    bool quad = l.type == Light::Type::kQuad;
    DVec3 x = quad ? p0 + a * e1 + b * e2 : p0 + a * (1.0 - b) * e1 + a * b * e2;
    DVec3 d = x - o;
    double dist = glm::length(d);
    if (!(dist > 0.0)) return 0.0;
    DVec3 w = d / dist;
    double pdf = s.pdf(p_ref, Vec3(w), float(dist), l.n);
    return pdf * std::fabs(glm::dot(w, nu)) / (dist * dist) * area2 * (quad ? 1.0 : a);
  };
  return bsdftest::integrate_rect(f, 0.0, 1.0, 0.0, 1.0, 1e-7, 14, &error);
}

struct Case {
  std::string name;
  Light light;
  Vec3 p_ref{0.f};
  double scale = 1.0;
};

struct Result {
  bsdftest::ChiSquare chi2;
  double mass = 0.0, mass_error = 0.0, expected_mass = 1.0;
  double omega = 0.0;  // the solid angle the light subtends
  std::uint64_t samples = 0, returned = 0, bad = 0, off_light = 0;
  double pdf_error = 0.0;  // max relative |sample pdf - pdf(wi)|
  std::vector<std::string> failures;
  bool failed(const std::string& check) const {
    for (const auto& f : failures)
      if (f == check) return true;
    return false;
  }
  std::string summary() const {
    std::string s = "chi2 " + std::to_string(chi2.statistic) + " dof " + std::to_string(chi2.dof) + " p " +
                    std::to_string(chi2.p_value) + ", mass " + std::to_string(mass) + " +- " +
                    std::to_string(mass_error) + ", omega " + std::to_string(omega) + ", returned " +
                    std::to_string(returned) + "/" + std::to_string(samples) + ", pdf error " +
                    std::to_string(pdf_error) + ", bad " + std::to_string(bad) + ", off light " +
                    std::to_string(off_light) + "; failed:";
    for (const auto& f : failures) s += " " + f;
    return s;
  }
};

// Checks of one sample: finite, on the light, wi towards its point, pdf as pdf(wi). The tolerances
// are kOnLightTol relative to the light's size plus the float rounding of the coordinates
// (16 ulps of their magnitude).
inline void check_sample(const Case& c, const Sampler& s, const LightSample& ls, Result& r) {
  if (!is_finite(ls.wi) || !is_finite(ls.p) || !std::isfinite(ls.pdf) || !(ls.pdf > 0.f)) {
    ++r.bad;
    return;
  }
  DVec3 p0, e1, e2, o(c.p_ref), x(ls.p);
  light_frame(c.light, p0, e1, e2);
  DVec3 nu = glm::normalize(glm::cross(e1, e2));
  double size = std::min(glm::length(e1), glm::length(e2)), dist = glm::length(x - o);
  double round = 16.0 * 0x1p-24 * (glm::length(x) + glm::length(p0) + glm::length(o));
  bool on = std::fabs(glm::dot(x - p0, nu)) <= kOnLightTol * size + round &&
            inside(c.light, plane_coords(x - p0, e1, e2), kOnLightTol + round / size) &&
            glm::length(DVec3(ls.wi) - (x - o) / dist) <= kOnLightTol + round / dist;
  if (!on) ++r.off_light;
  double q = s.pdf(c.p_ref, ls.wi, float(dist), ls.n);
  double e = std::fabs(q - ls.pdf) / std::max(double(ls.pdf), 1e-300);
  r.pdf_error = std::max(r.pdf_error, std::isfinite(e) ? e : 1e300);
}

// The light's surface parametrised by the unit square with equal areas: a quad x = p0 + a e1 + b e2;
// a triangle b1 = sqrt(a) (1 - b), b2 = sqrt(a) b [Osada et al. 2002, "Shape Distributions", ACM TOG
// 21(4), eq. 1], dA = |e1 x e2| da db or half that.
inline DVec3 surface_point(const Light& l, double a, double b) {
  DVec3 p0, e1, e2;
  light_frame(l, p0, e1, e2);
  if (l.type == Light::Type::kQuad) return p0 + a * e1 + b * e2;
  double r = std::sqrt(a);
  return p0 + r * (1.0 - b) * e1 + r * b * e2;
}
inline glm::dvec2 surface_coords(const Light& l, glm::dvec2 ab) {
  if (l.type == Light::Type::kQuad) return ab;
  double r = ab.x + ab.y;
  return {r * r, r > 0.0 ? ab.y / r : 0.0};
}

// Runs the three checks at per-test level `level`; fixed seed. The chi-square histogram has
// kRings x kSectors cells of equal area on the light (surface_point), each expecting the integral of
// pdf |cos theta_l| / d^2 over it.
inline Result run_case(const Case& c, const Sampler& s, double level, std::uint64_t seed,
                       std::uint64_t samples = kSamples) {
  Result r;
  r.samples = samples;
  r.omega = light_solid_angle(c.light, c.p_ref);
  bool front = c.light.two_sided || glm::dot(DVec3(c.p_ref) - DVec3(c.light.p), DVec3(c.light.n)) > 0.0;
  r.expected_mass = front ? 1.0 : 0.0;
  DVec3 o(c.p_ref), p0, e1, e2;
  light_frame(c.light, p0, e1, e2);
  DVec3 nu = glm::normalize(glm::cross(e1, e2));
  double area = c.light.type == Light::Type::kQuad ? glm::length(glm::cross(e1, e2))
                                                    : 0.5 * glm::length(glm::cross(e1, e2));
  bsdftest::Density f = [&](double a, double b) {
    DVec3 d = surface_point(c.light, a, b) - o;
    double dist = glm::length(d);
    if (!(dist > 0.0)) return 0.0;
    double pdf = s.pdf(c.p_ref, Vec3(d / dist), float(dist), c.light.n);
    return pdf * std::fabs(glm::dot(d / dist, nu)) / (dist * dist) * area;
  };
  bsdftest::Histogram h;
  h.rings = kRings, h.sectors = kSectors;
  h.expected.assign(std::size_t(kRings) * kSectors, 0.0);
  h.observed.assign(h.expected.size(), 0.0);
  double n = double(samples), tol = 0.05 * std::sqrt(std::max(n / h.expected.size(), 1.0)) / n;
  for (int i = 0; i < kRings; ++i)
    for (int j = 0; j < kSectors; ++j)
      h.expected[std::size_t(i) * kSectors + j] = std::max(
          0.0, bsdftest::integrate_rect(f, double(i) / kRings, double(i + 1) / kRings, double(j) / kSectors,
                                        double(j + 1) / kSectors, tol, 14, &h.quad_error));
  for (double e : h.expected) h.pdf_mass += e;
  pcg32 rng(seed, 0x9e3779b97f4a7c15ull);
  for (std::uint64_t i = 0; i < samples; ++i) {
    Vec2 u(bsdftest::next_float(rng), bsdftest::next_float(rng));
    LightSample ls;
    if (!s.sample(c.p_ref, u, ls)) {
      ++h.rejected;
      continue;
    }
    ++r.returned;
    check_sample(c, s, ls, r);
    // The cell of the sample's point (check_sample has checked that wi points at it, on the light).
    glm::dvec2 ab = surface_coords(c.light, plane_coords(DVec3(ls.p) - p0, e1, e2));
    int ci = std::clamp(int(ab.x * kRings), 0, kRings - 1), cj = std::clamp(int(ab.y * kSectors), 0, kSectors - 1);
    h.observed[std::size_t(ci) * kSectors + cj] += 1.0;
  }
  h.samples = samples;
  r.chi2 = bsdftest::chi_square(h);
  r.mass = surface_mass(c.light, c.p_ref, s, r.mass_error);
  if (!(r.chi2.p_value >= level)) r.failures.push_back("chi2");
  if (!(std::fabs(r.mass - r.expected_mass) <= kMassTol + r.mass_error)) r.failures.push_back("mass");
  if (!(r.pdf_error <= kPdfTol)) r.failures.push_back("pdf");
  if (r.bad > 0) r.failures.push_back("nan");
  if (r.off_light > 0) r.failures.push_back("off_light");
  return r;
}

// ---------------------------------------------------------------- the cases
// Lights of size ~1 in the plane z = 0 (normal +z) of a local frame; the frame is rotated, moved
// and scaled into the world so that no axis is special.
struct Placement {
  double scale = 1.0;
  Vec3 to_world(const DVec3& x) const {
    // rotation by 40 degrees about (1, 2, 3) [Rodrigues' rotation formula], then a translation
    DVec3 k = glm::normalize(DVec3(1, 2, 3));
    double a = 40.0 * M_PI / 180.0;
    DVec3 r = x * std::cos(a) + glm::cross(k, x) * std::sin(a) + k * glm::dot(k, x) * (1.0 - std::cos(a));
    return Vec3(scale * (r + DVec3(3.0, -2.0, 5.0)));
  }
};

inline Light rectangle_light(const Placement& pl, bool two_sided) {
  Vec3 v[4] = {pl.to_world({-0.5, -0.3, 0}), pl.to_world({0.5, -0.3, 0}), pl.to_world({0.5, 0.3, 0}),
               pl.to_world({-0.5, 0.3, 0})};
  Light l;
  if (!make_quad_light(v, Emission{Color(1.f), two_sided}, l)) throw std::logic_error("not a rectangle");
  return l;
}
inline Light triangle_light(const Placement& pl, bool two_sided) {
  Light l;
  make_triangle_light(pl.to_world({-0.5, -0.3, 0}), pl.to_world({0.6, -0.2, 0}), pl.to_world({-0.1, 0.5, 0}),
                      Emission{Color(1.f), two_sided}, l);
  return l;
}

// The viewpoints (local frame, light size ~1): near (0.1 above, solid angle ~5 sr), oblique (~1
// away), distant (25 away at 60 degrees: just above the 3e-4 sr threshold), far (100 away at 60
// degrees: area sampling), grazing (0.02 above the plane, beside the light), touching (0.002 above:
// over 6.22 sr, area sampling), behind (a two-sided light seen from its back).
inline std::vector<Case> statistical_cases(double scale) {
  Placement pl{scale};
  auto at = [](double r, double theta_deg, double phi_deg) {
    double t = theta_deg * M_PI / 180.0, p = phi_deg * M_PI / 180.0;
    return DVec3(r * std::sin(t) * std::cos(p), r * std::sin(t) * std::sin(p), r * std::cos(t));
  };
  struct View {
    const char* name;
    DVec3 p;
    bool two_sided;
  };
  const View views[] = {{"near", {0.1, 0.05, 0.1}, false},         {"oblique", {0.8, -0.6, 0.7}, false},
                        {"distant", at(25, 60, 30), false},        {"far", at(100, 60, 30), false},
                        {"grazing", {1.5, 0.2, 0.02}, false},      {"touching", {0.05, 0.02, 0.002}, false},
                        {"behind", {0.3, -0.2, -0.5}, true}};
  std::vector<Case> out;
  for (bool quad : {false, true})
    for (const View& v : views) {
      Case c;
      c.name = std::string(quad ? "rectangle " : "triangle ") + v.name;
      c.light = quad ? rectangle_light(pl, v.two_sided) : triangle_light(pl, v.two_sided);
      c.p_ref = pl.to_world(v.p);
      c.scale = scale;
      out.push_back(c);
    }
  return out;
}

}  // namespace rendeq::lighttest
