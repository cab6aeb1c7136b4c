#pragma once
// Normalized Blinn-Phong BRDF: f = kd/pi + ks c(n) max(0, n.h)^n, h = (wo+wi)/|wo+wi| [Blinn 1977],
// with c(n) = (n+2)(n+4) / (8pi (2^(-n/2) + n)), the factor that makes the specular albedo exactly 1
// at normal incidence [Giesen 2009, "Derivation of Phong and Blinn-Phong BRDF normalization
// factors"]. (The popular (n+8)/(8pi) overshoots by up to 7.5% and would create energy.)
// Sampling: half vector with pdf (n+1)/(2pi) cos^n(theta_h), then p(wi) = p_h / (4 |wo.h|)
// [Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces", eq. 14].
#include <array>
#include "rendeq/bsdf/common.hpp"
#include "rendeq/math/warp.hpp"

namespace rendeq {

struct BlinnPhong {
  static constexpr std::string_view kName = "blinn_phong";
  static constexpr std::array<ParamSpec, 3> kParams{{
      {"kd", ParamKind::kColor, 0.5f, "diffuse reflectance"},
      {"ks", ParamKind::kColor, 0.5f, "specular reflectance (kd+ks <= 1)"},
      {"shininess", ParamKind::kScalar, 10.f, "Blinn-Phong exponent n >= 0"}}};

  Color kd{0.5f}, ks{0.5f};
  float n = 10.f;
  float p_spec = 0.5f;
  float norm = 0.f;  // Giesen's c(n)

  static double giesen_norm(double n) {
    return (n + 2.0) * (n + 4.0) / (8.0 * M_PI * (std::exp2(-n / 2.0) + n));
  }
  static BlinnPhong from_params(const Params& p);
  static std::vector<Params> test_grid();
  Params params() const;

  BsdfFlags flags() const {
    return BsdfFlags((is_black(kd) ? 0u : unsigned(kDiffuse)) | (is_black(ks) ? 0u : unsigned(kGlossy)));
  }
  // Unit half vector and 1 - cos(theta_h), or false when wo + wi vanishes.
  static bool half(const Vec3& wo, const Vec3& wi, Vec3& h, double& omc) {
    DVec3 hd = DVec3(wo) + DVec3(wi);
    double len = glm::length(hd);
    if (!(len > 1e-12)) return false;
    hd /= len;
    h = Vec3(hd);
    omc = 0.5 * (hd.x * hd.x + hd.y * hd.y + (hd.z - 1.0) * (hd.z - 1.0));
    return true;
  }
  // The specular lobe without ks: c(n) cos^n theta_h.
  float lobe(const Vec3& wo, const Vec3& wi) const {
    Vec3 h;
    double omc;
    return half(wo, wi, h, omc) ? norm * warp::pow_cos_from_one_minus(omc, n) : 0.f;
  }
  Color eval(const Vec3& wo, const Vec3& wi) const { return eval_lobes(wo, wi, kDiffuse | kGlossy); }
  // The terms of eval in `lobes` (kDiffuse: kd/pi, kGlossy: the ks term), for the path continuation.
  Color eval_lobes(const Vec3& wo, const Vec3& wi, unsigned lobes) const {
    if (wo.z <= 0.f || wi.z <= 0.f) return Color(0.f);
    return kd_ks_terms(kd, ks, lobes, [&] { return lobe(wo, wi); });
  }
  float pdf(const Vec3& wo, const Vec3& wi) const {
    if (wo.z <= 0.f || wi.z <= 0.f) return 0.f;
    float pd = (1.f - p_spec) * warp::cosine_hemisphere_pdf(wi.z);
    float ps = 0.f;
    Vec3 h;
    double omc;
    if (p_spec > 0.f && half(wo, wi, h, omc)) {
      float d = glm::dot(wo, h);
      if (d > 0.f) ps = p_spec * warp::power_cosine_pdf(omc, n) / (4.f * d);
    }
    return pd + ps;
  }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u) const {
    BsdfSample s;
    if (wo.z <= 0.f || (p_spec == 0.f && is_black(kd))) return s;
    if (u_lobe < p_spec) {
      Vec3 h = warp::power_cosine(u, n);
      s.wi = reflect(wo, h);
      s.lobe = kGlossy;
    } else {
      s.wi = warp::cosine_hemisphere(u);
      s.lobe = kDiffuse;
    }
    if (s.wi.z <= 0.f) return BsdfSample{};
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.f)) return BsdfSample{};
    s.weight = eval(wo, s.wi) * (s.wi.z / s.pdf);
    return s;
  }
  LocalCoefficients local() const { return {kd, ks, n, true}; }
  // Tester hooks (bsdf/testing.hpp): histogram the half vector around the normal; at normal incidence
  // Giesen's factor makes the albedo exactly kd + ks [Giesen 2009].
  static constexpr bool kHalfVectorLobe = true;
  std::optional<Color> reference_albedo(const Vec3& wo) const {
    if (wo.x == 0.f && wo.y == 0.f && wo.z == 1.f) return kd + ks;
    return std::nullopt;
  }
};

}  // namespace rendeq
