// Progressive rendering: the film's exact sums, --time, --target-error.
#include <catch2/catch.hpp>
#include <cstring>
#include <random>
#include <filesystem>
#include <map>
#include "rendeq/io/output.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;

TEST_CASE("film sums are exact: any order or split of samples gives identical bits", "[film]") {
  std::mt19937 gen(1);
  std::lognormal_distribution<float> d(0.f, 3.f);
  std::vector<Color> samples(1000);
  for (auto& s : samples) s = Color(d(gen), d(gen), d(gen) * 1e-6f);
  Film a(1, 1), b(1, 1), c(1, 1);
  for (std::size_t i = 0; i < samples.size(); ++i) a.add(0, samples[i], i);
  for (std::size_t i = samples.size(); i-- > 0;) b.add(0, samples[i], i);
  // Two "partial renders" merged by integer addition.
  Film c1(1, 1), c2(1, 1);
  for (std::size_t i = 0; i < 333; ++i) c1.add(0, samples[i], i);
  for (std::size_t i = 333; i < samples.size(); ++i) c2.add(0, samples[i], i);
  c.add_sums(c1);
  c.add_sums(c2);
  CHECK(std::memcmp(&a.sums(0), &c.sums(0), sizeof(PixelSums)) == 0);
  Image ma = a.mean(1000), mb = b.mean(1000), mc = c.mean(1000);
  CHECK(std::memcmp(&ma.px[0], &mb.px[0], sizeof(Color)) == 0);
  CHECK(std::memcmp(&ma.px[0], &mc.px[0], sizeof(Color)) == 0);
  // And the mean is right to float precision.
  double ref = 0;
  for (auto& s : samples) ref += s.x;
  CHECK(ma.px[0].x == Approx(ref / 1000).epsilon(1e-6));
}

TEST_CASE("a time budget stops after at least one pass and records the spp reached", "[progressive]") {
  auto scene = load_scene(source_path("scenes/cornell-box.json"), {std::make_pair(32, 32)});
  RenderSettings st;
  st.spp = 0;
  st.time_budget = 0.3;
  RenderResult r = render(*scene, st);
  CHECK(r.stats.spp >= 1);
  CHECK(r.stats.passes >= 1);
  CHECK(r.stats.stop_reason == "time");
  CHECK(r.stats.paths == 32ull * 32ull * std::uint64_t(r.stats.spp));
  // A budget shorter than one sample still renders one pass.
  st.time_budget = 1e-9;
  RenderResult one = render(*scene, st);
  CHECK(one.stats.spp == 1);
}

TEST_CASE("a target error is reached: the error it promised, measured against a reference", "[progressive]") {
  auto scene = load_scene(source_path("scenes/cornell-box.json"), {std::make_pair(16, 16)});
  RenderSettings ref_st;
  ref_st.spp = 16384;  // 16x the spp the target needs: its own noise is then small and subtracted
  ref_st.seed = 99;
  ref_st.sampler = SamplerKind::kIndependent;  // its per-sample variance is subtracted below
  RenderResult ref = render(*scene, ref_st);
  RenderSettings st;
  st.spp = 0;
  st.target_error = 0.1;
  st.seed = 1;
  // Independent samples: at 16x16 the light covers one or two pixels, which carry most of sobol's
  // error, so its two-replica estimate has few effective degrees of freedom here (measured 0.034
  // against 0.052 estimated at 512 spp in one run). Sobol's honesty is tested on the shipped scenes
  // at 16, 64 and 256 spp (test_reference.cpp).
  st.sampler = SamplerKind::kIndependent;
  RenderResult r = render(*scene, st);
  CHECK(r.stats.stop_reason == "target-error");
  CHECK(r.stats.estimated_rel_error <= 0.1);
  // Measured relative RMSE = RMSE / mean of the reference; the reference's own noise is removed.
  double se2 = 0, m = 0, vref = 0;
  for (std::size_t i = 0; i < ref.image.px.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      double d = double(r.image.px[i][c]) - ref.image.px[i][c];
      se2 += d * d;
      m += ref.image.px[i][c];
      vref += ref.variance.px[i][c];
    }
  const double n = 3.0 * ref.image.px.size();
  double measured = std::sqrt(std::max(0.0, se2 - vref) / n) / (m / n);
  INFO("spp reached " << r.stats.spp << ", estimated " << r.stats.estimated_rel_error << ", measured " << measured);
  CHECK(measured <= 0.1 * 1.5);  // the honesty bound of the estimate: a factor of 1.5
  CHECK(measured >= r.stats.estimated_rel_error / 1.5);
}

// Ctrl-C and SIGTERM during a render: tests/test_stop_resume.cpp.
