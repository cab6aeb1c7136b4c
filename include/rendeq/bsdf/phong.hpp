#pragma once
// Modified Phong BRDF, energy conserving and reciprocal [Lafortune & Willems 1994, "Using the
// modified Phong reflectance model for physically based rendering", KU Leuven CW197]:
//   f = kd/pi + ks (n+2)/(2pi) max(0, cos alpha)^n,  cos alpha = r.wi,  r = mirror of wo.
// kd + ks <= 1 per channel is sufficient for energy conservation (same report, sec. 3).
#include <array>
#include "rendeq/bsdf/common.hpp"
#include "rendeq/math/frame.hpp"
#include "rendeq/math/warp.hpp"

namespace rendeq {

struct Phong {
  static constexpr std::string_view kName = "phong";
  static constexpr std::array<ParamSpec, 3> kParams{{
      {"kd", ParamKind::kColor, 0.5f, "diffuse reflectance"},
      {"ks", ParamKind::kColor, 0.5f, "specular reflectance (kd+ks <= 1)"},
      {"shininess", ParamKind::kScalar, 10.f, "Phong exponent n >= 0"}}};

  Color kd{0.5f}, ks{0.5f};
  float n = 10.f;
  float p_spec = 0.5f;  // probability of sampling the specular lobe (by luminance weight)

  static Phong from_params(const Params& p);
  static std::vector<Params> test_grid();
  Params params() const;

  BsdfFlags flags() const {
    return BsdfFlags((is_black(kd) ? 0u : unsigned(kDiffuse)) | (is_black(ks) ? 0u : unsigned(kGlossy)));
  }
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
  // The specular lobe without ks: (n+2)/(2pi) cos^n alpha.
  float lobe(const Vec3& wo, const Vec3& wi) const {
    return float((double(n) + 2.0) * (0.5 / M_PI)) * warp::pow_cos_from_one_minus(one_minus_cos_alpha(wo, wi), n);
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
    float ps = p_spec > 0.f ? p_spec * warp::power_cosine_pdf(one_minus_cos_alpha(wo, wi), n) : 0.f;
    return pd + ps;
  }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u) const {
    BsdfSample s;
    if (wo.z <= 0.f || (p_spec == 0.f && is_black(kd))) return s;
    if (u_lobe < p_spec) {
      Vec3 r(-wo.x, -wo.y, wo.z);
      s.wi = Frame::from_z(r).to_world(warp::power_cosine(u, n));
      s.lobe = kGlossy;
    } else {
      s.wi = warp::cosine_hemisphere(u);
      s.lobe = kDiffuse;
    }
    if (s.wi.z <= 0.f) return BsdfSample{};  // below the horizon: rejected (weight 0)
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.f)) return BsdfSample{};
    s.weight = eval(wo, s.wi) * (s.wi.z / s.pdf);
    return s;
  }
  LocalCoefficients local() const { return {kd, ks, n, false}; }
  // Tester hooks (bsdf/testing.hpp): histogram around the mirror direction; at normal incidence the
  // lobe lies wholly above the horizon and the albedo is exactly kd + ks [Lafortune & Willems 1994, sec. 3].
  Vec3 lobe_axis(const Vec3& wo) const { return Vec3(-wo.x, -wo.y, wo.z); }
  std::optional<Color> reference_albedo(const Vec3& wo) const {
    if (wo.x == 0.f && wo.y == 0.f && wo.z == 1.f) return kd + ks;
    return std::nullopt;
  }
};

}  // namespace rendeq
