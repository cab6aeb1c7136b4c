// Power of the BRDF tester: deliberately broken BRDFs, one per kind of bug, each defined here as a
// local type with the BRDF interface, must be flagged by the check meant to catch it.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include "rendeq/bsdf/testing.hpp"
#include "bsdf_test_support.hpp"
#include "rendeq/math/frame.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::bsdftest;

namespace {

Params glossy(double kd, double ks, double n) {
  Params p;
  p.set("kd", {kd});
  p.set("ks", {ks});
  p.set("shininess", {n});
  return p;
}

// Phong's specular lobe sampled with exponent n_sample, weight and pdf still from pdf(): a sampler
// whose exponent differs from its pdf's.
template <int kNumerator, int kDenominator, int kOffset>
struct PhongSamplerExponent : Phong {
  static constexpr std::string_view kName = "phong_sampler_exponent";
  static PhongSamplerExponent from_params(const Params& p) {
    PhongSamplerExponent x;
    static_cast<Phong&>(x) = Phong::from_params(p);
    return x;
  }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u) const {
    BsdfSample s;
    if (wo.z <= 0.f) return s;
    if (u_lobe < p_spec) {
      float ns = n * kNumerator / kDenominator + kOffset;
      s.wi = Frame::from_z(Vec3(-wo.x, -wo.y, wo.z)).to_world(warp::power_cosine(u, ns));
    } else {
      s.wi = warp::cosine_hemisphere(u);
    }
    if (s.wi.z <= 0.f) return BsdfSample{};
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.f)) return BsdfSample{};
    s.weight = eval(wo, s.wi) * (s.wi.z / s.pdf);
    s.lobe = kGlossy;
    return s;
  }
};
using PhongSamplerOffByOne = PhongSamplerExponent<1, 1, 1>;     // cos = u^(1/(n+2)): the classic slip
using PhongSampler10Percent = PhongSamplerExponent<11, 10, 0>;  // 1.1 n: shows sharp lobes are resolved

// Phong's pdf without the (n+1) of the lobe's normalization (weight computed from that pdf).
struct PhongPdfMissingNorm : Phong {
  static constexpr std::string_view kName = "phong_pdf_missing_norm";
  static PhongPdfMissingNorm from_params(const Params& p) {
    PhongPdfMissingNorm x;
    static_cast<Phong&>(x) = Phong::from_params(p);
    return x;
  }
  float pdf(const Vec3& wo, const Vec3& wi) const {
    if (wo.z <= 0.f || wi.z <= 0.f) return 0.f;
    float lobe = float(0.5 / M_PI) * warp::pow_cos_from_one_minus(one_minus_cos_alpha(wo, wi), n);
    return (1.f - p_spec) * warp::cosine_hemisphere_pdf(wi.z) + p_spec * lobe;
  }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u) const {
    BsdfSample s = Phong::sample(wo, u_lobe, u);
    if (!s) return s;
    s.pdf = pdf(wo, s.wi);
    s.weight = eval(wo, s.wi) * (s.wi.z / s.pdf);
    return s;
  }
};

// Blinn-Phong's pdf without the Jacobian 1/(4 wo.h) of the half-vector map [Walter et al. 2007, eq. 14].
struct BlinnPhongMissingJacobian : BlinnPhong {
  static constexpr std::string_view kName = "blinn_phong_missing_jacobian";
  static BlinnPhongMissingJacobian from_params(const Params& p) {
    BlinnPhongMissingJacobian x;
    static_cast<BlinnPhong&>(x) = BlinnPhong::from_params(p);
    return x;
  }
  float pdf(const Vec3& wo, const Vec3& wi) const {
    if (wo.z <= 0.f || wi.z <= 0.f) return 0.f;
    Vec3 h;
    double omc;
    float ps = half(wo, wi, h, omc) ? warp::power_cosine_pdf(omc, n) : 0.f;
    return (1.f - p_spec) * warp::cosine_hemisphere_pdf(wi.z) + p_spec * ps;
  }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u) const {
    BsdfSample s = BlinnPhong::sample(wo, u_lobe, u);
    if (!s) return s;
    s.pdf = pdf(wo, s.wi);
    s.weight = eval(wo, s.wi) * (s.wi.z / s.pdf);
    return s;
  }
};

// GGX whose pdf is that of the half vector, without the Jacobian 1/(4 |wo.h|) of the reflection map
// [Walter et al. 2007, eq. 14; issue 14's broken variant] (weight computed from that pdf).
struct GgxMissingJacobian : Ggx {
  static constexpr std::string_view kName = "ggx_missing_jacobian";
  static GgxMissingJacobian from_params(const Params& p) { return {Ggx::from_params(p)}; }
  float pdf(const Vec3& wo, const Vec3& wi) const {
    const Vec3 h = glm::normalize(wo + wi);
    return Ggx::pdf(wo, wi) * 4.f * std::abs(glm::dot(wo, h));
  }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u) const {
    BsdfSample s = Ggx::sample(wo, u_lobe, u);
    if (!s) return s;
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.f)) return BsdfSample{};
    s.weight = eval(wo, s.wi) * (s.wi.z / s.pdf);
    return s;
  }
};

// Phong with cos(alpha) = normalize(r).wi in float, r the mirror of wo: the defensive normalization
// rounds differently for wo and wi, so this is not reciprocal at high exponents (the symmetric form
// 2 (n.wo)(n.wi) - wo.wi is).
struct PhongAsymmetric : Phong {
  static constexpr std::string_view kName = "phong_asymmetric";
  static PhongAsymmetric from_params(const Params& p) {
    PhongAsymmetric x;
    static_cast<Phong&>(x) = Phong::from_params(p);
    return x;
  }
  Color eval(const Vec3& wo, const Vec3& wi) const {
    if (wo.z <= 0.f || wi.z <= 0.f) return Color(0.f);
    float c = glm::dot(glm::normalize(reflect(wo, Vec3(0.f, 0.f, 1.f))), wi);
    float lobe = c > 0.f ? (n + 2.f) * kInv2Pi * std::pow(c, n) : 0.f;
    return kd * kInvPi + ks * lobe;
  }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u) const {
    BsdfSample s = Phong::sample(wo, u_lobe, u);
    if (s) s.weight = eval(wo, s.wi) * (s.wi.z / s.pdf);
    return s;
  }
};

// Phong with the cosine folded into eval (f cos instead of f): not reciprocal at any exponent.
struct PhongCosineInEval : Phong {
  static constexpr std::string_view kName = "phong_cosine_in_eval";
  static PhongCosineInEval from_params(const Params& p) {
    PhongCosineInEval x;
    static_cast<Phong&>(x) = Phong::from_params(p);
    return x;
  }
  Color eval(const Vec3& wo, const Vec3& wi) const { return Phong::eval(wo, wi) * wi.z; }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u) const {
    BsdfSample s = Phong::sample(wo, u_lobe, u);
    if (s) s.weight = eval(wo, s.wi) * (s.wi.z / s.pdf);
    return s;
  }
};

// Blinn-Phong with the popular (n+8)/(8 pi) factor [Akenine-Moller et al., Real-Time Rendering]
// instead of Giesen's: albedo 1.024 at n=1, 1.075 at n=10 at normal incidence, so it creates energy.
struct BlinnPhongRtrFactor : BlinnPhong {
  static constexpr std::string_view kName = "blinn_phong_rtr_factor";
  static BlinnPhongRtrFactor from_params(const Params& p) {
    BlinnPhongRtrFactor x;
    static_cast<BlinnPhong&>(x) = BlinnPhong::from_params(p);
    x.norm = float((x.n + 8.0) / (8.0 * M_PI));
    return x;
  }
  // Without Giesen's exact reference, so that the bound albedo <= 1 alone must catch it.
  std::optional<Color> reference_albedo(const Vec3&) const { return std::nullopt; }
};

// A sampler that returns f/pdf without the cosine: weight inconsistent with eval cos / pdf.
struct LambertWeightWithoutCosine : Lambert {
  static constexpr std::string_view kName = "lambert_weight_without_cosine";
  static LambertWeightWithoutCosine from_params(const Params& p) { return {Lambert::from_params(p)}; }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u) const {
    BsdfSample s = Lambert::sample(wo, u_lobe, u);
    if (s) s.weight = eval(wo, s.wi) / s.pdf;
    return s;
  }
};

// A mixture sampler that reports the pdf of the chosen lobe only, not of the mixture.
struct PhongLobePdfOnly : Phong {
  static constexpr std::string_view kName = "phong_lobe_pdf_only";
  static PhongLobePdfOnly from_params(const Params& p) {
    PhongLobePdfOnly x;
    static_cast<Phong&>(x) = Phong::from_params(p);
    return x;
  }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u) const {
    BsdfSample s = Phong::sample(wo, u_lobe, u);
    if (!s) return s;
    s.pdf = s.lobe == kGlossy ? warp::power_cosine_pdf(one_minus_cos_alpha(wo, s.wi), n)
                              : warp::cosine_hemisphere_pdf(s.wi.z);
    s.weight = eval(wo, s.wi) * (s.wi.z / s.pdf);
    return s;
  }
};

// Lambert whose sampler sends some directions below the surface, where pdf() is 0.
struct LambertLeaksBelow : Lambert {
  static constexpr std::string_view kName = "lambert_leaks_below";
  static LambertLeaksBelow from_params(const Params& p) { return {Lambert::from_params(p)}; }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u) const {
    BsdfSample s = Lambert::sample(wo, u_lobe, u);
    if (s && u_lobe < 0.01f) s.wi.z = -s.wi.z;
    return s;
  }
};

// Phong whose sampler and pdf cover only the specular lobe although kd > 0: the diffuse part of f
// can never be sampled, so the albedo a renderer sees is too small.
struct PhongSpecularOnlySampler : Phong {
  static constexpr std::string_view kName = "phong_specular_only_sampler";
  static PhongSpecularOnlySampler from_params(const Params& p) {
    PhongSpecularOnlySampler x;
    static_cast<Phong&>(x) = Phong::from_params(p);
    x.p_spec = 1.f;
    return x;
  }
};

// Mirrors with a wrong direction, a non-zero eval, or a weight above the reflectance.
struct MirrorRetro : Mirror {
  static constexpr std::string_view kName = "mirror_retro";
  static MirrorRetro from_params(const Params& p) { return {Mirror::from_params(p)}; }
  BsdfSample sample(const Vec3& wo, float ul, Vec2 u) const {
    BsdfSample s = Mirror::sample(wo, ul, u);
    s.wi = wo;
    return s;
  }
};
struct MirrorEvalNonZero : Mirror {
  static constexpr std::string_view kName = "mirror_eval_nonzero";
  static MirrorEvalNonZero from_params(const Params& p) { return {Mirror::from_params(p)}; }
  Color eval(const Vec3&, const Vec3& wi) const { return wi.z > 0.999f ? reflectance : Color(0.f); }
};
struct MirrorTooBright : Mirror {
  static constexpr std::string_view kName = "mirror_too_bright";
  static MirrorTooBright from_params(const Params& p) { return {Mirror::from_params(p)}; }
  BsdfSample sample(const Vec3& wo, float ul, Vec2 u) const {
    BsdfSample s = Mirror::sample(wo, ul, u);
    s.weight *= 1.1f;
    return s;
  }
  std::optional<Color> reference_albedo(const Vec3&) const { return std::nullopt; }
};

Params ggx(double roughness) {
  Params p;
  p.set("roughness", {roughness});
  p.set("reflectance", {1.0});
  return p;
}

TestOptions options(std::vector<double> thetas = {0.0, 60.0, 89.9}) {
  TestOptions o;  // family size: the whole suite's T, as for the built-in BRDFs
  o.thetas_deg = std::move(thetas);
  return o;
}

}  // namespace

TEST_CASE("a sampler whose exponent differs from its pdf's fails the chi-square test", "[bsdf][power]") {
  auto res = run_bsdf_tests<PhongSamplerOffByOne>({glossy(0, 1, 1), glossy(0, 1, 10), glossy(0.5, 0.5, 1)}, options());
  INFO(rows(res));
  for (const auto& r : res) CHECK(flagged(r, "chi2"));
  // A 10% wrong exponent in a pure lobe of n = 1e3 or 1e4 (mixed with a diffuse lobe of weight 0.8 it
  // is below the power of 1e5 samples at the corrected level, see docs/brdf-tests.md).
  auto sharp = run_bsdf_tests<PhongSampler10Percent>({glossy(0, 1, 1e3), glossy(0, 1, 1e4)}, options());
  INFO(rows(sharp));
  for (const auto& r : sharp) CHECK(flagged(r, "chi2"));
  // The sampler's own weights stay consistent with eval and pdf: only the distribution is wrong.
  for (const auto& r : res) CHECK(!flagged(r, "consistency"));
}

TEST_CASE("a failed chi-square test writes the histogram PNG", "[bsdf][power]") {
  auto dir = rendeq::test::test_temp_path("rendeq-brdf-test-png");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  TestOptions o = options({0.0});
  o.png_dir = dir.string();
  auto res = run_bsdf_tests<PhongSamplerOffByOne>({glossy(0, 1, 10)}, o);
  REQUIRE(flagged(res.at(0), "chi2"));
  REQUIRE(!res[0].png.empty());
  CHECK(std::filesystem::file_size(res[0].png) > 100);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a pdf missing a normalization factor fails the mass and chi-square tests", "[bsdf][power]") {
  auto res = run_bsdf_tests<PhongPdfMissingNorm>({glossy(0, 1, 10), glossy(0.5, 0.5, 100), glossy(0.8, 0.2, 1e4)}, options());
  INFO(rows(res));
  for (const auto& r : res) {
    CHECK(flagged(r, "mass"));
    CHECK(flagged(r, "chi2"));
  }
  auto jac = run_bsdf_tests<BlinnPhongMissingJacobian>({glossy(0, 1, 10), glossy(0.5, 0.5, 1000)}, options());
  INFO(rows(jac));
  for (const auto& r : jac) CHECK(flagged(r, "mass"));
  for (const auto& r : jac) CHECK(flagged(r, "chi2"));
}

TEST_CASE("GGX without the reflection Jacobian fails the mass and chi-square tests", "[bsdf][power]") {
  auto res = run_bsdf_tests<GgxMissingJacobian>({ggx(0.01), ggx(0.3), ggx(1.0)}, options());
  REQUIRE(res.size() == 9);  // 3 parameter sets x 3 angles (0, 60, 89.9 degrees)
  for (const auto& r : res) {
    INFO(r.params << " theta " << r.theta_deg);
    CHECK(flagged(r, "mass"));
    CHECK(flagged(r, "chi2"));
  }
}

TEST_CASE("a BRDF that is not reciprocal fails the reciprocity test", "[bsdf][power]") {
  auto res = run_bsdf_tests<PhongAsymmetric>({glossy(0, 1, 1e4), glossy(0.5, 0.5, 1e6)}, options());
  INFO(rows(res));
  for (const auto& r : res) CHECK(flagged(r, "reciprocity"));
  auto cos = run_bsdf_tests<PhongCosineInEval>({glossy(0, 1, 1), glossy(0.5, 0.5, 100)}, options());
  INFO(rows(cos));
  for (const auto& r : cos)
    if (r.theta_deg > 0.0) CHECK(flagged(r, "reciprocity"));
}

TEST_CASE("Blinn-Phong with (n+8)/(8 pi) creates energy and fails the energy test", "[bsdf][power]") {
  // The path-tracer issue's figures: albedo 1.024 at n=1, 1.075 at n=10 at normal incidence.
  auto res = run_bsdf_tests<BlinnPhongRtrFactor>({glossy(0, 1, 1), glossy(0, 1, 10)}, options({0.0}));
  INFO(rows(res));
  REQUIRE(res.size() == 2);
  CHECK(flagged(res[0], "energy"));
  CHECK(flagged(res[1], "energy"));
  CHECK(res[0].albedo.x == Approx(1.024).margin(5 * res[0].albedo_sigma.x + 0.001));
  CHECK(res[1].albedo.x == Approx(1.075).margin(5 * res[1].albedo_sigma.x + 0.001));
  CHECK(!flagged(res[0], "chi2"));  // sampling and pdf are right: only the energy is wrong
}

TEST_CASE("inconsistent sample() records fail the consistency test", "[bsdf][power]") {
  Params p;
  p.set("albedo", {0.5});
  for (const auto& r : run_bsdf_tests<LambertWeightWithoutCosine>({p}, options())) CHECK(flagged(r, "consistency"));
  for (const auto& r : run_bsdf_tests<PhongLobePdfOnly>({glossy(0.5, 0.5, 10)}, options()))
    CHECK(flagged(r, "consistency"));
}

TEST_CASE("a sample where the pdf is 0 fails at once", "[bsdf][power]") {
  Params p;
  p.set("albedo", {0.5});
  for (const auto& r : run_bsdf_tests<LambertLeaksBelow>({p}, options())) CHECK(flagged(r, "zero-pdf"));
}

TEST_CASE("a sampler that cannot reach part of the BRDF's support is flagged", "[bsdf][power]") {
  // n = 1e4: far from the lobe cos^n underflows, so only the diffuse part is left unsampled.
  for (const auto& r : run_bsdf_tests<PhongSpecularOnlySampler>({glossy(0.5, 0.5, 1e4)}, options()))
    CHECK(flagged(r, "support"));
}

TEST_CASE("broken mirrors fail the delta tests", "[bsdf][power]") {
  Params p;
  p.set("reflectance", {0.9, 0.5, 0.1});
  for (const auto& r : run_bsdf_tests<MirrorRetro>({p}, options({30.0, 60.0}))) CHECK(flagged(r, "delta"));
  for (const auto& r : run_bsdf_tests<MirrorEvalNonZero>({p}, options({0.0}))) CHECK(flagged(r, "delta"));
  Params white;
  white.set("reflectance", {1.0});
  for (const auto& r : run_bsdf_tests<MirrorTooBright>({white}, options({0.0, 60.0}))) CHECK(flagged(r, "energy"));
}

// Not run by ctest (hidden): prints the table of every broken variant for docs/brdf-tests.md.
// rendeq_tests "[report]"
TEST_CASE("report: the tester's verdicts on the broken variants", "[.][bsdf][report]") {
  auto show = [](const std::vector<CaseResult>& res) {
    for (const auto& r : res) std::printf("%s\n", table_row(r).c_str());
  };
  Params lam;
  lam.set("albedo", {0.5});
  Params mir;
  mir.set("reflectance", {0.9, 0.5, 0.1});
  Params white;
  white.set("reflectance", {1.0});
  std::printf("%s\n", table_header().c_str());
  show(run_bsdf_tests<PhongSamplerOffByOne>({glossy(0, 1, 1), glossy(0, 1, 10), glossy(0.5, 0.5, 1)}, options()));
  show(run_bsdf_tests<PhongSampler10Percent>({glossy(0, 1, 1e3), glossy(0, 1, 1e4), glossy(0.8, 0.2, 1e4)}, options()));
  show(run_bsdf_tests<PhongPdfMissingNorm>({glossy(0, 1, 10), glossy(0.5, 0.5, 100), glossy(0.8, 0.2, 1e4)}, options()));
  show(run_bsdf_tests<BlinnPhongMissingJacobian>({glossy(0, 1, 10), glossy(0.5, 0.5, 1000)}, options()));
  show(run_bsdf_tests<GgxMissingJacobian>({ggx(0.01), ggx(0.3), ggx(1.0)}, options()));
  show(run_bsdf_tests<PhongAsymmetric>({glossy(0, 1, 1e4), glossy(0.5, 0.5, 1e6)}, options()));
  show(run_bsdf_tests<PhongCosineInEval>({glossy(0, 1, 1), glossy(0.5, 0.5, 100)}, options()));
  show(run_bsdf_tests<BlinnPhongRtrFactor>({glossy(0, 1, 1), glossy(0, 1, 10), glossy(0, 1, 100), glossy(0, 1, 1000)},
                                           options({0.0})));
  show(run_bsdf_tests<LambertWeightWithoutCosine>({lam}, options()));
  show(run_bsdf_tests<PhongLobePdfOnly>({glossy(0.5, 0.5, 10)}, options()));
  show(run_bsdf_tests<LambertLeaksBelow>({lam}, options()));
  show(run_bsdf_tests<PhongSpecularOnlySampler>({glossy(0.5, 0.5, 1e4)}, options()));
  show(run_bsdf_tests<MirrorRetro>({mir}, options({30.0, 60.0})));
  show(run_bsdf_tests<MirrorEvalNonZero>({mir}, options({0.0})));
  show(run_bsdf_tests<MirrorTooBright>({white}, options({0.0, 60.0})));
}
