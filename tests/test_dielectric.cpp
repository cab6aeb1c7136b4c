// The dielectric BSDF (bsdf/dielectric.hpp): exact values of its Fresnel reflectance and directions,
// and the power of the tester's transmission checks (src/bsdftest/transmission.cpp) on deliberately
// broken variants, one per kind of bug, as tests/test_bsdf_broken.cpp does for the BRDFs.
#include <catch2/catch.hpp>
#include <algorithm>
#include "rendeq/bsdf/testing.hpp"
#include "bsdf_test_support.hpp"

using namespace rendeq;
using namespace rendeq::bsdftest;

namespace {

TestOptions options(std::vector<double> thetas) {
  TestOptions o;
  o.thetas_deg = std::move(thetas);
  return o;
}
Params glass(double eta) { return make_params({{"ior", {eta}}, {"roughness", {0.0}}}); }

// A dielectric that forgets the 1/eta^2 radiance scaling of refraction [Veach 1997, sec. 5.2].
struct DielectricNoEta2 : Dielectric {
  static constexpr std::string_view kName = "dielectric_no_eta2";
  static DielectricNoEta2 from_params(const Params& p) {
    DielectricNoEta2 d;
    static_cast<Dielectric&>(d) = Dielectric::from_params(p);
    return d;
  }
  BsdfSample sample(const Vec3& wo, float ul, Vec2 u, const BsdfContext& ctx = {}) const {
    return Dielectric::sample(wo, ul, u, BsdfContext{ctx.lobes, TransportMode::kImportance});
  }
};

// A dielectric that scales importance by 1/eta^2 too (the adjoint taken as the BSDF itself).
struct DielectricEta2Both : Dielectric {
  static constexpr std::string_view kName = "dielectric_eta2_both";
  static DielectricEta2Both from_params(const Params& p) {
    DielectricEta2Both d;
    static_cast<Dielectric&>(d) = Dielectric::from_params(p);
    return d;
  }
  BsdfSample sample(const Vec3& wo, float ul, Vec2 u, const BsdfContext& ctx = {}) const {
    return Dielectric::sample(wo, ul, u, BsdfContext{ctx.lobes, TransportMode::kRadiance});
  }
};

// Lobe choice by a wrong reflectance; Fresnel(c, eta) replaces the exact one, the rest is Dielectric's.
template <class Fresnel>
struct DielectricWrongFresnel : Dielectric {
  static constexpr std::string_view kName = "dielectric_wrong_fresnel";
  static DielectricWrongFresnel from_params(const Params& p) {
    DielectricWrongFresnel d;
    static_cast<Dielectric&>(d) = Dielectric::from_params(p);
    return d;
  }
  BsdfSample sample(const Vec3& wo, float ul, Vec2 /*u*/, const BsdfContext& ctx = {}) const {
    const double R = Fresnel{}(double(wo.z), double(eta)), T = 1.0 - R;
    BsdfSample s;
    s.lobe = kSpecular;
    if (double(ul) < R) {
      s.wi = Vec3(-wo.x, -wo.y, wo.z);
      s.pdf = float(R);
      s.weight = Color(1.f);
      return s;
    }
    DVec3 wt;
    if (!refract_dir(DVec3(wo), DVec3(0.0, 0.0, 1.0), eta, wt)) return BsdfSample{};
    const double etap = wo.z > 0.f ? double(eta) : 1.0 / double(eta);
    s.wi = Vec3(glm::normalize(wt));
    s.pdf = float(T);
    s.weight = Color(float(ctx.mode == TransportMode::kRadiance ? 1.0 / (etap * etap) : 1.0));
    return s;
  }
};
// Schlick's approximation R0 + (1 - R0)(1 - cos)^5 [Schlick 1994] at the incident cosine, with the
// cosine of the denser side where light arrives from inside (the usual real-time form).
struct Schlick {
  double operator()(double c, double eta) const {
    const double r0 = (eta - 1.0) * (eta - 1.0) / ((eta + 1.0) * (eta + 1.0));
    double cc = std::fabs(c);
    if (c < 0.0) {  // from inside: the transmitted angle's cosine, total reflection past the critical angle
      const double s2 = eta * eta * (1.0 - c * c);
      if (s2 >= 1.0) return 1.0;
      cc = std::sqrt(1.0 - s2);
    }
    return r0 + (1.0 - r0) * std::pow(1.0 - cc, 5.0);
  }
};
// The exact Fresnel with eta taken upside down (outside / inside).
struct SwappedEta {
  double operator()(double c, double eta) const { return fresnel_dielectric(c, 1.0 / eta); }
};

}  // namespace

TEST_CASE("dielectric: exact Fresnel values, total internal reflection and ior = 1", "[bsdf][dielectric]") {
  // Normal incidence ((eta - 1) / (eta + 1))^2 [Hecht, "Optics", eq. 4.47]: 0.04 for glass.
  CHECK(fresnel_dielectric(1.0, 1.5) == Approx(0.04).epsilon(1e-12));
  CHECK(fresnel_dielectric(-1.0, 1.5) == Approx(0.04).epsilon(1e-12));
  // Brewster's angle tan(theta_B) = eta: r_p = 0, R = r_s^2 / 2 [Hecht, sec. 4.6.3].
  const double tb = std::atan(1.5), ct = std::cos(std::asin(std::sin(tb) / 1.5));
  const double rs = (std::cos(tb) - 1.5 * ct) / (std::cos(tb) + 1.5 * ct);
  CHECK(fresnel_dielectric(std::cos(tb), 1.5) == Approx(0.5 * rs * rs).epsilon(1e-9));
  // Past the critical angle asin(1/1.5) = 41.8 degrees from inside: total internal reflection.
  const Dielectric d = Dielectric::from_params(glass(1.5));
  const Vec3 inside(std::sin(0.8f), 0.f, -std::cos(0.8f));  // 45.8 degrees
  for (float ul : {0.f, 0.5f, 0.999f}) {
    const BsdfSample s = d.sample(inside, ul, Vec2(0.5f));
    REQUIRE(s);
    CHECK(s.wi.z < 0.f);
    CHECK(s.pdf == 1.f);
    CHECK(s.weight == Color(1.f));
  }
  // ior = 1: no interface; every sample goes straight through with weight 1.
  const Dielectric m = Dielectric::from_params(glass(1.0));
  CHECK(m.flags() == (kSpecular | kTransmission));
  const Vec3 wo = glm::normalize(Vec3(0.3f, -0.5f, 0.2f));
  for (float ul : {0.f, 0.5f, 0.999f}) {
    const BsdfSample s = m.sample(wo, ul, Vec2(0.5f));
    REQUIRE(s);
    CHECK(glm::length(s.wi + wo) < 1e-6f);  // -wo, up to the rounding of the refraction formula
    CHECK(s.weight == Color(1.f));
  }
  // Bad parameters are refused.
  CHECK_THROWS_AS(Dielectric::from_params(glass(0.0)), ParamError);
  CHECK_THROWS_AS(Dielectric::from_params(make_params({{"roughness", {1.5}}})), ParamError);
}

TEST_CASE("dielectric: the radiance scaling of refraction is (eta_o / eta_i)^2, none for importance", "[bsdf][dielectric]") {
  const Dielectric d = Dielectric::from_params(glass(1.5));
  const Vec3 wo(0.f, 0.f, 1.f);
  const float ut = 0.99f;  // above R = 0.04: the refraction
  const BsdfSample in = d.sample(wo, ut, Vec2(0.5f)), out = d.sample(-wo, ut, Vec2(0.5f));
  const BsdfSample imp = d.sample(wo, ut, Vec2(0.5f), BsdfContext{kAllFlags, TransportMode::kImportance});
  CHECK(in.weight.x == Approx(1.0 / 2.25).epsilon(1e-6));  // radiance seen from outside: 1 / 1.5^2
  CHECK(out.weight.x == Approx(2.25).epsilon(1e-6));       // from inside: 1.5^2
  CHECK(imp.weight.x == Approx(1.0).epsilon(1e-6));
  // A context without transmission reflects with weight R / 1 renormalised: every sample reflects.
  const BsdfSample r = d.sample(wo, ut, Vec2(0.5f), BsdfContext{kSpecular | kReflection});
  REQUIRE(r);
  CHECK(r.wi.z > 0.f);
  CHECK(r.pdf == 1.f);
  CHECK(r.weight.x == Approx(0.04).epsilon(1e-6));
}

TEST_CASE("broken dielectrics fail the transmission checks", "[bsdf][dielectric][power]") {
  const std::vector<Params> grid{glass(1.5), glass(2.4)};
  const TestOptions opt = options({0.0, 60.0});
  for (const auto& r : run_bsdf_tests<DielectricNoEta2>(grid, opt)) {
    CHECK(flagged(r, "eta2"));
    CHECK(flagged(r, "reciprocity"));
  }
  for (const auto& r : run_bsdf_tests<DielectricEta2Both>(grid, opt)) CHECK(flagged(r, "adjoint"));
  // A swapped eta gives the same R at normal incidence (((1/eta - 1)/(1/eta + 1))^2 = ((eta - 1)/(eta + 1))^2).
  for (const auto& r : run_bsdf_tests<DielectricWrongFresnel<SwappedEta>>(grid, options({30.0, 60.0}))) {
    INFO(table_row(r));
    CHECK(flagged(r, "fresnel"));
    // The binomial test sees the lobe choice itself where the two R differ by a lot (at 60 degrees
    // the swapped one totally reflects); at 30 degrees for glass (0.0552 against 0.0415, 4.4 sigma
    // at 4096 samples) only the exact check of the probability does.
    if (r.theta_deg == 60.0) CHECK(flagged(r, "frequency"));
  }
  // Schlick's error is largest at 60-80 degrees (it is exact at normal incidence).
  for (const auto& r : run_bsdf_tests<DielectricWrongFresnel<Schlick>>(grid, options({60.0, 80.0})))
    CHECK(flagged(r, "fresnel"));
  // The unbroken type passes the same cases.
  for (const auto& r : run_bsdf_tests<Dielectric>(grid, opt)) CHECK(r.pass());
}
