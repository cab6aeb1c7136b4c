// The chi-square test's pooling at few samples (src/bsdftest/histogram.cpp, chi_square): cells that
// expect fewer than 5 samples go into successive pools of >= 5, so the test keeps its degrees of
// freedom (one pool of everything had 0 dof, and any rounding gave p = 0), and it still rejects.
#include <catch2/catch.hpp>
#include "rendeq/bsdf/testing.hpp"

using namespace rendeq;
using namespace rendeq::bsdftest;

namespace {
// 16 x 24 equal cells, n samples drawn (pcg32, fixed seed) into the first `used` cells uniformly.
Histogram uniform_cells(std::uint64_t n, int used, std::uint64_t seed) {
  Histogram h;
  h.rings = 16;
  h.sectors = 24;
  h.expected.assign(384, 1.0 / 384.0);
  h.observed.assign(384, 0.0);
  h.pdf_mass = 1.0;
  h.samples = n;
  pcg32 rng(seed);
  for (std::uint64_t i = 0; i < n; ++i) h.observed[rng(std::uint32_t(used))] += 1.0;
  return h;
}
}  // namespace

TEST_CASE("chi-square at 2.6 expected samples per cell pools into bins of >= 5 and keeps its dof", "[bsdf][stats]") {
  const double level = sidak_level(kAlpha, suite_test_count());  // the suite's per-test level, ~7.4e-6
  for (std::uint64_t seed : {1, 2, 3}) {
    ChiSquare c = chi_square(uniform_cells(1000, 384, seed));
    INFO("seed " << seed << ": chi2 " << c.statistic << ", dof " << c.dof << ", p " << c.p_value);
    CHECK(c.dof == 191);  // 384 cells of 2.6 in pairs: 192 bins
    CHECK(c.pooled_cells == 384);
    CHECK(c.p_value >= level);  // the right distribution passes
  }
  // The wrong one (all samples in a quarter of the cells) is rejected at that level.
  ChiSquare bad = chi_square(uniform_cells(1000, 96, 1));
  INFO("wrong distribution: chi2 " << bad.statistic << ", dof " << bad.dof << ", p " << bad.p_value);
  CHECK(bad.p_value < level);
}

TEST_CASE("chi-square pooling keeps every sample, and an open last pool joins a bin", "[bsdf][stats]") {
  Histogram h;
  h.rings = 1;
  h.sectors = 4;
  h.expected = {0.002, 0.002, 0.496, 0.5};  // 2, 2, 496, 500 expected of 1000
  h.observed = {10, 0, 490, 500};
  h.pdf_mass = 1.0;
  h.samples = 1000;
  ChiSquare c = chi_square(h);
  // The pool {2, 2} is open at the bin expecting 496 and takes it in: bins (500: 500) and (500: 500).
  CHECK(c.dof == 1);
  CHECK(c.statistic == Approx(0.0).margin(1e-9));
  CHECK(c.pooled_cells == 3);
}
