#pragma once
// Perfect mirror: f = R delta(wi - reflect(wo)) / cos(theta_i) [pbrt-v4, sec. 9.3]. A Dirac delta:
// eval and pdf of any given pair are 0; sample() returns the reflection with weight R.
#include <array>
#include "rendeq/bsdf/common.hpp"

namespace rendeq {

struct Mirror {
  static constexpr std::string_view kName = "mirror";
  static constexpr bool kOneLobe = true;  // sample() ignores u_lobe (bsdf/common.hpp, reads_lobe_number)
  static constexpr std::array<ParamSpec, 1> kParams{{
      {"reflectance", ParamKind::kColor, 1.f, "mirror reflectance in [0,1] per channel"}}};
  // Exponent a mirror becomes in the classic local model (docs/local-models.md).
  static constexpr float kLocalShininess = kDeltaLocalShininess;

  Color reflectance{param_spec(kParams, "reflectance").default_value};

  static Mirror from_params(const Params& p) {
    Mirror m{p.color(param_spec(kParams, "reflectance"))};
    if (max_component(m.reflectance) > 1.f) throw ParamError("mirror: reflectance > 1 creates energy");
    return m;
  }
  Params params() const { return make_params({{"reflectance", rgb(reflectance)}}); }
  // The MTL mapping (docs/scene-format.md, "OBJ and MTL"): Ks -> reflectance.
  static Params from_mtl(const MtlValues& m) { return make_params({{"reflectance", rgb(m.Ks)}}); }
  // Chosen by illum 3 or 5 (ray-traced reflection) [Wavefront MTL specification, "illum"].
  static MtlClaim mtl_claim(const MtlValues& m) {
    return m.illum == 3 || m.illum == 5 ? MtlClaim::kReflection : MtlClaim::kNone;
  }
  // The parameter grid of the statistical tests (docs/brdf-tests.md).
  static std::vector<Params> test_grid() {
    return {make_params({{"reflectance", {1.0}}}), make_params({{"reflectance", {0.9, 0.5, 0.1}}})};
  }

  BsdfFlags flags() const { return is_black(reflectance) ? kNone : kSpecular | kReflection; }
  Color eval(const Vec3&, const Vec3&, const BsdfContext& = {}) const { return Color(0.f); }
  float pdf(const Vec3&, const Vec3&, const BsdfContext& = {}) const { return 0.f; }
  BsdfEval eval_pdf(const Vec3&, const Vec3&, const BsdfContext& = {}) const { return {}; }
  BsdfSample sample(const Vec3& wo, float /*u_lobe*/, Vec2 /*u*/, const BsdfContext& ctx = {}) const {
    BsdfSample s;
    if (wo.z <= 0.f || !ctx.reflects(kSpecular)) return s;
    s.wi = Vec3(-wo.x, -wo.y, wo.z);
    s.weight = reflectance;
    s.pdf = 1.f;
    s.lobe = kSpecular;
    return s;
  }
  LocalCoefficients local() const { return {Color(0.f), reflectance, kLocalShininess, false}; }
  // Tester hook (bsdf/testing.hpp): the sample weight, i.e. the albedo, is the reflectance.
  std::optional<Color> reference_albedo(const Vec3&) const { return reflectance; }
};

}  // namespace rendeq
