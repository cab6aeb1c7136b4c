#pragma once
// Dielectric interface (glass): the first BSDF with transmission [pbrt-v4, sec. 9.5, DielectricBxDF].
// `ior` is the relative index of refraction eta = eta_inside / eta_outside; the outside is the side
// of the geometric normal's front face (scene.hpp), so the integrators hand it wo in the unflipped
// frame and cos(theta_o) = wo.z < 0 means wo is inside.
// Smooth (roughness 0): a delta reflection and a delta refraction chosen with the probabilities of
// the exact unpolarised Fresnel reflectance R and T = 1 - R (fresnel_dielectric) [pbrt-v4, sec. 9.5.2,
// eq. 9.4-9.5; Born & Wolf, "Principles of Optics", sec. 1.5.2]; total internal reflection when
// Snell's law has no solution (R = 1). Refraction scales radiance by (eta_o / eta_i)^2 (the side of
// wo over that of wi) for TransportMode::kRadiance and not for kImportance, the adjoint BSDF
// [Veach 1997, sec. 5.2; pbrt-v4, sec. 9.5.2]. ior = 1 is index-matched: no interface, pure
// transmission wi = -wo with weight 1 (R = 0), whatever the roughness.
// Rough (roughness alpha > 0): the GGX microfacet BSDF of Walter et al. 2007 ("Microfacet Models for
// Refraction through Rough Surfaces", EGSR) with the height-correlated Smith G2 [Heitz 2014] and the
// generalised half vector h = normalize(eta_p wi + wo) (eta_p = eta_i / eta_o for refraction, 1 for
// reflection) [eq. 16], as pbrt-v4's DielectricBxDF (sec. 9.7):
//   reflection  f = D F G2 / (4 |cos_o cos_i|),
//   refraction  f = D (1 - F) G2 |wi.h| |wo.h| / ((wi.h + wo.h / eta_p)^2 |cos_o cos_i|) [eq. 21], / eta_p^2 for radiance;
// sampled by the visible normals of wo's side [Heitz 2018] (TrowbridgeReitz::sample_visible_normal, bsdf/microfacet.hpp), then
// reflection or refraction about h with probabilities F and 1 - F; the pdf is D_wo(h) times the
// Jacobian 1 / (4 |wo.h|) [eq. 14] or |wi.h| / (wi.h + wo.h / eta_p)^2 [eq. 17].
// Sample records of the delta lobes: pdf = the discrete probability of the lobe chosen (R or T,
// renormalised over the lobes of the context), weight = (R or T (eta_o/eta_i)^2) / pdf.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include "rendeq/bsdf/common.hpp"
#include "rendeq/bsdf/microfacet.hpp"

namespace rendeq {

// Unpolarised Fresnel reflectance of a dielectric interface for light arriving at cos(theta_i) = c
// from the side where the relative index (other side / this side) is eta when c > 0 and 1/eta when
// c < 0: R = (r_par^2 + r_perp^2) / 2 with the amplitude coefficients r_par = (eta c_i - c_t) /
// (eta c_i + c_t), r_perp = (c_i - eta c_t) / (c_i + eta c_t) [pbrt-v4, sec. 9.5.2, eq. 9.4-9.5];
// 1 under total internal reflection (sin^2 theta_t >= 1).
inline double fresnel_dielectric(double c, double eta) {
  c = std::clamp(c, -1.0, 1.0);
  if (c < 0.0) {
    eta = 1.0 / eta;
    c = -c;
  }
  const double sin2_t = (1.0 - c * c) / (eta * eta);  // Snell's law [pbrt-v4, eq. 9.2]
  if (sin2_t >= 1.0) return 1.0;
  const double ct = std::sqrt(std::max(0.0, 1.0 - sin2_t));
  const double r_par = (eta * c - ct) / (eta * c + ct), r_perp = (c - eta * ct) / (c + eta * ct);
  return 0.5 * (r_par * r_par + r_perp * r_perp);
}

// The refraction of w (pointing away from the surface) through the interface with normal n on w's
// side and relative index eta (other side / w's side): wt = -w / eta + (c_i / eta - c_t) n
// [pbrt-v4, sec. 9.5.1, Refract]; false under total internal reflection.
inline bool refract_dir(const DVec3& w, DVec3 n, double eta, DVec3& wt) {
  double c = glm::dot(n, w);
  if (c < 0.0) {
    eta = 1.0 / eta;
    c = -c;
    n = -n;
  }
  const double sin2_t = std::max(0.0, 1.0 - c * c) / (eta * eta);
  if (sin2_t >= 1.0) return false;
  const double ct = std::sqrt(1.0 - sin2_t);
  wt = -w / eta + (c / eta - ct) * n;
  return true;
}

struct Dielectric {
  static constexpr std::string_view kName = "dielectric";
  static constexpr bool kTransmits = true;  // flags() may hold kTransmission (bsdf/common.hpp, transmits)
  static constexpr std::array<ParamSpec, 2> kParams{{
      {"ior", ParamKind::kScalar, 1.5f, "relative index of refraction inside / outside (outside: the front face's side), > 0"},
      {"roughness", ParamKind::kScalar, 0.f, "GGX alpha in [0, 1]; 0: smooth (delta reflection and refraction)"}}};

  float eta = param_spec(kParams, "ior").default_value;
  float alpha = param_spec(kParams, "roughness").default_value;

  static Dielectric from_params(const Params& p) {
    Dielectric d;
    d.eta = p.scalar(param_spec(kParams, "ior"));
    d.alpha = p.scalar(param_spec(kParams, "roughness"));
    if (!(d.eta > 0.f)) throw ParamError("dielectric: ior must be > 0 (it is a ratio of refractive indices)");
    if (d.alpha > 1.f) throw ParamError("dielectric: roughness > 1 is outside GGX's range [0, 1]");
    return d;
  }
  Params params() const { return make_params({{"ior", {eta}}, {"roughness", {alpha}}}); }
  // MTL glass (docs/scene-format.md, "OBJ and MTL"; which materials are glass: mtl_claim): ior =
  // Ni, roughness alpha = Pr^2 of the perceptual roughness Pr [Burley 2012, sec. 5.4], as ggx's (Pr 0:
  // smooth glass).
  static Params from_mtl(const MtlValues& m) {
    return make_params({{"ior", {m.Ni}}, {"roughness", {std::min(1.0, double(m.Pr) * double(m.Pr))}}});
  }
  // Glass: a transparent material (d < 1, or Tr > 0) or illum 4, 6 or 7 (transparency, refraction)
  // [Wavefront MTL specification, "illum"].
  static MtlClaim mtl_claim(const MtlValues& m) {
    return m.d < 1.0 || m.illum == 4 || m.illum == 6 || m.illum == 7 ? MtlClaim::kTransparency : MtlClaim::kNone;
  }
  // The parameter grid of the statistical tests (docs/brdf-tests.md). Smooth: index-matched (1) and
  // nearly (1.0001), glass (1.5), diamond (2.4), and a bubble in glass (1/1.5). Rough: alpha from
  // nearly smooth (1e-3) to 1 for glass, diamond and the bubble; at ior 1.0001 only alpha 0.3 and 1:
  // its refracted lobe is (eta - 1) alpha wide, 1e-7 rad at alpha 1e-3, below the resolution of a
  // float direction (6e-8), so the tester's histogram of h could not resolve it there.
  static std::vector<Params> test_grid() {
    std::vector<Params> g;
    for (double e : {1.0, 1.0001, 1.5, 2.4, 1.0 / 1.5}) g.push_back(make_params({{"ior", {e}}, {"roughness", {0.0}}}));
    for (double e : {1.5, 2.4, 1.0 / 1.5})
      for (double a : {0.001, 0.01, 0.1, 0.3, 1.0}) g.push_back(make_params({{"ior", {e}}, {"roughness", {a}}}));
    for (double a : {0.3, 1.0}) g.push_back(make_params({{"ior", {1.0001}}, {"roughness", {a}}}));
    return g;
  }

  // ior = 1 is no interface at all (pbrt-v4 treats it as smooth too: the half vector of straight
  // transmission is 0).
  bool smooth() const { return alpha == 0.f || eta == 1.f; }
  BsdfFlags flags() const {
    if (eta == 1.f) return kSpecular | kTransmission;
    return (smooth() ? kSpecular : kGlossy) | kReflection | kTransmission;
  }

  // Smooth: a delta BSDF, eval and pdf of any given pair are 0 (only sample() reaches its lobes).
  Color eval(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const { return eval_pdf(wo, wi, ctx).f; }
  float pdf(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const { return eval_pdf(wo, wi, ctx).pdf; }
  BsdfEval eval_pdf(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const {
    if (smooth()) return {};
    return rough_eval(DVec3(wo), DVec3(wi), ctx);
  }

  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u, const BsdfContext& ctx = {}) const {
    return smooth() ? sample_smooth(wo, u_lobe, ctx) : sample_rough(wo, u_lobe, u, ctx);
  }

  // The local model (docs/local-models.md, "The lighting models") has no transmission: a dielectric
  // is its Fresnel reflection at normal incidence ((eta - 1) / (eta + 1))^2 [pbrt-v4, eq. 9.4 at
  // theta = 0] as a specular term with the mirror's exponent (smooth) or GGX's Blinn-Phong exponent
  // 2 / alpha^2 - 2 (rough, as ggx.hpp's local), with a warning (local_warnings, integrators/local.hpp).
  LocalCoefficients local() const {
    const double r = (double(eta) - 1.0) / (double(eta) + 1.0), a = alpha;
    const float n = smooth() ? kDeltaLocalShininess : float(std::max(0.0, 2.0 / (a * a) - 2.0));
    return {Color(0.f), Color(float(r * r)), n, !smooth()};
  }
  // Tester hooks (bsdf/testing.hpp): the relative index, from which the tester computes Snell's
  // directions and the Fresnel reflectance on its own (smooth) and its half-vector chart of both
  // sides (rough).
  double relative_ior() const { return eta; }
  static constexpr bool kHalfVectorLobe = true;

 private:
  // The masked lobe probabilities: reflection F, refraction 1 - F, each if the context has its side.
  static void lobe_probabilities(unsigned lobes, unsigned kind, double F, double& pr, double& pt) {
    pr = (lobes & kind) && (lobes & kReflection) ? F : 0.0;
    pt = (lobes & kind) && (lobes & kTransmission) ? 1.0 - F : 0.0;
  }
  TrowbridgeReitz microfacets() const { return {double(alpha), double(alpha)}; }
  // f and pdf of the rough interface (the formulas above), in double.
  BsdfEval rough_eval(const DVec3& wo_in, const DVec3& wi_in, const BsdfContext& ctx) const {
    const DVec3 wo = glm::normalize(wo_in), wi = glm::normalize(wi_in);
    const double co = wo.z, ci = wi.z;
    if (co == 0.0 || ci == 0.0) return {};
    const bool reflect = co * ci > 0.0;
    const double etap = reflect ? 1.0 : co > 0.0 ? double(eta) : 1.0 / double(eta);
    DVec3 h = wi * etap + wo;
    const double len = glm::length(h);
    if (!(len > 1e-300)) return {};
    h /= len;
    if (h.z < 0.0) h = -h;
    const double dwo = glm::dot(wo, h), dwi = glm::dot(wi, h);
    if (dwi * ci <= 0.0 || dwo * co <= 0.0) return {};  // back-facing microfacets [pbrt-v4, sec. 9.7.3]
    // F from the cosine that is well conditioned and the same for f(wo, wi) and f(wi, wo), so that
    // reciprocity holds to rounding: reflection the mean of the two (equal) cosines, refraction the
    // cosine on the denser side (the other one goes to 0 near total internal reflection, where F
    // changes fastest).
    const bool wo_dense = (co > 0.0) == (eta < 1.f);
    const double F = reflect ? fresnel_dielectric(0.5 * (dwo + dwi), eta)
                             : fresnel_dielectric(wo_dense ? dwo : dwi, eta);
    double pr, pt;
    lobe_probabilities(ctx.lobes, kGlossy, F, pr, pt);
    if (!((reflect ? pr : pt) > 0.0)) return {};
    const TrowbridgeReitz g = microfacets();
    const double D = g.distribution(h), lo = g.lambda(wo), G2 = 1.0 / (1.0 + lo + g.lambda(wi));
    const double vndf = D * std::fabs(dwo) / ((1.0 + lo) * std::fabs(co));  // G1(wo) |wo.h| D / |cos_o| [Heitz 2018, eq. 3]
    BsdfEval e;
    if (reflect) {
      e.f = Color(float(D * G2 * F / std::fabs(4.0 * co * ci)));
      e.pdf = float(vndf / (4.0 * std::fabs(dwo)) * pr / (pr + pt));
    } else {
      const double denom = (dwi + dwo / etap) * (dwi + dwo / etap);
      double ft = D * (1.0 - F) * G2 * std::fabs(dwi * dwo / (denom * co * ci));
      if (ctx.mode == TransportMode::kRadiance) ft /= etap * etap;
      e.f = Color(float(ft));
      e.pdf = float(vndf * std::fabs(dwi) / denom * pt / (pr + pt));
    }
    if (!std::isfinite(e.pdf) || !is_finite(e.f)) return {};
    return e;
  }
  BsdfSample sample_rough(const Vec3& wo, float u_lobe, Vec2 u, const BsdfContext& ctx) const {
    if (!(wo.z != 0.f)) return BsdfSample{};
    const DVec3 o(wo);
    const DVec3 h = microfacets().sample_visible_normal(o.z > 0.0 ? o : -o, u);  // h.z >= 0, seen from wo's side
    const double F = fresnel_dielectric(glm::dot(o, h), eta);
    double pr, pt;
    lobe_probabilities(ctx.lobes, kGlossy, F, pr, pt);
    if (!(pr + pt > 0.0)) return BsdfSample{};
    DVec3 wi;
    if (double(u_lobe) < pr / (pr + pt)) {
      wi = 2.0 * glm::dot(o, h) * h - o;  // reflection about h [Walter et al. 2007, eq. 13]
      if (!(wi.z * o.z > 0.0)) return BsdfSample{};
    } else if (!refract_dir(o, h, eta, wi) || !(wi.z * o.z < 0.0)) {
      return BsdfSample{};  // total internal reflection at this microfacet, or through to wo's side
    }
    // The record is that of the float direction returned, so that it equals eval_pdf(wo, wi).
    BsdfSample s;
    s.wi = Vec3(glm::normalize(wi));
    const BsdfEval e = rough_eval(o, DVec3(s.wi), ctx);
    if (!(e.pdf > 0.f) || !(s.wi.z * wo.z != 0.f)) return BsdfSample{};
    s.pdf = e.pdf;
    s.weight = e.f * (std::fabs(s.wi.z) / e.pdf);
    s.lobe = kGlossy;
    return s;
  }
  BsdfSample sample_smooth(const Vec3& wo, float u_lobe, const BsdfContext& ctx) const {
    if (!(wo.z != 0.f) || !(ctx.lobes & kSpecular)) return BsdfSample{};
    const DVec3 o(wo);
    const double R = eta == 1.f ? 0.0 : fresnel_dielectric(o.z, eta), T = 1.0 - R;
    const double pr = (ctx.lobes & kReflection) ? R : 0.0, pt = (ctx.lobes & kTransmission) ? T : 0.0;
    if (!(pr + pt > 0.0)) return BsdfSample{};
    BsdfSample s;
    s.lobe = kSpecular;
    if (double(u_lobe) < pr / (pr + pt)) {  // reflection about the normal [pbrt-v4, sec. 9.3]
      s.wi = Vec3(-wo.x, -wo.y, wo.z);
      s.pdf = float(pr / (pr + pt));
      s.weight = Color(float(R / (pr / (pr + pt))));
      return s;
    }
    DVec3 wt;
    if (!refract_dir(o, DVec3(0.0, 0.0, 1.0), eta, wt) || !(wt.z * o.z < 0.0)) return BsdfSample{};
    const double etap = o.z > 0.0 ? double(eta) : 1.0 / double(eta);  // eta_i / eta_o, wi's side over wo's
    const double p = pt / (pr + pt);
    s.wi = Vec3(glm::normalize(wt));
    s.pdf = float(p);
    s.weight = Color(float(T / p / (ctx.mode == TransportMode::kRadiance ? etap * etap : 1.0)));
    return s;
  }
};

}  // namespace rendeq
