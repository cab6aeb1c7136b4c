// Every BRDF of the list passes every statistical test over its whole grid (docs/brdf-tests.md),
// plus the analytic albedos the literature gives.
#include <catch2/catch.hpp>
#include <sstream>
#include "rendeq/bsdf/testing.hpp"

using namespace rendeq;
using namespace rendeq::bsdftest;

namespace {
std::string failures_of(const std::vector<CaseResult>& res) {
  std::ostringstream os;
  for (const auto& r : res)
    if (!r.pass()) os << table_row(r) << "\n";
  return os.str();
}
}  // namespace

TEMPLATE_LIST_TEST_CASE("every built-in BRDF passes the statistical tests over its grid", "[bsdf][grid]", BsdfTypes) {
  TestOptions opt;  // the documented defaults: 1e5 samples, seed 1, theta_o in {0, 30, 60, 80, 89.9}
  auto res = run_bsdf_tests<TestType>(opt);
  std::size_t cases = 0;  // a non-delta BSDF with transmission is also tested from inside
  for (const Params& p : TestType::test_grid())
    cases += case_thetas(TestType::from_params(p).flags(), default_thetas()).size();
  REQUIRE(res.size() == cases);
  INFO(failures_of(res));
  for (const auto& r : res) CHECK(r.pass());
}

TEST_CASE("Lambert's albedo is its albedo, the mirror's weight its reflectance", "[bsdf]") {
  TestOptions opt;
  for (const auto& r : run_bsdf_tests<Lambert>({Lambert{Color(0.9f, 0.5f, 0.1f)}.params()}, opt)) {
    CHECK(r.albedo.x == Approx(0.9f).margin(1e-6));
    CHECK(r.albedo.z == Approx(0.1f).margin(1e-6));
  }
  for (const auto& r : run_bsdf_tests<Mirror>({Mirror{Color(0.9f, 0.5f, 0.1f)}.params()}, opt)) {
    CHECK(r.delta);
    CHECK(r.albedo.y == 0.5f);
    CHECK(r.pass());
  }
}

TEST_CASE("Blinn-Phong with Giesen's factor has albedo 1 at normal incidence, 0.436 at 1 rad (n=10)", "[bsdf]") {
  // [Giesen 2009]; the shared BRDF notes: 1.000 at theta_o = 0 for n = 1..1000, "0.43" at 1 rad for
  // n = 10, which is 0.4363 truncated (a 1500 x 1500 midpoint quadrature of f cos over the hemisphere).
  Params p;
  p.set("kd", {0.0});
  p.set("ks", {1.0});
  for (double n : {1.0, 10.0, 100.0, 1000.0}) {
    p.set("shininess", {n});
    TestOptions opt;
    opt.thetas_deg = {0.0};
    auto r = run_bsdf_tests<BlinnPhong>({p}, opt).at(0);
    CHECK(r.pass());
    CHECK(r.albedo.x == Approx(1.0).margin(5.0 * r.albedo_sigma.x + 1e-5));
  }
  p.set("shininess", {10.0});
  TestOptions opt;
  opt.thetas_deg = {180.0 / M_PI};
  auto r = run_bsdf_tests<BlinnPhong>({p}, opt).at(0);
  CHECK(r.albedo.x == Approx(0.4363).margin(5.0 * r.albedo_sigma.x + 2e-4));
}

TEST_CASE("modified Phong: specular albedo ks at normal incidence, below ks elsewhere", "[bsdf]") {
  // [Lafortune & Willems 1994, sec. 3]
  Params p;
  p.set("kd", {0.0});
  p.set("ks", {1.0});
  p.set("shininess", {10.0});
  TestOptions opt;
  auto res = run_bsdf_tests<Phong>({p}, opt);
  CHECK(res.at(0).albedo.x == Approx(1.0).margin(5.0 * res[0].albedo_sigma.x + 1e-5));
  for (std::size_t i = 1; i < res.size(); ++i) CHECK(res[i].albedo.x < 1.0f);
}
