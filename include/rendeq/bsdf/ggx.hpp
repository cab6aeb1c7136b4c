#pragma once
// GGX (Trowbridge-Reitz) microfacet conductor [Walter et al. 2007, "Microfacet Models for Refraction
// through Rough Surfaces", EGSR]:
//   f = D(h) F(wo.h) G2(wo, wi) / (4 cos(theta_o) cos(theta_i)),  h = (wo + wi) / |wo + wi|,
// with
//   D   the GGX distribution [Walter et al. 2007, eq. 33; anisotropic: Heitz 2014, eq. 85], in the
//       shading frame (x the tangent dp/du, y the bitangent):
//       D(h) = 1 / (pi ax ay (hx^2/ax^2 + hy^2/ay^2 + hz^2)^2), ax = ay = roughness (isotropic) or
//       ax = roughness_u, ay = roughness_v (anisotropic),
//   F   Schlick's approximation F0 + (1 - F0)(1 - wo.h)^5 [Schlick 1994], F0 = reflectance, or with
//       `eta` and `k` the exact unpolarised Fresnel reflectance of a conductor of complex index eta + i k
//       per channel [pbrt-v4, sec. 9.3.6] (fresnel_conductor, bsdf/ggx_microfacet.hpp),
//   G2  the height-correlated Smith masking-shadowing 1 / (1 + Lambda(wo) + Lambda(wi))
//       [Heitz 2014, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs",
//       JCGT 3(2), eq. 99], with GGX's Lambda(w) = (-1 + sqrt(1 + a2)) / 2,
//       a2 = (ax^2 wx^2 + ay^2 wy^2) / wz^2 [Heitz 2014, eq. 86 and sec. 5.3] (bsdf/ggx_microfacet.hpp).
// Sampling: the distribution of visible normals D_wo(h) = G1(wo) max(0, wo.h) D(h) / cos(theta_o)
// [Heitz 2018, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4), eq. 3 and its listing],
// wi = reflect(wo, h), so p(wi) = D_wo(h) / (4 |wo.h|) = G1(wo) D(h) / (4 cos(theta_o)) [eq. 17];
// directions below the horizon are rejected. The weight f cos(theta_i) / p is F G2 / G1(wo) <= F.
// Everything is computed in double from the float directions (bsdf/ggx_microfacet.hpp says why).
// Single scattering loses energy at high roughness; the tester's reference albedo is exact at
// roughness 1 (reference_albedo). `multiscatter` w > 0 adds w times the Kulla-Conty compensation lobe
// f_ms = F_ms (1 - E(mu_o)) (1 - E(mu_i)) / (pi (1 - E_avg)), F_ms = F_avg^2 E_avg / (1 - F_avg (1 - E_avg))
// [Kulla & Conty 2017, slides 16-18], E and E_avg of GGX with F = 1 (bsdf/ggx_energy.hpp), F_avg =
// 2 int F mu dmu (Schlick: F0 + (1 - F0) / 21), anisotropic lobes at alpha = sqrt(ax ay); sampled as a
// mixture with a cosine lobe (one-sample MIS over the two lobes, pdf the mixture's [Veach 1997, sec. 9.2.4]).
// A black reflectance is a black surface (flags() = kNone, f = 0), not Schlick's grazing reflection
// of F0 = 0.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <set>
#include "rendeq/bsdf/common.hpp"
#include "rendeq/bsdf/ggx_energy.hpp"
#include "rendeq/bsdf/ggx_microfacet.hpp"
#include "rendeq/math/warp.hpp"

namespace rendeq {

struct Ggx {
  static constexpr std::string_view kName = "ggx";
  static constexpr std::array<ParamSpec, 7> kParams{{
      {"roughness", ParamKind::kScalar, 0.3f, "GGX alpha in (0, 1] (alpha = 0 is a mirror: use `mirror`); or roughness_u and roughness_v"},
      {"roughness_u", ParamKind::kScalar, 0.f, "anisotropic GGX: alpha_x in (0, 1] along the shading tangent dp/du, with roughness_v, instead of roughness", true},
      {"roughness_v", ParamKind::kScalar, 0.f, "anisotropic GGX: alpha_y in (0, 1] along the bitangent n x dp/du, with roughness_u, instead of roughness", true},
      {"reflectance", ParamKind::kColor, 0.9f, "Schlick F0 (normal-incidence reflectance) in [0,1] per channel; or eta and k"},
      {"eta", ParamKind::kColor, 0.f, "a conductor's complex index eta + i k, real part > 0 per channel, instead of reflectance: the exact Fresnel term", true},
      {"k", ParamKind::kColor, 0.f, "the complex index's imaginary part (extinction) >= 0 per channel, with eta (default 0)", true},
      {"multiscatter", ParamKind::kScalar, 0.f, "Kulla-Conty energy compensation in [0, 1]: 0 single scattering (default), 1 the energy lost to multiple scattering restored", true}}};

  float alpha_x = param_spec(kParams, "roughness").default_value;  // along the shading frame's x (the tangent)
  float alpha_y = param_spec(kParams, "roughness").default_value;  // along its y (the bitangent)
  Color f0{param_spec(kParams, "reflectance").default_value};
  Color eta{0.f}, k{0.f};  // eta > 0: the conductor's Fresnel term instead of Schlick's (f0 unused)
  float multiscatter = 0.f;  // w: the weight of the compensation lobe (0: none, and none of its cost)
  Color ms_scale{0.f};       // w F_ms / (pi (1 - E_avg)), set by from_params
  float ms_alpha = 0.f;      // the tables' alpha, sqrt(ax ay)
  float ms_weight = 0.f;     // the luminance of the compensation lobe's albedo over 1 - E(mu_o)

  // Which parameters go together (docs/scene-format.md, "materials"): `keys` are those given, as values
  // or textures; the loader calls this for a textured material too (HasKeyCheck, bsdf/list.hpp).
  static void check_keys(const std::set<std::string>& keys) {
    const bool r = keys.count("roughness"), u = keys.count("roughness_u"), v = keys.count("roughness_v");
    if (r && (u || v))
      throw ParamError("ggx: give either 'roughness' (isotropic) or 'roughness_u' and 'roughness_v' (anisotropic), not both");
    if (u != v) throw ParamError(std::string("ggx: '") + (u ? "roughness_u" : "roughness_v") + "' needs '" +
                                 (u ? "roughness_v" : "roughness_u") + "' (anisotropic GGX takes both)");
    const bool f = keys.count("reflectance"), e = keys.count("eta"), k = keys.count("k");
    if (f && (e || k))
      throw ParamError("ggx: give either 'reflectance' (Schlick's F0) or 'eta' and 'k' (a conductor's complex index), not both");
    if (k && !e) throw ParamError("ggx: 'k' needs 'eta' (the complex index eta + i k)");
  }
  // A parameter table's Params (a texture's view) holds the optional parameters at 0 when not given.
  static Ggx from_params(const Params& p) {
    std::set<std::string> keys;
    for (const auto& kv : p.values()) keys.insert(kv.first);
    check_keys(keys);
    Ggx g;
    const float u = p.scalar(param_spec(kParams, "roughness_u")), v = p.scalar(param_spec(kParams, "roughness_v"));
    const bool aniso = keys.count("roughness_u") || u != 0.f || v != 0.f;
    g.alpha_x = g.alpha_y = p.scalar(param_spec(kParams, "roughness"));
    if (aniso) g.alpha_x = u, g.alpha_y = v;
    g.f0 = p.color(param_spec(kParams, "reflectance"));
    for (auto [a, name] : {std::pair{g.alpha_x, aniso ? "roughness_u" : "roughness"}, std::pair{g.alpha_y, aniso ? "roughness_v" : "roughness"}}) {
      if (!(a > 0.f))
        throw ParamError(std::string("ggx: ") + name + " must be > 0 (the GGX lobe degenerates to a delta at 0: use `mirror`)");
      if (a > 1.f) throw ParamError(std::string("ggx: ") + name + " > 1 is outside GGX's range (0, 1]");
    }
    if (max_component(g.f0) > 1.f) throw ParamError("ggx: reflectance > 1 creates energy");
    g.eta = p.color(param_spec(kParams, "eta")), g.k = p.color(param_spec(kParams, "k"));
    if (keys.count("eta") || !is_black(g.eta) || !is_black(g.k)) {
      for (int c = 0; c < 3; ++c) {
        if (!(g.eta[c] > 0.f) || !std::isfinite(g.eta[c]))
          throw ParamError("ggx: eta must be > 0 and finite in every channel (the real part of a conductor's index), got " +
                           std::to_string(g.eta[c]));
        if (!(g.k[c] >= 0.f) || !std::isfinite(g.k[c]))
          throw ParamError("ggx: k must be >= 0 and finite in every channel, got " + std::to_string(g.k[c]));
      }
    }
    g.multiscatter = p.scalar(param_spec(kParams, "multiscatter"));
    if (!(g.multiscatter >= 0.f && g.multiscatter <= 1.f))
      throw ParamError("ggx: multiscatter must be in [0, 1] (the weight of the energy compensation), got " +
                       std::to_string(g.multiscatter));
    if (g.multiscatter > 0.f) g.set_compensation();
    return g;
  }
  bool conductor() const { return eta.x > 0.f; }
  bool isotropic() const { return alpha_x == alpha_y; }
  Params params() const {
    Params p = conductor() ? make_params({{"eta", rgb(eta)}, {"k", rgb(k)}}) : make_params({{"reflectance", rgb(f0)}});
    if (isotropic()) p.set("roughness", {alpha_x});
    else p.set("roughness_u", {alpha_x}), p.set("roughness_v", {alpha_y});
    if (multiscatter > 0.f) p.set("multiscatter", {multiscatter});
    return p;
  }
  // MTL's PBR extension for a metal (Pm > 0; docs/scene-format.md, "OBJ and MTL"): reflectance = the
  // base colour Kd, alpha = Pr^2 of the perceptual roughness Pr [Burley 2012, "Physically-Based Shading
  // at Disney", sec. 5.4], at least 1e-3 (Pr = 0 would be a mirror).
  static Params from_mtl(const MtlValues& m) {
    return make_params({{"roughness", {std::clamp(double(m.Pr) * double(m.Pr), 1e-3, 1.0)}}, {"reflectance", rgb(m.Kd)}});
  }
  // An MTL material without rendeq_brdf is a GGX metal when Pm > 0 (the strongest claim).
  static MtlClaim mtl_claim(const MtlValues& m) { return m.Pm > 0.f ? MtlClaim::kMetal : MtlClaim::kNone; }
  // The parameter grid of the statistical tests (docs/brdf-tests.md): roughness from nearly a mirror
  // (1e-3) to the widest lobe (1), white (F = 1: only G2 loses energy) and copper-like F0; anisotropic
  // (alpha_x x alpha_y): a narrow lobe stretched 10x along y, a wide one 10x narrower along y, and
  // nearly a mirror along x against 1 along y, all white.
  static std::vector<Params> test_grid() {
    std::vector<Params> g;
    for (double a : {0.001, 0.01, 0.1, 0.3, 0.6, 1.0}) {
      g.push_back(make_params({{"roughness", {a}}, {"reflectance", {1.0}}}));
      g.push_back(make_params({{"roughness", {a}}, {"reflectance", {0.95, 0.64, 0.54}}}));
    }
    for (auto [u, v] : {std::pair{0.05, 0.5}, std::pair{1.0, 0.1}, std::pair{0.001, 1.0}})
      g.push_back(make_params({{"roughness_u", {u}}, {"roughness_v", {v}}, {"reflectance", {1.0}}}));
    // Conductors (eta, k): a gold-like RGB index (the values commonly used for gold in RGB renderers),
    // and a weak absorber (1.5, 0.1), nearly a dielectric, whose Fresnel term varies the most.
    for (double a : {0.01, 0.3, 1.0}) {
      g.push_back(make_params({{"roughness", {a}}, {"eta", {0.143, 0.374, 1.442}}, {"k", {3.983, 2.385, 1.603}}}));
      g.push_back(make_params({{"roughness", {a}}, {"eta", {1.5}}, {"k", {0.1}}}));
    }
    // Kulla-Conty compensation: copper-like F0 (its albedo stays below 1 by more than the tables'
    // error; the white furnace's albedo of 1 is tests/test_ggx_multiscatter.cpp's), a gold conductor,
    // and half the compensation on a white anisotropic lobe.
    for (double a : {0.1, 0.6, 1.0})
      g.push_back(make_params({{"roughness", {a}}, {"reflectance", {0.95, 0.64, 0.54}}, {"multiscatter", {1.0}}}));
    g.push_back(make_params({{"roughness", {0.5}}, {"eta", {0.143, 0.374, 1.442}}, {"k", {3.983, 2.385, 1.603}}, {"multiscatter", {1.0}}}));
    g.push_back(make_params({{"roughness_u", {1.0}}, {"roughness_v", {0.1}}, {"reflectance", {1.0}}, {"multiscatter", {0.5}}}));
    return g;
  }

  BsdfFlags flags() const { return black() ? kNone : kGlossy | kReflection; }

  Color eval(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const { return eval_pdf(wo, wi, ctx).f; }
  float pdf(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const { return eval_pdf(wo, wi, ctx).pdf; }
  // f and pdf from one half vector, one D and one pair of Lambdas.
  BsdfEval eval_pdf(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const {
    Terms t;
    if (!active(wo, ctx)) return {};
    BsdfEval r;
    if (terms(wo, wi, t)) {
      r.f = fresnel(t.cos_h) * float(t.d * t.g2 / (4.0 * double(wo.z) * double(wi.z)));
      r.pdf = float(t.d / ((1.0 + t.lambda_o) * 4.0 * double(wo.z)));  // G1(wo) D / (4 cos_o)
    }
    if (multiscatter > 0.f && wi.z > 0.f) add_compensation(wo, wi, r);
    return r;
  }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u, const BsdfContext& ctx = {}) const {
    if (!active(wo, ctx)) return BsdfSample{};
    if (multiscatter > 0.f) return sample_mixture(wo, u_lobe, u, ctx);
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

  // The local model (docs/local-models.md, "The lighting models"): Cook-Torrance with these alphas
  // and F0 (its own: the same D and G, in the same tangent frame); under Phong/Blinn-Phong lighting no
  // diffuse term, c_s = F0, and a Blinn-Phong (half-vector) exponent from the Beckmann/Phong
  // correspondence n = 2 / alpha^2 - 2 [Walter et al. 2007, sec. 5.2] (GGX and Beckmann agree near the
  // peak for the same alpha), clamped to n >= 0 (alpha = 1 gives 0, a constant lobe); an anisotropic
  // lobe takes alpha^2 = alpha_x alpha_y there (those models are isotropic).
  LocalCoefficients local() const {
    const double a2 = isotropic() ? double(alpha_x) * double(alpha_x) : double(alpha_x) * double(alpha_y);
    return {Color(0.f), local_cook_torrance().f0, float(std::max(0.0, 2.0 / a2 - 2.0)), true};
  }
  // Its own local model is Cook-Torrance (CookTorranceCoefficients, bsdf/common.hpp): these alphas, and a
  // conductor's c_s its normal-incidence reflectance with its own F (eta, k).
  CookTorranceCoefficients local_cook_torrance() const {
    return {alpha_x, alpha_y, conductor() ? fresnel(1.0) : f0, eta, k};
  }
  // GGX evaluates the local models' Cook-Torrance lobe, for every BRDF under --lighting cook-torrance
  // (single scattering: the same D, G and F as eval).
  static Ggx from_cook_torrance(const CookTorranceCoefficients& c) {
    Ggx g;
    g.alpha_x = c.alpha_x, g.alpha_y = c.alpha_y, g.f0 = c.f0, g.eta = c.eta, g.k = c.k;
    return g;
  }
  // The local models light the single-scattering lobe only (docs/local-models.md, "The lighting models").
  std::string local_model_loss() const {
    if (!(multiscatter > 0.f)) return {};
    return "has multiscatter " + std::to_string(multiscatter) +
           ": the local models light its single-scattering lobe only, without the energy compensation";
  }
  // An anisotropic lobe depends on the tangent's direction (the loader warns of a shape without uvs).
  bool anisotropic() const { return !isotropic(); }
  // Tester hook (bsdf/testing.hpp): the lobe is sampled through the half vector; histogram h around
  // the normal (where D peaks), with d(omega_i) = 4 |wo.h| d(omega_h).
  static constexpr bool kHalfVectorLobe = true;
  // Tester hook: the exact directional albedo at roughness 1, where D = 1/pi [Walter et al. 2007,
  // eq. 33] and Lambda(w) = (1/cos - 1)/2 [Heitz 2014, eq. 86], so G2 = 2 mu_o mu_i / (mu_o + mu_i)
  // [eq. 99] and f cos_i = F(wo.h) mu_i / (2 pi (mu_o + mu_i)). With Schlick's F the albedo is
  // F0 A + (1 - F0) B: A = 1 - mu_o ln((1 + mu_o) / mu_o), the integral in closed form, and B that of
  // (1 - wo.h)^5 mu_i / (2 pi (mu_o + mu_i)) by quadrature (ggx_albedo_b, bsdf/ggx_microfacet.hpp). An uncorrelated G or a
  // wrong Fresnel term changes it (tests/test_bsdf_broken.cpp).
  std::optional<Color> reference_albedo(const Vec3& wo) const {
    if (alpha_x != 1.f || alpha_y != 1.f || conductor() || multiscatter > 0.f || !(wo.z > 0.f)) return std::nullopt;
    const double mu = std::min(1.0, double(wo.z));
    const double a = 1.0 - mu * std::log((1.0 + mu) / mu), b = f0 == Color(1.f) ? 0.0 : ggx_albedo_b(mu);
    return Color(f0) * float(a) + (Color(1.f) - f0) * float(b);
  }

 private:
  struct Terms {
    double d = 0.0, g2 = 0.0, lambda_o = 0.0, cos_h = 0.0;
  };
  bool active(const Vec3& wo, const BsdfContext& ctx) const {
    return wo.z > 0.f && ctx.reflects(kGlossy) && !black();
  }
  bool black() const { return !conductor() && is_black(f0); }

  // Kulla-Conty (see the top of the file): the lobe's colour and the mixture's weight from the tables.
  void set_compensation() {
    ms_alpha = float(std::sqrt(double(alpha_x) * double(alpha_y)));
    const double eavg = GgxEnergy::get().average(ms_alpha);
    Color favg = f0 + (Color(1.f) - f0) * (1.f / 21.f);  // 2 int (F0 + (1 - F0)(1 - mu)^5) mu dmu
    if (conductor()) {
      constexpr int kN = 64;  // 2 int F mu dmu, midpoint rule
      for (int c = 0; c < 3; ++c) {
        double sum = 0.0;
        for (int i = 0; i < kN; ++i) {
          const double mu = (i + 0.5) / kN;
          sum += fresnel_conductor(mu, eta[c], k[c]) * mu;
        }
        favg[c] = float(2.0 * sum / kN);
      }
    }
    ms_scale = Color(0.f), ms_weight = 0.f;
    if (!(1.0 - eavg > 1e-6)) return;  // a lobe this narrow loses nothing to multiple scattering
    for (int c = 0; c < 3; ++c) {
      const double fa = favg[c], fms = fa * fa * eavg / (1.0 - fa * (1.0 - eavg));
      ms_scale[c] = float(double(multiscatter) * fms / (M_PI * (1.0 - eavg)));
    }
    ms_weight = float(double(luminance(ms_scale)) * M_PI * (1.0 - eavg));
  }
  // f += f_ms, pdf = the mixture's: P p_ss + (1 - P) cos_i / pi, P from wo alone (ss_probability).
  void add_compensation(const Vec3& wo, const Vec3& wi, BsdfEval& r) const {
    const GgxEnergy& e = GgxEnergy::get();
    const double eo = e.albedo(wo.z, ms_alpha), ei = e.albedo(wi.z, ms_alpha);
    r.f += ms_scale * float((1.0 - eo) * (1.0 - ei));
    const double p = ss_probability(eo);
    r.pdf = float(p * double(r.pdf) + (1.0 - p) * double(wi.z) / M_PI);
  }
  // The probability of sampling the single-scattering lobe: its white albedo E(mu_o) against the
  // compensation lobe's, ms_weight (1 - E(mu_o)) (only its luminance: any choice is unbiased).
  double ss_probability(double eo) const {
    const double ms = double(ms_weight) * (1.0 - eo);
    return eo + ms > 0.0 ? eo / (eo + ms) : 1.0;
  }
  BsdfSample sample_mixture(const Vec3& wo, float u_lobe, Vec2 u, const BsdfContext& ctx) const {
    const double p = ss_probability(GgxEnergy::get().albedo(wo.z, ms_alpha));
    Vec3 wi;
    if (double(u_lobe) < p) {
      const DVec3 h = sample_visible_normal(DVec3(wo), u), wod(wo);
      wi = Vec3(2.0 * glm::dot(wod, h) * h - wod);
    } else {
      wi = warp::cosine_hemisphere(u);
    }
    if (!(wi.z > 0.f)) return BsdfSample{};
    const BsdfEval e = eval_pdf(wo, wi, ctx);  // the record of the float direction returned
    if (!(e.pdf > 0.f) || !std::isfinite(e.pdf)) return BsdfSample{};
    BsdfSample s;
    s.wi = wi;
    s.pdf = e.pdf;
    s.weight = e.f * (wi.z / e.pdf);
    s.lobe = kGlossy;
    return s;
  }

 public:
  // The microfacet pieces (bsdf/ggx_microfacet.hpp), shared with the rough dielectric.
  GgxMicrofacets microfacets() const { return {double(alpha_x), double(alpha_y)}; }
  double lambda(const DVec3& w) const { return microfacets().lambda(w); }
  double distribution(const DVec3& h) const { return microfacets().distribution(h); }
  DVec3 sample_visible_normal(const DVec3& wo, Vec2 u) const { return microfacets().sample_visible_normal(wo, u); }

 private:
  Color fresnel(double cos_h) const {
    if (conductor())
      return Color(float(fresnel_conductor(cos_h, eta.x, k.x)), float(fresnel_conductor(cos_h, eta.y, k.y)),
                   float(fresnel_conductor(cos_h, eta.z, k.z)));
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
};

}  // namespace rendeq
