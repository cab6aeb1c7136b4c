#pragma once
// A kd/ks mixture over one glossy lobe, f = kd/pi + ks lobe(wo, wi) [Lewis 1994, "Making Shaders More
// Physically Plausible", Computer Graphics Forum 13(2)]: the contract Phong and Blinn-Phong share
// (parameters and defaults, the kd + ks <= 1 check, renormalization, the MTL mapping, the local-model
// coefficients, eval/pdf/sample with a query context). A BRDF of this family derives from
// KdKsMixture<Self> (CRTP) and defines only its lobe:
//   static constexpr std::string_view kName;  static constexpr bool kBlinn (its local model);
//   static double normalization(double n);    the lobe's factor, so that lobe = norm * shape
//   BsdfEval lobe_eval_pdf(wo, wi) const;     the lobe without ks (in f.x) and the solid-angle pdf of
//                                             sample_lobe, from one evaluation of the lobe's geometry
//   Vec3 sample_lobe(wo, u) const;            a direction drawn from the lobe (may be below the horizon)
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include "rendeq/bsdf/common.hpp"
#include "rendeq/math/warp.hpp"

namespace rendeq {

template <class Self>
struct KdKsMixture {
  static constexpr std::array<ParamSpec, 3> kParams{{
      {"kd", ParamKind::kColor, 0.5f, "diffuse reflectance"},
      {"ks", ParamKind::kColor, 0.5f, "specular reflectance (kd+ks <= 1)"},
      {"shininess", ParamKind::kScalar, 10.f, "lobe exponent n in [0, 1e6]"}}};
  // The largest exponent accepted: up to it the lobe is resolved by single-precision directions and
  // the albedo matches its limit (docs/robustness.md, "Glossy limits (shininess up to 1e6)"); beyond
  // it the lobe is narrower than a float direction's rounding (about 6e-8 rad), cos^n of a sampled
  // direction underflows and its pdf squared (MIS) overflows: up to 43 % NaN samples at 1e30.
  static constexpr double kMaxShininess = 1e6;

  Color kd{param_spec(kParams, "kd").default_value}, ks{param_spec(kParams, "ks").default_value};
  float n = param_spec(kParams, "shininess").default_value;
  float p_spec = 0.5f;  // probability of sampling the glossy lobe: its share of the luminance (kd = ks here)
  float norm = float(Self::normalization(param_spec(kParams, "shininess").default_value));  // once per n

  // kd + ks <= 1 per channel is sufficient for energy conservation [Lafortune & Willems 1994, sec. 3].
  static Self from_params(const Params& p) {
    Self b;
    b.kd = p.color(param_spec(kParams, "kd"));
    b.ks = p.color(param_spec(kParams, "ks"));
    b.n = p.scalar(param_spec(kParams, "shininess"));
    if (double(b.n) > kMaxShininess) {
      char v[32];
      std::snprintf(v, sizeof v, "%g", double(b.n));
      throw ParamError(std::string(Self::kName) + ": shininess " + v +
                       " is above the limit of 1e6 (a narrower lobe is not resolved in single precision; "
                       "for a perfect mirror use a mirror material)");
    }
    if (max_component(b.kd + b.ks) > 1.f + 1e-6f)
      throw ParamError(std::string(Self::kName) + ": kd + ks > 1 in some channel creates energy (use kd+ks <= 1)");
    const float d = luminance(b.kd), s = luminance(b.ks);
    b.p_spec = d + s > 0.f ? s / (d + s) : 0.f;
    b.norm = float(Self::normalization(b.n));
    return b;
  }
  Params params() const { return make_params({{"kd", rgb(kd)}, {"ks", rgb(ks)}, {"shininess", {n}}}); }

  // kd + ks > 1 is refused unless the material asks for "renormalize": true, which scales kd and ks
  // by 1 / max_channel(kd + ks) (docs/robustness.md, "kd + ks > 1"). Malformed values (not one
  // number or an RGB triple) are left for from_params to report.
  static void renormalize(Params& p) {
    for (const char* key : {"kd", "ks"})
      if (p.has(key) && p.values().at(key).size() != 1 && p.values().at(key).size() != 3) return;
    Color d = p.color(param_spec(kParams, "kd")), s = p.color(param_spec(kParams, "ks"));
    const double m = max_component(d + s);
    if (!(m > 1.0)) return;
    d *= float(1.0 / m), s *= float(1.0 / m);
    // Rounding may leave the sum a hair above 1; pull ks down to the last ulp (sum <= 1 exactly).
    for (int c = 0; c < 3; ++c)
      while (d[c] + s[c] > 1.f) s[c] = std::nextafter(s[c], 0.f);
    p.set("kd", rgb(d));
    p.set("ks", rgb(s));
  }
  // The MTL mapping (docs/scene-format.md, "OBJ and MTL"): Kd -> kd, Ks -> ks, Ns -> shininess.
  static Params from_mtl(const MtlValues& m) {
    return make_params({{"kd", rgb(m.Kd)}, {"ks", rgb(m.Ks)}, {"shininess", {m.Ns}}});
  }
  LocalCoefficients local() const { return {kd, ks, n, Self::kBlinn}; }

  BsdfFlags flags() const {
    return BsdfFlags((is_black(kd) ? 0u : unsigned(kDiffuse)) | (is_black(ks) ? 0u : unsigned(kGlossy)) |
                     (is_black(kd) && is_black(ks) ? 0u : unsigned(kReflection)));
  }
  // The masked terms of f (kDiffuse: kd/pi, kGlossy: the ks term) and the density of the mixture
  // (1 - p) p_diffuse + p p_lobe, p the glossy probability under the mask; the lobe's geometry
  // (reflection vector, half vector) is computed once, and only when its term is asked for.
  BsdfEval eval_pdf(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const {
    if (wo.z <= 0.f || wi.z <= 0.f) return {};
    const float ps = spec_probability(ctx);
    const bool diffuse = ctx.reflects(kDiffuse), glossy = ctx.reflects(kGlossy);
    const BsdfEval l = glossy ? self().lobe_eval_pdf(wo, wi) : BsdfEval{};
    BsdfEval r;
    if (diffuse) r.f += kd * kInvPi;
    if (glossy) r.f += ks * l.f.x;
    const float pd = diffuse ? (1.f - ps) * warp::cosine_hemisphere_pdf(wi.z) : 0.f;
    r.pdf = pd + (ps > 0.f ? ps * l.pdf : 0.f);
    return r;
  }
  Color eval(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const { return eval_pdf(wo, wi, ctx).f; }
  float pdf(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const { return eval_pdf(wo, wi, ctx).pdf; }
  // One lobe chosen by u_lobe, then a direction from it; weight f cos / pdf of the (masked) mixture.
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u, const BsdfContext& ctx = {}) const {
    BsdfSample s;
    const float ps = spec_probability(ctx);
    if (wo.z <= 0.f || (ps == 0.f && (is_black(kd) || !ctx.reflects(kDiffuse)))) return s;
    if (u_lobe < ps) {
      s.wi = self().sample_lobe(wo, u);
      s.lobe = kGlossy;
    } else {
      s.wi = warp::cosine_hemisphere(u);
      s.lobe = kDiffuse;
    }
    if (s.wi.z <= 0.f) return BsdfSample{};  // below the horizon: rejected (weight 0)
    const BsdfEval e = eval_pdf(wo, s.wi, ctx);
    s.pdf = e.pdf;
    if (!(s.pdf > 0.f)) return BsdfSample{};
    s.weight = e.f * (s.wi.z / s.pdf);
    return s;
  }

  // The parameter grid the statistical tests sweep (docs/brdf-tests.md; the tester adds theta_o from
  // 0 to 89.9 degrees): shininess 1 to 1e4, and 1e6 for stability; kd/ks splits with kd + ks = 1
  // (pure specular, even, mostly diffuse) and a coloured split with kd + ks < 1.
  static std::vector<Params> test_grid() {
    std::vector<Params> g;
    for (double e : {1.0, 10.0, 100.0, 1000.0, 10000.0}) {
      for (auto [d, s] : {std::pair{0.0, 1.0}, std::pair{0.5, 0.5}, std::pair{0.8, 0.2}})
        g.push_back(make_params({{"kd", {d}}, {"ks", {s}}, {"shininess", {e}}}));
      g.push_back(make_params({{"kd", {0.6, 0.3, 0.1}}, {"ks", {0.3, 0.5, 0.2}}, {"shininess", {e}}}));
    }
    for (auto [d, s] : {std::pair{0.0, 1.0}, std::pair{0.5, 0.5}})  // stability at extreme exponents
      g.push_back(make_params({{"kd", {d}}, {"ks", {s}}, {"shininess", {1e6}}}));
    return g;
  }
  // Tester hook (bsdf/testing.hpp): at normal incidence both lobes lie wholly above the horizon and
  // their normalizations make the albedo exactly kd + ks [Lafortune & Willems 1994; Giesen 2009].
  std::optional<Color> reference_albedo(const Vec3& wo) const {
    if (wo.x == 0.f && wo.y == 0.f && wo.z == 1.f) return kd + ks;
    return std::nullopt;
  }

 private:
  const Self& self() const { return static_cast<const Self&>(*this); }
  // The glossy lobe's probability under the mask: p_spec with both lobes, 1 or 0 with one.
  float spec_probability(const BsdfContext& ctx) const {
    if (!ctx.reflects(kGlossy)) return 0.f;
    return ctx.reflects(kDiffuse) ? p_spec : (is_black(ks) ? 0.f : 1.f);
  }
};

}  // namespace rendeq
