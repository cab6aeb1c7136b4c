// GGX's exact albedo at roughness 1 (Ggx::reference_albedo, bsdf/ggx.hpp) and the broken variants it
// catches through the tester's reference check (docs/brdf-tests.md, "Power: the broken variants"): an
// uncorrelated masking-shadowing G1(wo) G1(wi) instead of the height-correlated G2 [Heitz 2014,
// sec. 6] and Schlick's Fresnel term evaluated at cos(theta_o) instead of wo.h. Both are
// consistent BRDFs (sampler, pdf and weight agree; reciprocity holds for the first), so only an
// independent albedo can tell them from the right one.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <sstream>
#include "rendeq/bsdf/ggx.hpp"
#include "rendeq/bsdf/testing.hpp"
#include "bsdf_test_support.hpp"

using namespace rendeq;
using namespace rendeq::bsdftest;

namespace {

// Smith's Lambda of isotropic GGX [Heitz 2014, eq. 86], written out again here (not Ggx's).
double smith_lambda(double alpha, const Vec3& w) {
  const double z = w.z, a2 = alpha * alpha * (1.0 - z * z) / (z * z);
  return 0.5 * (std::sqrt(1.0 + a2) - 1.0);
}
double schlick(double f0, double c) { return f0 + (1.0 - f0) * std::pow(std::clamp(1.0 - c, 0.0, 1.0), 5.0); }

// A variant B of GGX whose f is Ggx's times ratio(wo, wi) per channel; sampled as GGX (the visible
// normals), its weight and pdf consistent with its eval.
template <class Self> struct ScaledGgx : Ggx {
  Color eval(const Vec3& wo, const Vec3& wi) const {
    const Color f = Ggx::eval(wo, wi);
    return is_black(f) ? f : f * static_cast<const Self&>(*this).ratio(wo, wi);
  }
  float pdf(const Vec3& wo, const Vec3& wi) const { return Ggx::pdf(wo, wi); }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u) const {
    BsdfSample s = Ggx::sample(wo, u_lobe, u);
    if (s) s.weight = eval(wo, s.wi) * (s.wi.z / s.pdf);
    return s;
  }
};

// G1(wo) G1(wi) instead of 1 / (1 + Lambda(wo) + Lambda(wi)).
struct GgxUncorrelatedG : ScaledGgx<GgxUncorrelatedG> {
  static constexpr std::string_view kName = "ggx_uncorrelated_g";
  static GgxUncorrelatedG from_params(const Params& p) { return {{Ggx::from_params(p)}}; }
  Color ratio(const Vec3& wo, const Vec3& wi) const {
    const double lo = smith_lambda(alpha_x, wo), li = smith_lambda(alpha_x, wi);
    return Color(float((1.0 + lo + li) / ((1.0 + lo) * (1.0 + li))));
  }
};

// Schlick's F at cos(theta_o) (the macro-surface's angle) instead of at wo.h.
struct GgxFresnelAtTheta : ScaledGgx<GgxFresnelAtTheta> {
  static constexpr std::string_view kName = "ggx_fresnel_at_theta";
  static GgxFresnelAtTheta from_params(const Params& p) { return {{Ggx::from_params(p)}}; }
  Color ratio(const Vec3& wo, const Vec3& wi) const {
    const double c = glm::dot(glm::normalize(DVec3(wo) + DVec3(wi)), DVec3(wo));
    Color r;
    for (int k = 0; k < 3; ++k) r[k] = float(schlick(f0[k], wo.z) / schlick(f0[k], c));
    return r;
  }
};

Params ggx(double roughness, Color f0) {
  Params p;
  p.set("roughness", {roughness});
  p.set("reflectance", {f0.x, f0.y, f0.z});
  return p;
}
const Color kWhite(1.f), kCopper(0.95f, 0.64f, 0.54f);


Vec3 direction(double theta_deg) {
  const double t = theta_deg * M_PI / 180.0;
  return Vec3(float(std::sin(t)), 0.f, float(std::cos(t)));
}

}  // namespace

TEST_CASE("GGX's albedo at roughness 1 equals adaptive quadrature of its f cos over the hemisphere", "[bsdf][ggx]") {
  // The closed form and its quadrature (reference_albedo) against an independent integral of
  // Ggx::eval itself: in (mu_i, phi), pieces of mu_i doubling from mu_o / 64, adaptive Gauss-Legendre.
  for (Color f0 : {kWhite, kCopper, Color(0.04f)}) {
    Ggx g = Ggx::from_params(ggx(1.0, f0));
    for (double theta : {0.0, 30.0, 60.0, 80.0, 89.0, 89.9}) {
      const Vec3 wo = direction(theta);
      const auto ref = g.reference_albedo(wo);
      REQUIRE(ref.has_value());
      for (int k = 0; k < 3; ++k) {
        Density f = [&](double mu, double phi) {
          const double s = std::sqrt(std::max(0.0, 1.0 - mu * mu));
          const Vec3 wi(float(s * std::cos(phi)), float(s * std::sin(phi)), float(mu));
          return double(g.eval(wo, wi)[k]) * mu;
        };
        double e = 0.0, err = 0.0;
        for (double m0 = 0.0, m1 = wo.z / 64.0; m0 < 1.0; m0 = m1, m1 = std::min(1.0, 2.0 * m1))
          e += integrate_rect(f, m0, m1, 0.0, 2.0 * M_PI, 1e-9, 14, &err);
        INFO("F0 " << f0[k] << ", theta_o " << theta << ": quadrature " << e << " +- " << err << ", reference "
                   << (*ref)[k]);
        CHECK(std::fabs(e - (*ref)[k]) <= 2e-6 + err);  // the float rounding of f, and the quadrature's own error
      }
    }
  }
  // Below roughness 1 there is no reference (the tester then checks only albedo <= 1).
  CHECK(!Ggx::from_params(ggx(0.6, kWhite)).reference_albedo(direction(30.0)).has_value());
  // At normal incidence with F = 1: 1 - ln 2 (A with mu_o = 1).
  CHECK(Ggx::from_params(ggx(1.0, kWhite)).reference_albedo(direction(0.0))->x == Approx(1.0 - std::log(2.0)).epsilon(1e-6));
}

TEST_CASE("an uncorrelated masking-shadowing term and a Fresnel term at theta_o fail GGX's reference albedo", "[bsdf][ggx][power]") {
  TestOptions opt;  // the suite's own family size and level, as for the built-in BRDFs
  opt.thetas_deg = {0.0, 60.0, 89.9};
  auto check = [&](const std::vector<CaseResult>& res, auto caught) {
    REQUIRE(res.size() == 6);  // (white, copper) x 3 angles
    for (const auto& r : res) {
      INFO(r.params << " theta " << r.theta_deg << " albedo " << r.albedo.x << " " << r.albedo.y << " "
                    << r.albedo.z << " +- " << r.albedo_sigma.x);
      CHECK(flagged(r, "reference") == caught(r));
      CHECK(!flagged(r, "consistency"));  // the variants are self-consistent: only the albedo tells
      CHECK(!flagged(r, "chi2"));
    }
  };
  // At normal incidence Lambda(wo) = 0, so G1(wo) G1(wi) = G2: the same BRDF (not caught, as it must
  // not be); at 60 degrees its albedo is 2 (1 - ln 2) / (1 + mu_o) = 0.409 against 0.451.
  check(run_bsdf_tests<GgxUncorrelatedG>({ggx(1.0, kWhite), ggx(1.0, kCopper)}, opt),
        [](const CaseResult& r) { return r.theta_deg > 0.0; });
  // With F0 = 1 the Fresnel term is 1 wherever it is evaluated; at normal incidence and copper F0 the
  // difference (1 - F0) B(1) = 1.5e-4 is below the albedo's noise (not caught); at 60 and 89.9 degrees it is.
  check(run_bsdf_tests<GgxFresnelAtTheta>({ggx(1.0, kWhite), ggx(1.0, kCopper)}, opt),
        [](const CaseResult& r) { return r.theta_deg > 0.0 && r.params.find("0.95") != std::string::npos; });
  // The right GGX passes the same checks.
  for (const auto& r : run_bsdf_tests<Ggx>({ggx(1.0, kWhite), ggx(1.0, kCopper)}, opt)) {
    INFO(r.params << " theta " << r.theta_deg);
    CHECK(r.failures.empty());
  }
}
