#pragma once
// Modified Phong BRDF, energy conserving and reciprocal [Lafortune & Willems 1994, "Using the
// modified Phong reflectance model for physically based rendering", KU Leuven CW197]:
//   f = kd/pi + ks (n+2)/(2pi) max(0, cos alpha)^n,  cos alpha = r.wi,  r = mirror of wo.
// kd + ks <= 1 per channel is sufficient for energy conservation (same report, sec. 3). Everything
// but the lobe is the kd/ks mixture's (bsdf/kd_ks.hpp).
#include "rendeq/bsdf/kd_ks.hpp"
#include "rendeq/math/frame.hpp"

namespace rendeq {

struct Phong : KdKsMixture<Phong> {
  static constexpr std::string_view kName = "phong";
  static constexpr bool kBlinn = false;  // its local model is Phong's (reflection vector)
  // An MTL material that nothing else claims (illum 2, Kd and Ks) [Wavefront MTL specification, "illum"].
  static MtlClaim mtl_claim(const MtlValues&) { return MtlClaim::kAny; }

  // (n+2)/(2pi) [Lafortune & Willems 1994, sec. 3]; also the local model's normalized specular.
  static double normalization(double e) { return (e + 2.0) * (0.5 / M_PI); }
  // 1 - cos(alpha) with cos alpha = 2 cos_o cos_i - wo.wi, the symmetric form (reciprocal to the
  // last bit); |wi - r|^2/2 when that is more precise (near the lobe axis, where cancellation hurts).
  static double one_minus_cos_alpha(const Vec3& wo, const Vec3& wi) {
    Vec3 r(-wo.x, -wo.y, wo.z);
    double c = 2.0 * double(wo.z) * double(wi.z) - (double(wo.x) * wi.x + double(wo.y) * wi.y + double(wo.z) * wi.z);
    double omc = 1.0 - c;
    if (omc < 1e-3) {
      // Symmetrise the distance form too: r(wo) - wi and r(wi) - wo have the same length.
      Vec3 ri(-wi.x, -wi.y, wi.z);
      omc = 0.5 * (warp::one_minus_dot(r, wi) + warp::one_minus_dot(ri, wo));
    }
    return omc;
  }
  // The specular lobe without ks, (n+2)/(2pi) cos^n alpha, and its sampling pdf (n+1)/(2pi) cos^n
  // alpha around the mirror direction [Lafortune & Willems 1994, sec. 3 and 4].
  BsdfEval lobe_eval_pdf(const Vec3& wo, const Vec3& wi) const {
    const double omc = one_minus_cos_alpha(wo, wi);
    return {Color(norm * warp::pow_cos_from_one_minus(omc, n)), warp::power_cosine_pdf(omc, n)};
  }
  Vec3 sample_lobe(const Vec3& wo, Vec2 u) const {
    return Frame::from_z(Vec3(-wo.x, -wo.y, wo.z)).to_world(warp::power_cosine(u, n));
  }
  // Tester hook (bsdf/testing.hpp): histogram around the mirror direction.
  Vec3 lobe_axis(const Vec3& wo) const { return Vec3(-wo.x, -wo.y, wo.z); }
};

}  // namespace rendeq
