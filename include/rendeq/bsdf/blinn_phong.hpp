#pragma once
// Normalized Blinn-Phong BRDF: f = kd/pi + ks c(n) max(0, n.h)^n, h = (wo+wi)/|wo+wi| [Blinn 1977],
// with c(n) = (n+2)(n+4) / (8pi (2^(-n/2) + n)), the factor that makes the specular albedo exactly 1
// at normal incidence [Giesen 2009, "Derivation of Phong and Blinn-Phong BRDF normalization
// factors"]. (The popular (n+8)/(8pi) overshoots by up to 7.5% and would create energy.)
// Sampling: half vector with pdf (n+1)/(2pi) cos^n(theta_h), then p(wi) = p_h / (4 |wo.h|)
// [Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces", eq. 14].
// Everything but the lobe is the kd/ks mixture's (bsdf/kd_ks.hpp).
#include "rendeq/bsdf/kd_ks.hpp"

namespace rendeq {

struct BlinnPhong : KdKsMixture<BlinnPhong> {
  static constexpr std::string_view kName = "blinn_phong";
  static constexpr bool kBlinn = true;  // its local model is Blinn-Phong's (half vector)

  // Giesen's c(n); also the local model's normalized specular.
  static double normalization(double e) { return (e + 2.0) * (e + 4.0) / (8.0 * M_PI * (std::exp2(-e / 2.0) + e)); }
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
  // The specular lobe without ks, c(n) cos^n theta_h, and its sampling pdf p_h / (4 wo.h).
  BsdfEval lobe_eval_pdf(const Vec3& wo, const Vec3& wi) const {
    Vec3 h;
    double omc;
    if (!half(wo, wi, h, omc)) return {};
    const float d = glm::dot(wo, h);
    return {Color(norm * warp::pow_cos_from_one_minus(omc, n)), d > 0.f ? warp::power_cosine_pdf(omc, n) / (4.f * d) : 0.f};
  }
  Vec3 sample_lobe(const Vec3& wo, Vec2 u) const { return reflect(wo, warp::power_cosine(u, n)); }
  // Tester hook (bsdf/testing.hpp): histogram the half vector around the normal.
  static constexpr bool kHalfVectorLobe = true;
};

}  // namespace rendeq
