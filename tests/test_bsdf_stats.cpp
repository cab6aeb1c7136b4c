// Unit tests of the non-template parts of the BRDF tester: distributions, quadrature, charts, pooling.
#include <catch2/catch.hpp>
#include <cmath>
#include "rendeq/bsdf/testing.hpp"

using namespace rendeq;
using namespace rendeq::bsdftest;

TEST_CASE("incomplete gamma and chi-square tail match known values", "[bsdf][stats]") {
  // Q(1, x) = exp(-x); Q(1/2, x) = erfc(sqrt x) [Abramowitz & Stegun 6.5.17, 6.5.31]
  for (double x : {0.01, 0.5, 1.0, 3.0, 10.0, 50.0}) {
    CHECK(gamma_q(1.0, x) == Approx(std::exp(-x)).epsilon(1e-12));
    CHECK(gamma_q(0.5, x) == Approx(std::erfc(std::sqrt(x))).epsilon(1e-10));
  }
  // Critical values of the chi-square distribution [NIST/SEMATECH e-Handbook, table 1.3.6.7.4]
  CHECK(chi2_sf(6.635, 1) == Approx(0.01).epsilon(1e-3));
  CHECK(chi2_sf(23.209, 10) == Approx(0.01).epsilon(1e-3));
  CHECK(chi2_sf(135.807, 100) == Approx(0.01).epsilon(2e-3));
  CHECK(chi2_sf(18.307, 10) == Approx(0.05).epsilon(1e-3));
  // Large dof: mean dof has p near 1/2 (Wilson-Hilferty: P(X > k) ~ 0.4906 at k = 400)
  CHECK(chi2_sf(400.0, 400.0) == Approx(0.4906).margin(2e-3));
  CHECK(chi2_sf(0.0, 5) == 1.0);
  // ... and inverted
  CHECK(chi2_upper_quantile(0.01, 10) == Approx(23.209).epsilon(1e-4));
  CHECK(chi2_upper_quantile(0.05, 10) == Approx(18.307).epsilon(1e-4));
  CHECK(chi2_upper_quantile(0.01, 100) == Approx(135.807).epsilon(1e-4));
  CHECK(chi2_sf(chi2_upper_quantile(1e-6, 3.0), 3.0) == Approx(1e-6).epsilon(1e-9));
}

TEST_CASE("normal quantile and Sidak level", "[bsdf][stats]") {
  CHECK(normal_upper_quantile(0.5) == Approx(0.0).margin(1e-12));
  CHECK(normal_upper_quantile(0.025) == Approx(1.959964).epsilon(1e-6));
  CHECK(normal_upper_quantile(1e-6) == Approx(4.753424).epsilon(1e-6));
  CHECK(normal_two_sided_quantile(0.05) == Approx(1.959964).epsilon(1e-6));
  CHECK(sidak_level(0.01, 1) == Approx(0.01));
  double a = sidak_level(0.01, 1000);
  CHECK(std::pow(1.0 - a, 1000.0) == Approx(0.99).epsilon(1e-12));
}

TEST_CASE("the documented Sidak family size of the fixed grid", "[bsdf][stats]") {
  // docs/brdf-tests.md states T for the four built-in BRDFs; a BRDF plugged in later adds its own
  // tests to suite_test_count() (which the tester uses) without breaking this check.
  auto builtin = [](const std::vector<double>& th) {
    return statistical_test_count<Lambert>(Lambert::test_grid(), th) + statistical_test_count<Phong>(Phong::test_grid(), th) +
           statistical_test_count<BlinnPhong>(BlinnPhong::test_grid(), th) +
           statistical_test_count<Mirror>(Mirror::test_grid(), th);
  };
  CHECK(builtin(default_thetas()) == 1352);
  CHECK(builtin(sweep_thetas()) == 3792);
  CHECK(suite_test_count() >= 1352);
}

TEST_CASE("adaptive quadrature integrates smooth, sharp and discontinuous densities", "[bsdf][stats]") {
  double err = 0.0;
  Density smooth = [](double x, double y) { return std::cos(x) * std::exp(y); };
  CHECK(integrate_rect(smooth, 0, 1, 0, 2, 1e-10) == Approx(std::sin(1.0) * (std::exp(2.0) - 1.0)).epsilon(1e-9));
  Density step = [](double x, double y) { return x + y < 1.0 ? 1.0 : 0.0; };
  CHECK(integrate_cell(step, {0.0, 0.5, 1.0}, 0.0, 1.0, 1e-5, err) == Approx(0.5).margin(2e-5));
  // A support boundary in the last 0.5% of a piece, beyond every Gauss node (Phong n = 0 at normal
  // incidence has its horizon jump there): the corner probes must find it.
  Density edge = [](double x, double) { return x < 0.995 ? 1.0 : 0.0; };
  err = 0.0;
  CHECK(integrate_cell(edge, {0.0, 1.0}, 0.0, 1.0, 1e-5, err) == Approx(0.995).margin(2e-5));
  // A lobe of width 1e-6 in a cell of width 2: the log-spaced cuts of make_histogram find it.
  double n = 1e6;
  Density lobe = [n](double s, double) { return s < 1.0 ? (n + 1.0) / (2.0 * M_PI) * std::exp(n * std::log1p(-s)) : 0.0; };
  Histogram h = make_histogram(lobe, 16, 24, 100000);
  CHECK(h.pdf_mass == Approx(1.0).margin(1e-4));
  for (double e : h.expected) CHECK(e == Approx(1.0 / (16 * 24)).margin(2e-4));
}

TEST_CASE("charts map directions to coordinates and back", "[bsdf][stats]") {
  Vec3 wo = outgoing_direction(60.0);
  for (bool half : {false, true}) {
    Chart c = Chart::make(wo, half ? Vec3(0, 0, 1) : Vec3(-wo.x, -wo.y, wo.z), half);
    for (double s : {1e-7, 0.01, 0.3, 0.9})
      for (double phi : {0.1, 2.0, 5.0}) {
        Vec3 wi;
        double jac, s2, phi2;
        if (!c.direction(s, phi, wi, jac)) continue;
        REQUIRE(c.coords(wi, s2, phi2));
        CHECK(s2 == Approx(s).epsilon(1e-4).margin(1e-9));
        CHECK(phi2 == Approx(phi).margin(1e-3));
      }
  }
}

TEST_CASE("chi-square pooling and zero-expectation bins", "[bsdf][stats]") {
  Histogram h;
  h.rings = 1;
  h.sectors = 4;
  h.s_edges = {0.0, 2.0};
  h.expected = {0.25, 0.25, 0.5, 0.0};
  h.observed = {250, 250, 500, 0};
  h.pdf_mass = 1.0;
  h.samples = 1000;
  ChiSquare c = chi_square(h);
  CHECK(c.statistic == Approx(0.0).margin(1e-12));
  CHECK(c.dof == 2);  // three bins; the empty cell and the empty rejected bin are pooled away
  h.observed = {250, 250, 400, 100};  // 100 samples where nothing is expected
  CHECK(chi_square(h).p_value < 1e-12);
}
