// GGX with a conductor's complex index of refraction (eta, k per channel; bsdf/ggx.hpp,
// fresnel_conductor in bsdf/ggx_microfacet.hpp; docs/scene-format.md, "materials"): the exact Fresnel
// term against the normal-incidence closed form for published indices, against an independent
// real-valued form at every angle, against the dielectric's at k = 0 and Schlick's at normal
// incidence, R -> 1 at grazing; the furnace (F ~ 1) albedo; the loader's errors.
#include <catch2/catch.hpp>
#include <cmath>
#include "rendeq/bsdf/testing.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::bsdftest;

namespace {

// R at normal incidence ((n - 1)^2 + k^2) / ((n + 1)^2 + k^2) [Born & Wolf, "Principles of Optics",
// sec. 14.2, eq. 15].
double r0(double n, double k) { return ((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k); }

// The conductor's Fresnel reflectance in real arithmetic: a^2 + b^2 = sqrt((n^2 - k^2 - sin^2)^2 +
// 4 n^2 k^2), a = sqrt((a^2 + b^2 + n^2 - k^2 - sin^2) / 2), Rs = (a^2 + b^2 - 2 a cos + cos^2) /
// (a^2 + b^2 + 2 a cos + cos^2), Rp = Rs (cos^2 (a^2 + b^2) - 2 a cos sin^2 + sin^4) / (cos^2 (a^2 + b^2) +
// 2 a cos sin^2 + sin^4), R = (Rs + Rp) / 2 [pbrt-v3, sec. 8.2.1, FrConductor; Lagarde 2013, "Memo on
// Fresnel equations"]: independent of the complex form the BRDF uses.
double fresnel_real(double c, double n, double k) {
  const double c2 = c * c, s2 = 1.0 - c2, t0 = n * n - k * k - s2;
  const double a2b2 = std::sqrt(t0 * t0 + 4.0 * n * n * k * k), a = std::sqrt(std::max(0.0, 0.5 * (a2b2 + t0)));
  const double rs = (a2b2 - 2.0 * a * c + c2) / (a2b2 + 2.0 * a * c + c2);
  const double t1 = c2 * a2b2 + s2 * s2, t2 = 2.0 * a * c * s2;
  return 0.5 * (rs + rs * (t1 - t2) / (t1 + t2));
}

std::string load_error(const std::string& material) {
  const std::string text = R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]},
    "materials": {"m": )" + material + R"(}, "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]})";
  try {
    load_scene_from_string(text, "metal.json");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

const Color kGoldEta(0.143f, 0.374f, 1.442f), kGoldK(3.983f, 2.385f, 1.603f);

}  // namespace

TEST_CASE("conductor Fresnel: published indices at normal incidence, the real form at every angle, R -> 1 at grazing", "[bsdf][ggx][conductor]") {
  // Published (n, k) of gold: at 550 nm (Yakubovsky et al. 2017, Opt. Express 25, 25574, 117 nm film, as
  // tabulated by refractiveindex.info: 0.338188, 2.549042) and at 632.8 nm (the Sopra library, as listed by
  // Filmetrics: 0.18104, 3.068099); and a strong absorber (1, 10) and a weak one (1.5, 0.1).
  struct Nk {
    double n, k, r;  // r: the closed form's R0, by hand (python)
  };
  for (Nk m : {Nk{0.338188, 2.549042, 0.83679}, Nk{0.18104, 3.068099, 0.93300}, Nk{1.0, 10.0, 0.96154}, Nk{1.5, 0.1, 0.04153}}) {
    INFO("n " << m.n << ", k " << m.k);
    CHECK(fresnel_conductor(1.0, m.n, m.k) == Approx(r0(m.n, m.k)).epsilon(1e-12));
    CHECK(fresnel_conductor(1.0, m.n, m.k) == Approx(m.r).margin(1e-4));
    for (double c = 0.0; c <= 1.0; c += 1.0 / 64.0) CHECK(fresnel_conductor(c, m.n, m.k) == Approx(fresnel_real(c, m.n, m.k)).margin(1e-12));
    // R -> 1 at grazing incidence, and it is 1 there.
    CHECK(fresnel_conductor(0.0, m.n, m.k) == Approx(1.0).margin(1e-12));
    CHECK(fresnel_conductor(1e-4, m.n, m.k) > fresnel_conductor(0.1, m.n, m.k));
    CHECK(fresnel_conductor(1e-4, m.n, m.k) > 0.999);
  }
  // k = 0 is a dielectric seen from outside (eta > 1: no total internal reflection).
  for (double eta : {1.2, 1.5, 2.4})
    for (double c = 0.0; c <= 1.0; c += 1.0 / 32.0) CHECK(fresnel_conductor(c, eta, 0.0) == Approx(fresnel_dielectric(c, eta)).margin(1e-12));
}

TEST_CASE("conductor GGX: Schlick with F0 = R0 at normal incidence, the exact term elsewhere", "[bsdf][ggx][conductor]") {
  const Ggx metal = Ggx::from_params(make_params({{"roughness", {0.3}}, {"eta", rgb(kGoldEta)}, {"k", rgb(kGoldK)}}));
  Color f0;
  for (int c = 0; c < 3; ++c) f0[c] = float(r0(kGoldEta[c], kGoldK[c]));
  const Ggx schlick = Ggx::from_params(make_params({{"roughness", {0.3}}, {"reflectance", rgb(f0)}}));
  REQUIRE(metal.conductor());
  const Vec3 n(0.f, 0.f, 1.f);
  for (int c = 0; c < 3; ++c) CHECK(metal.eval(n, n)[c] == Approx(schlick.eval(n, n)[c]).epsilon(1e-6));
  // At 80 degrees, wo.h = cos 80 for the mirror pair: the two Fresnel terms differ (Schlick is an approximation).
  const Vec3 wo(float(std::sin(80 * M_PI / 180)), 0.f, float(std::cos(80 * M_PI / 180))), wi(-wo.x, 0.f, wo.z);
  CHECK(std::fabs(metal.eval(wo, wi).z - schlick.eval(wo, wi).z) > 1e-3 * schlick.eval(wo, wi).z);
  // The local models: c_s is R0; Cook-Torrance is the BRDF's own eval.
  const LocalCoefficients lc = metal.local();
  for (int c = 0; c < 3; ++c) CHECK(lc.ks[c] == Approx(f0[c]).epsilon(1e-6));
  const CookTorranceCoefficients ct = metal.local_cook_torrance();
  CHECK(ct.eta == kGoldEta);
  CHECK(ct.k == kGoldK);
  // params() round-trips, with eta and k instead of reflectance.
  CHECK(Ggx::from_params(metal.params()).params().to_string() == metal.params().to_string());
  CHECK(!metal.params().has("reflectance"));
}

TEST_CASE("furnace: a conductor with F ~ 1 (k = 1000) has GGX's albedo at F = 1", "[bsdf][ggx][conductor]") {
  // R0 = 1 - 4e-6 at eta = 1, k = 1000, and R only rises towards grazing: its albedo is within 4e-6 of
  // the exact albedo of F = 1 at roughness 1 (Ggx::reference_albedo), which the tester must reproduce.
  TestOptions opt;
  auto res = run_bsdf_tests<Ggx>({make_params({{"roughness", {1.0}}, {"eta", {1.0}}, {"k", {1000.0}}})}, opt);
  const Ggx white = Ggx::from_params(make_params({{"roughness", {1.0}}, {"reflectance", {1.0}}}));
  REQUIRE(res.size() == default_thetas().size());
  for (const auto& r : res) {
    const Vec3 wo = outgoing_direction(r.theta_deg);
    const double ref = white.reference_albedo(wo)->x;
    INFO("theta " << r.theta_deg << ": albedo " << r.albedo.x << " +- " << r.albedo_sigma.x << ", F = 1: " << ref);
    CHECK(r.pass());
    CHECK(std::fabs(r.albedo.x - ref) <= 5.0 * r.albedo_sigma.x + 4e-6 + 1e-5);
  }
}

TEST_CASE("conductor GGX in JSON: eta and k, and the errors naming the material", "[bsdf][ggx][conductor]") {
  CHECK(load_error(R"({"type": "ggx", "eta": [0.143, 0.374, 1.442], "k": [3.983, 2.385, 1.603]})") == "(no error)");
  CHECK(load_error(R"({"type": "ggx", "eta": 1.5})") == "(no error)");  // k defaults to 0
  CHECK(load_error(R"({"type": "ggx", "reflectance": 0.9, "eta": 0.2, "k": 3})") ==
        "metal.json: /materials/m: ggx: give either 'reflectance' (Schlick's F0) or 'eta' and 'k' (a conductor's complex index), not both");
  CHECK(load_error(R"({"type": "ggx", "k": 3})") == "metal.json: /materials/m: ggx: 'k' needs 'eta' (the complex index eta + i k)");
  CHECK(load_error(R"({"type": "ggx", "eta": 0, "k": 3})").find("metal.json: /materials/m: ggx: eta must be > 0") == 0);
  CHECK(load_error(R"({"type": "ggx", "eta": [0.2, 0, 1], "k": 3})").find("ggx: eta must be > 0") != std::string::npos);
  CHECK(load_error(R"({"type": "ggx", "eta": -1, "k": 3})").find("metal.json: /materials/m/eta:") == 0);
  CHECK(load_error(R"({"type": "ggx", "eta": 1, "k": -3})").find("metal.json: /materials/m/k:") == 0);
  // NaN (not in JSON, but from the Python API or the command line): refused by the parameter check.
  CHECK_THROWS_WITH(make_bsdf("ggx", make_params({{"eta", {std::nan("")}}})), Catch::Contains("'eta' is not finite"));
  CHECK_THROWS_WITH(Ggx::from_params(make_params({{"eta", {1.0}}, {"k", {std::nan("")}}})), Catch::Contains("k must be >= 0 and finite"));
  // A texture of eta counts as given.
  CHECK(load_error(R"({"type": "ggx", "reflectance": 0.5, "eta": {"checker": {"a": 0.2, "b": 1}}})").find("not both") != std::string::npos);
}
