#pragma once
// GGX (Trowbridge-Reitz) microfacet conductor [Walter et al. 2007, "Microfacet Models for Refraction
// through Rough Surfaces", EGSR]:
//   f = D(h) F(wo.h) G2(wo, wi) / (4 cos(theta_o) cos(theta_i)),  h = (wo + wi) / |wo + wi|,
// with
//   D   the GGX distribution [Walter et al. 2007, eq. 33], written with the frame's x/y:
//       D(h) = 1 / (pi ax ay (hx^2/ax^2 + hy^2/ay^2 + hz^2)^2)  (ax = ay = roughness: isotropic),
//   F   Schlick's approximation F0 + (1 - F0)(1 - wo.h)^5 [Schlick 1994], F0 = reflectance,
//   G2  the height-correlated Smith masking-shadowing 1 / (1 + Lambda(wo) + Lambda(wi))
//       [Heitz 2014, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs",
//       JCGT 3(2), eq. 99], with GGX's Lambda(w) = (-1 + sqrt(1 + a2)) / 2,
//       a2 = (ax^2 wx^2 + ay^2 wy^2) / wz^2 [Heitz 2014, eq. 86], evaluated as a2 / (2 (1 + sqrt(1 + a2)))
//       (no cancellation at small roughness or near normal incidence).
// Sampling: the distribution of visible normals D_wo(h) = G1(wo) max(0, wo.h) D(h) / cos(theta_o)
// [Heitz 2018, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4), eq. 3 and its listing],
// wi = reflect(wo, h), so p(wi) = D_wo(h) / (4 |wo.h|) = G1(wo) D(h) / (4 cos(theta_o)) [eq. 17];
// directions below the horizon are rejected. The weight f cos(theta_i) / p is F G2 / G1(wo) <= F.
// Everything is computed in double from the float directions: at roughness 1e-3, D reaches 3e5 and
// the terms (1 - hz^2)/ax^2 and Lambda at grazing angles would lose their digits in float.
// Single scattering loses energy at high roughness (no multiple-scattering compensation); the
// tester's reference albedo is exact at roughness 1 (reference_albedo). A black reflectance is a
// black surface (flags() = kNone, f = 0), not Schlick's grazing reflection of F0 = 0.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include "rendeq/bsdf/common.hpp"

namespace rendeq {

struct Ggx {
  static constexpr std::string_view kName = "ggx";
  static constexpr std::array<ParamSpec, 2> kParams{{
      {"roughness", ParamKind::kScalar, 0.3f, "GGX alpha in (0, 1] (alpha = 0 is a mirror: use `mirror`)"},
      {"reflectance", ParamKind::kColor, 0.9f, "Schlick F0 (normal-incidence reflectance) in [0,1] per channel"}}};

  float alpha = param_spec(kParams, "roughness").default_value;
  Color f0{param_spec(kParams, "reflectance").default_value};

  static Ggx from_params(const Params& p) {
    Ggx g;
    g.alpha = p.scalar(param_spec(kParams, "roughness"));
    g.f0 = p.color(param_spec(kParams, "reflectance"));
    if (!(g.alpha > 0.f))
      throw ParamError("ggx: roughness must be > 0 (the GGX lobe degenerates to a delta at 0: use `mirror`)");
    if (g.alpha > 1.f) throw ParamError("ggx: roughness > 1 is outside GGX's range (0, 1]");
    if (max_component(g.f0) > 1.f) throw ParamError("ggx: reflectance > 1 creates energy");
    return g;
  }
  Params params() const { return make_params({{"roughness", {alpha}}, {"reflectance", rgb(f0)}}); }
  // MTL's PBR extension for a metal (Pm > 0; docs/scene-format.md, "OBJ and MTL"): reflectance = the
  // base colour Kd, alpha = Pr^2 of the perceptual roughness Pr [Burley 2012, "Physically-Based Shading
  // at Disney", sec. 5.4], at least 1e-3 (Pr = 0 would be a mirror).
  static Params from_mtl(const MtlValues& m) {
    return make_params({{"roughness", {std::clamp(double(m.Pr) * double(m.Pr), 1e-3, 1.0)}}, {"reflectance", rgb(m.Kd)}});
  }
  // The parameter grid of the statistical tests (docs/brdf-tests.md): roughness from nearly a mirror
  // (1e-3) to the widest lobe (1), white (F = 1: only G2 loses energy) and copper-like F0.
  static std::vector<Params> test_grid() {
    std::vector<Params> g;
    for (double a : {0.001, 0.01, 0.1, 0.3, 0.6, 1.0}) {
      g.push_back(make_params({{"roughness", {a}}, {"reflectance", {1.0}}}));
      g.push_back(make_params({{"roughness", {a}}, {"reflectance", {0.95, 0.64, 0.54}}}));
    }
    return g;
  }

  BsdfFlags flags() const { return is_black(f0) ? kNone : kGlossy | kReflection; }

  Color eval(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const { return eval_pdf(wo, wi, ctx).f; }
  float pdf(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const { return eval_pdf(wo, wi, ctx).pdf; }
  // f and pdf from one half vector, one D and one pair of Lambdas.
  BsdfEval eval_pdf(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const {
    Terms t;
    if (!active(wo, ctx) || !terms(wo, wi, t)) return {};
    BsdfEval r;
    r.f = fresnel(t.cos_h) * float(t.d * t.g2 / (4.0 * double(wo.z) * double(wi.z)));
    r.pdf = float(t.d / ((1.0 + t.lambda_o) * 4.0 * double(wo.z)));  // G1(wo) D / (4 cos_o)
    return r;
  }
  BsdfSample sample(const Vec3& wo, float /*u_lobe*/, Vec2 u, const BsdfContext& ctx = {}) const {
    if (!active(wo, ctx)) return BsdfSample{};
    const DVec3 h = sample_visible_normal(DVec3(wo), u);
    const DVec3 wod(wo);
    const Vec3 wi = Vec3(2.0 * glm::dot(wod, h) * h - wod);
    // The record is that of the float direction returned, so that it equals eval_pdf(wo, wi).
    Terms t;
    if (!(wi.z > 0.f) || !terms(wo, wi, t)) return BsdfSample{};  // below the horizon: rejected
    BsdfSample s;
    s.wi = wi;
    s.pdf = float(t.d / ((1.0 + t.lambda_o) * 4.0 * double(wo.z)));
    if (!(s.pdf > 0.f) || !std::isfinite(s.pdf)) return BsdfSample{};
    s.weight = fresnel(t.cos_h) * float((1.0 + t.lambda_o) * t.g2);  // F G2 / G1(wo)
    s.lobe = kGlossy;
    return s;
  }

  // The local model (docs/local-models.md, "The lighting models"): Cook-Torrance with this alpha and
  // F0 (its own); under Phong/Blinn-Phong lighting no diffuse term, c_s = F0, and a Blinn-Phong
  // (half-vector) exponent from the Beckmann/Phong correspondence n = 2 / alpha^2 - 2 [Walter et al.
  // 2007, sec. 5.2] (GGX and Beckmann agree near the peak for the same alpha), clamped to n >= 0
  // (alpha = 1 gives 0, a constant lobe).
  LocalCoefficients local() const {
    const double a = alpha;
    return {Color(0.f), f0, float(std::max(0.0, 2.0 / (a * a) - 2.0)), true, true, alpha};
  }
  // Tester hook (bsdf/testing.hpp): the lobe is sampled through the half vector; histogram h around
  // the normal (where D peaks), with d(omega_i) = 4 |wo.h| d(omega_h).
  static constexpr bool kHalfVectorLobe = true;
  // Tester hook: the exact directional albedo at roughness 1, where D = 1/pi [Walter et al. 2007,
  // eq. 33] and Lambda(w) = (1/cos - 1)/2 [Heitz 2014, eq. 86], so G2 = 2 mu_o mu_i / (mu_o + mu_i)
  // [eq. 99] and f cos_i = F(wo.h) mu_i / (2 pi (mu_o + mu_i)). With Schlick's F the albedo is
  // F0 A + (1 - F0) B: A = 1 - mu_o ln((1 + mu_o) / mu_o), the integral in closed form, and B that of
  // (1 - wo.h)^5 mu_i / (2 pi (mu_o + mu_i)) by quadrature (albedo_b). An uncorrelated G or a
  // wrong Fresnel term changes it (tests/test_bsdf_broken.cpp).
  std::optional<Color> reference_albedo(const Vec3& wo) const {
    if (alpha != 1.f || !(wo.z > 0.f)) return std::nullopt;
    const double mu = std::min(1.0, double(wo.z));
    const double a = 1.0 - mu * std::log((1.0 + mu) / mu), b = f0 == Color(1.f) ? 0.0 : albedo_b(mu);
    return Color(f0) * float(a) + (Color(1.f) - f0) * float(b);
  }

 private:
  struct Terms {
    double d = 0.0, g2 = 0.0, lambda_o = 0.0, cos_h = 0.0;
  };
  bool active(const Vec3& wo, const BsdfContext& ctx) const {
    return wo.z > 0.f && ctx.reflects(kGlossy) && !is_black(f0);
  }

 public:
  // The microfacet pieces, shared with the rough dielectric (bsdf/dielectric.hpp).
  // Smith's Lambda for GGX, in the frame's x/y [Heitz 2014, eq. 86]; any w.z != 0 (even in w.z).
  double lambda(const DVec3& w) const {
    const double ax = alpha, ay = alpha;
    const double a2 = (ax * ax * w.x * w.x + ay * ay * w.y * w.y) / (w.z * w.z);
    return a2 / (2.0 * (1.0 + std::sqrt(1.0 + a2)));  // (sqrt(1 + a2) - 1) / 2 without cancellation
  }
  // The GGX distribution of the unit half vector h [Walter et al. 2007, eq. 33].
  double distribution(const DVec3& h) const {
    const double ax = alpha, ay = alpha;
    const double e = h.x * h.x / (ax * ax) + h.y * h.y / (ay * ay) + h.z * h.z;
    return 1.0 / (M_PI * ax * ay * e * e);
  }

 private:
  Color fresnel(double cos_h) const {
    const double m = std::clamp(1.0 - cos_h, 0.0, 1.0), m2 = m * m;
    const float w = float(m2 * m2 * m);
    return f0 + (Color(1.f) - f0) * w;
  }
  // h, D, the Lambdas and G2 of a pair of directions above the horizon; false when f = 0. Symmetric
  // in wo and wi to the last bit (sums of two terms; wo.h and wi.h averaged), so f is reciprocal.
  bool terms(const Vec3& wo, const Vec3& wi, Terms& t) const {
    if (!(wo.z > 0.f) || !(wi.z > 0.f)) return false;
    const DVec3 o(wo), i(wi);
    DVec3 h = o + i;
    const double len = glm::length(h);
    if (!(len > 1e-12)) return false;
    h /= len;
    t.cos_h = 0.5 * (glm::dot(o, h) + glm::dot(i, h));
    if (!(t.cos_h > 0.0)) return false;
    t.d = distribution(h);
    t.lambda_o = lambda(o);
    t.g2 = 1.0 / (1.0 + t.lambda_o + lambda(i));
    return std::isfinite(t.d) && t.d > 0.0;
  }
  // B(mu_o) above: tensor 8-point Gauss-Legendre [Abramowitz & Stegun, table 25.4] on 8 equal
  // pieces of phi in [0, pi] (twice: the integrand is even in phi) and pieces of mu_i that double in
  // length from mu_o / 16 (the integrand's scale near mu_i = 0 is mu_o). Relative error < 1e-7
  // against adaptive quadrature at every tested angle (tests/test_bsdf_broken.cpp).
  static double albedo_b(double mu_o) {
    static constexpr double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
    static constexpr double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
    const double sin_o = std::sqrt(std::max(0.0, 1.0 - mu_o * mu_o));
    auto g = [&](double mu_i, double phi) {
      const double sin_i = std::sqrt(std::max(0.0, 1.0 - mu_i * mu_i));
      const double c = std::sqrt(std::max(0.0, 0.5 * (1.0 + sin_o * sin_i * std::cos(phi) + mu_o * mu_i)));
      const double m = 1.0 - c, m2 = m * m;
      return m2 * m2 * m * mu_i / (2.0 * M_PI * (mu_o + mu_i));
    };
    double sum = 0.0;
    for (double m0 = 0.0, m1 = mu_o / 16.0; m0 < 1.0; m0 = m1, m1 = std::min(1.0, 2.0 * m1))
      for (int p = 0; p < 8; ++p) {
        const double p0 = M_PI * p / 8.0, hp = M_PI / 16.0, cp = p0 + hp, hm = 0.5 * (m1 - m0), cm = 0.5 * (m0 + m1);
        for (int i = 0; i < 8; ++i)
          for (int j = 0; j < 8; ++j) {
            const double xi = i < 4 ? -x[3 - i] : x[i - 4], wi = i < 4 ? w[3 - i] : w[i - 4];
            const double xj = j < 4 ? -x[3 - j] : x[j - 4], wj = j < 4 ? w[3 - j] : w[j - 4];
            sum += wi * wj * hm * hp * g(cm + hm * xi, cp + hp * xj);
          }
      }
    return 2.0 * sum;
  }

 public:
  // A visible normal for wo (wo.z > 0) [Heitz 2018, listing 1]: stretch wo to the hemisphere
  // configuration, sample a point on the projected hemisphere, unstretch.
  DVec3 sample_visible_normal(const DVec3& wo, Vec2 u) const {
    const double ax = alpha, ay = alpha;
    const DVec3 vh = glm::normalize(DVec3(ax * wo.x, ay * wo.y, wo.z));
    const double lensq = vh.x * vh.x + vh.y * vh.y;
    const DVec3 t1 = lensq > 0.0 ? DVec3(-vh.y, vh.x, 0.0) / std::sqrt(lensq) : DVec3(1.0, 0.0, 0.0);
    const DVec3 t2 = glm::cross(vh, t1);
    const double r = std::sqrt(double(u.x)), phi = 2.0 * M_PI * double(u.y);
    const double p1 = r * std::cos(phi), s = 0.5 * (1.0 + vh.z);
    const double p2 = (1.0 - s) * std::sqrt(std::max(0.0, 1.0 - p1 * p1)) + s * r * std::sin(phi);
    const DVec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0, 1.0 - p1 * p1 - p2 * p2)) * vh;
    return glm::normalize(DVec3(ax * nh.x, ay * nh.y, std::max(0.0, nh.z)));
  }
};

}  // namespace rendeq
