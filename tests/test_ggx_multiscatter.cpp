// Kulla-Conty energy compensation of GGX (`multiscatter`, bsdf/ggx.hpp; tables in bsdf/ggx_energy.hpp):
// the albedo table against GGX's closed form at roughness 1, the white furnace (albedo 1 with the
// compensation, E(mu) without), the colour of the compensation lobe (F_avg^2, not F_avg), bit-identity
// at multiscatter 0, bad parameters, and a white compensated sphere vanishing in a white furnace.
// Chi-square, pdf mass, reciprocity and albedo <= 1 of the compensated lobes are the tester's, through
// Ggx::test_grid (tests/test_bsdf_registry.cpp).
#include <catch2/catch.hpp>
#include <pcg_random.hpp>
#include <algorithm>
#include <cmath>
#include "rendeq/integrators/bdpt.hpp"
#include "rendeq/bsdf/ggx.hpp"
#include "rendeq/math/rng.hpp"
#include "support.hpp"

using namespace rendeq;

namespace {

// GGX of roughness alpha and Schlick F0 f0, with `multiscatter` ms when ms >= 0 (not given when < 0).
Ggx make(double alpha, const Color& f0, double ms = -1.0) {
  Params p = make_params({{"roughness", {alpha}}, {"reflectance", {f0.x, f0.y, f0.z}}});
  if (ms >= 0.0) p.set("multiscatter", {float(ms)});
  return Ggx::from_params(p);
}

Vec3 dir(double mu) { return Vec3(float(std::sqrt(1.0 - mu * mu)), 0.f, float(mu)); }

// The directional albedo by the BRDF's own sampler: mean weight and its standard error, per channel.
struct Albedo {
  DVec3 mean{0.0}, se{0.0};
};
Albedo albedo(const Ggx& g, const Vec3& wo, int n, std::uint64_t seed) {
  pcg32 rng(seed);
  DVec3 s(0.0), s2(0.0);
  for (int i = 0; i < n; ++i) {
    const float ul = to_unit_float(rng());
    const Vec2 u(to_unit_float(rng()), to_unit_float(rng()));
    const BsdfSample b = g.sample(wo, ul, u);
    const DVec3 w = b ? DVec3(b.weight) : DVec3(0.0);
    s += w, s2 += w * w;
  }
  Albedo a;
  a.mean = s / double(n);
  a.se = glm::sqrt(glm::max(DVec3(0.0), s2 / double(n) - a.mean * a.mean) / double(n));
  return a;
}

}  // namespace

TEST_CASE("ggx energy table: E(mu, 1) is GGX's closed form, E -> 1 for a narrow lobe", "[ggx][multiscatter]") {
  const GgxEnergy& e = GgxEnergy::get();
  // At roughness 1 with F = 1: E = 1 - mu ln((1 + mu) / mu) (Ggx::reference_albedo's A).
  double worst = 0.0;
  for (int i = 1; i <= 40; ++i) {
    const double mu = i / 40.0, exact = 1.0 - mu * std::log((1.0 + mu) / mu);
    worst = std::max(worst, std::fabs(e.albedo(mu, 1.0) - exact));
  }
  INFO("largest |E_table - E| at alpha 1: " << worst);
  CHECK(worst < 2e-3);
  // E_avg(1) = 2 int_0^1 A(mu) mu dmu = 2 (1/2 - int mu^2 ln((1 + mu)/mu) dmu), by a fine midpoint rule.
  double s = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double mu = (i + 0.5) / n;
    s += (1.0 - mu * std::log((1.0 + mu) / mu)) * mu;
  }
  CHECK(e.average(1.0) == Approx(2.0 * s / n).margin(2e-3));
  CHECK(e.albedo(0.7, 1e-3) > 0.999);
  CHECK(e.average(1e-3) > 0.999);
  for (double a = 0.1; a < 1.0; a += 0.1) CHECK(e.average(a + 0.1) < e.average(a));  // rougher loses more
}

TEST_CASE("ggx multiscatter: white furnace albedo 1 with the compensation, E(mu) without", "[ggx][multiscatter]") {
  for (double alpha : {0.2, 0.5, 1.0})
    for (double mu : {1.0, 0.5, 0.15}) {
      const Ggx with = make(alpha, Color(1.f), 1.0), without = make(alpha, Color(1.f));
      const Albedo a = albedo(with, dir(mu), 200000, 7), b = albedo(without, dir(mu), 200000, 7);
      INFO("alpha " << alpha << ", mu " << mu << ": albedo " << a.mean.x << " +- " << a.se.x << " with, " << b.mean.x
                    << " without, table E " << GgxEnergy::get().albedo(mu, alpha));
      // 4 sigma of the estimate plus the tables' own error (2e-3, above).
      CHECK(std::fabs(a.mean.x - 1.0) < 4.0 * a.se.x + 3e-3);
      CHECK(std::fabs(b.mean.x - GgxEnergy::get().albedo(mu, alpha)) < 4.0 * b.se.x + 3e-3);
      if (alpha == 1.0) CHECK(b.mean.x < 0.95);  // what is compensated: the test could fail
    }
}

TEST_CASE("ggx multiscatter: the compensation's colour is F_avg^2 E_avg / (1 - F_avg (1 - E_avg))", "[ggx][multiscatter]") {
  // Albedo with minus without the compensation is F_ms (1 - E(mu_o)) per channel, F_avg = F0 + (1 - F0)/21
  // [Kulla & Conty 2017, slide 18]. Against F_avg E_avg / (...) (one factor of F_avg short) the
  // expectation differs by more than the tolerance, so that variant would fail.
  const Color f0(0.95f, 0.64f, 0.54f);
  const double alpha = 0.8, mu = 0.4;
  const Ggx with = make(alpha, f0, 1.0), without = make(alpha, f0);
  const Albedo a = albedo(with, dir(mu), 400000, 11), b = albedo(without, dir(mu), 400000, 11);
  const double eo = GgxEnergy::get().albedo(mu, alpha), eavg = GgxEnergy::get().average(alpha);
  for (int c = 0; c < 3; ++c) {
    const double fa = f0[c] + (1.0 - f0[c]) / 21.0;
    const double want = fa * fa * eavg / (1.0 - fa * (1.0 - eavg)) * (1.0 - eo);
    const double short_one = fa * eavg / (1.0 - fa * (1.0 - eavg)) * (1.0 - eo);
    const double got = a.mean[c] - b.mean[c], tol = 4.0 * (a.se[c] + b.se[c]) + 2e-3;
    INFO("channel " << c << ": compensation " << got << ", expected " << want << " (F_avg once: " << short_one << ")");
    CHECK(std::fabs(got - want) < tol);
    CHECK(std::fabs(short_one - want) > 2.0 * tol);
  }
}

TEST_CASE("ggx multiscatter 0 is the single-scattering BRDF bit for bit, and bad values are refused", "[ggx][multiscatter]") {
  const Ggx a = make(0.4, Color(0.9f, 0.5f, 0.3f)), b = make(0.4, Color(0.9f, 0.5f, 0.3f), 0.0);
  pcg32 rng(3);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 wo = dir(0.05 + 0.95 * to_unit_float(rng())), wi = glm::normalize(Vec3(to_unit_float(rng()) - 0.5f, to_unit_float(rng()) - 0.5f, to_unit_float(rng())));
    const Vec2 u(to_unit_float(rng()), to_unit_float(rng()));
    CHECK(a.eval_pdf(wo, wi).f == b.eval_pdf(wo, wi).f);
    CHECK(a.eval_pdf(wo, wi).pdf == b.eval_pdf(wo, wi).pdf);
    CHECK(a.sample(wo, 0.5f, u).wi == b.sample(wo, 0.5f, u).wi);
  }
  for (double bad : {-0.1, 1.5, double(NAN)}) {
    Params p = make_params({{"roughness", {0.4}}});
    p.set("multiscatter", {float(bad)});
    CHECK_THROWS_WITH(Ggx::from_params(p), Catch::Contains("multiscatter must be in [0, 1]"));
  }
}

TEST_CASE("ggx multiscatter: a white compensated sphere vanishes in a white furnace", "[ggx][multiscatter][render]") {
  // A convex sphere sees only the environment: each pixel on it is its albedo times the environment,
  // 1 with the compensation (within the tables' 3e-3 and the noise), E(mu) < 1 without.
  auto scene_with = [](const std::string& ms) {
    return R"({"camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "fov": 30, "resolution": [24, 24]},
      "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1,
                  "material": {"type": "ggx", "roughness": 1, "reflectance": 1)" + ms + R"(}}],
      "lights": [{"type": "environment", "radiance": 1}]})";
  };
  RenderSettings st;
  st.spp = 256;
  st.seed = 5;
  for (bool ms : {true, false}) {
    auto s = load_scene_from_string(scene_with(ms ? R"(, "multiscatter": 1)" : ""), "furnace.json");
    const RenderResult r = render(*s, st);
    double sum = 0.0, var = 0.0;
    for (std::size_t i = 0; i < r.image.px.size(); ++i) sum += r.image.px[i].y, var += r.variance.px[i].y;
    const double n = double(r.image.px.size()), mean = sum / n, se = std::sqrt(var) / n;
    INFO((ms ? "with" : "without") << " the compensation: image mean " << mean << " +- " << se);
    if (ms) CHECK(std::fabs(mean - 1.0) < 4.0 * se + 3e-3);
    else CHECK(mean < 0.97);
    // The local models light the single-scattering lobe only, and say so.
    const auto w = integrator_warnings(*s, IntegratorKind::kLocal);
    CHECK(std::count_if(w.begin(), w.end(), [](const std::string& m) { return m.find("has multiscatter") != std::string::npos; }) == (ms ? 1 : 0));
  }
}
