#pragma once
// Lambertian (ideal diffuse) BRDF: f = albedo / pi [Lambert 1760; pbrt-v4, sec. 9.2].
#include <array>
#include "rendeq/bsdf/common.hpp"
#include "rendeq/math/warp.hpp"

namespace rendeq {

struct Lambert {
  static constexpr std::string_view kName = "lambert";
  static constexpr bool kOneLobe = true;  // sample() ignores u_lobe (bsdf/common.hpp, reads_lobe_number)
  static constexpr std::array<ParamSpec, 1> kParams{{
      {"albedo", ParamKind::kColor, 0.5f, "diffuse reflectance in [0,1] per channel"}}};

  Color albedo{param_spec(kParams, "albedo").default_value};

  static Lambert from_params(const Params& p) {
    Lambert l{p.color(param_spec(kParams, "albedo"))};
    if (max_component(l.albedo) > 1.f) throw ParamError("lambert: albedo > 1 creates energy");
    return l;
  }
  Params params() const { return make_params({{"albedo", rgb(albedo)}}); }
  // The MTL mapping (docs/scene-format.md, "OBJ and MTL"): Kd -> albedo.
  static Params from_mtl(const MtlValues& m) { return make_params({{"albedo", rgb(m.Kd)}}); }
  // Chosen by a material without specular colour (Ks = 0).
  static MtlClaim mtl_claim(const MtlValues& m) {
    return m.Ks.x == 0.f && m.Ks.y == 0.f && m.Ks.z == 0.f ? MtlClaim::kNoSpecular : MtlClaim::kNone;
  }
  // The parameter grid of the statistical tests (docs/brdf-tests.md).
  static std::vector<Params> test_grid() {
    return {make_params({{"albedo", {0.5}}}), make_params({{"albedo", {1.0}}}),
            make_params({{"albedo", {0.9, 0.5, 0.1}}})};
  }

  BsdfFlags flags() const { return is_black(albedo) ? kNone : kDiffuse | kReflection; }
  Color eval(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const {
    return (wo.z > 0.f && wi.z > 0.f && ctx.reflects(kDiffuse)) ? albedo * kInvPi : Color(0.f);
  }
  float pdf(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const {
    return wo.z > 0.f && ctx.reflects(kDiffuse) ? warp::cosine_hemisphere_pdf(wi.z) : 0.f;
  }
  BsdfEval eval_pdf(const Vec3& wo, const Vec3& wi, const BsdfContext& ctx = {}) const {
    return {eval(wo, wi, ctx), pdf(wo, wi, ctx)};
  }
  BsdfSample sample(const Vec3& wo, float /*u_lobe*/, Vec2 u, const BsdfContext& ctx = {}) const {
    BsdfSample s;
    if (wo.z <= 0.f || !ctx.reflects(kDiffuse)) return s;
    s.wi = warp::cosine_hemisphere(u);
    s.pdf = warp::cosine_hemisphere_pdf(s.wi.z);
    if (!(s.pdf > 0.f)) return BsdfSample{};
    s.weight = albedo;  // (albedo/pi) cos / (cos/pi)
    s.lobe = kDiffuse;
    return s;
  }
  LocalCoefficients local() const { return {albedo, Color(0.f), 1.f, false}; }
  // Tester hook (bsdf/testing.hpp): the directional albedo is the albedo for every wo.
  std::optional<Color> reference_albedo(const Vec3&) const { return albedo; }
};

}  // namespace rendeq
