// Adaptive sample allocation (integrators/adaptive.hpp): the sample map's counts, the allocation
// from the pilot, determinism, and the CLI's refusals. Unbiasedness and the honesty of the error
// estimate are tested against the references in test_reference.cpp.
#include <catch2/catch.hpp>
#include <cstring>
#include "cli_support.hpp"
#include "rendeq/integrators/adaptive.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {
// A pilot film of n samples per pixel, every sample `v`, except `extra` samples of value `hot`
// added to pixel `hot_pixel`.
Film pilot_film(int w, int h, int n, float v, std::size_t hot_pixel, int extra, float hot) {
  Film f(w, h);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const int k = i == hot_pixel ? extra : 0;
    for (int s = 0; s < n; ++s) f.add(i, Color(s < k ? hot : v), std::uint64_t(s));
  }
  return f;
}
}  // namespace

TEST_CASE("sample map: counts are monotone, at least one, and any split renders each sample once", "[adaptive][sanitize]") {
  SampleMap m({256, 179, 1000, 4096});  // rates 1, 0.7, 3.9, 16
  for (std::size_t p = 0; p < m.size(); ++p) {
    CHECK(m.count(p, 0) == 0);
    CHECK(m.count(p, 1) >= 1);
    for (std::uint64_t v = 1; v < 300; ++v) CHECK(m.count(p, v) >= m.count(p, v - 1));
    CHECK(m.count(p, 256) == std::uint32_t(std::llround(m.rate(p) * 256)));
  }
  // Passes [0, 3), [3, 10), [10, 64) cover [0, count(64)) of every pixel without gap or overlap.
  for (std::size_t p = 0; p < m.size(); ++p) {
    std::uint32_t covered = 0;
    const std::uint64_t cuts[] = {0, 3, 10, 64};
    for (int k = 0; k < 3; ++k) {
      CHECK(m.count(p, cuts[k]) == covered);
      covered = m.count(p, cuts[k + 1]);
    }
    CHECK(covered == m.count(p, 64));
  }
}

TEST_CASE("allocation: more samples where the pilot varies, its neighbours too, mean rate 1", "[adaptive][sanitize]") {
  const int W = 9, H = 7;
  const std::size_t hot = 3 * W + 4;
  // Pixel (4, 3) is half 0 and half 10 in both pilot halves: the only one that varies.
  Film a = pilot_film(W, H, 4, 0.f, hot, 2, 10.f), b = a;
  SampleMap m = allocate_samples(a, b, 4);
  double sum = 0;
  for (std::size_t i = 0; i < m.size(); ++i) sum += m.rate(i);
  CHECK(sum / double(m.size()) == Approx(1.0).epsilon(0.01));
  // Neyman allocation over the 9 dilated pixels: 0.7 + 0.3 * 63 / 9.
  CHECK(m.rate(hot) == Approx(kUniformShare + (1 - kUniformShare) * 63.0 / 9.0).epsilon(0.01));
  CHECK(m.rate(hot + 1) == Approx(m.rate(hot)));                // the 3x3 neighbourhood: dilated
  CHECK(m.rate(hot + W + 1) == Approx(m.rate(hot)));
  CHECK(m.rate(0) == Approx(kUniformShare).epsilon(0.01));       // the uniform floor
  // A firefly in one half only (a rare path, not a hard pixel) does not attract samples.
  Film quiet = pilot_film(W, H, 4, 0.f, hot, 0, 0.f);
  SampleMap q = allocate_samples(a, quiet, 4);
  for (std::size_t i = 0; i < q.size(); ++i) CHECK(q.rate(i) == Approx(1.0));
  // In a big image the same pixel's share would be 54: capped.
  Film big = pilot_film(40, 40, 4, 0.f, 20 * 40 + 20, 2, 10.f);
  CHECK(allocate_samples(big, big, 4).rate(20 * 40 + 20) == Approx(kMaxRate).epsilon(0.01));
  // Nothing varies anywhere: uniform.
  SampleMap u = allocate_samples(quiet, quiet, 4);
  CHECK(u.rate(hot) == Approx(1.0));
}

TEST_CASE("adaptive: bit-identical for 1 and 2 threads, seeded, unlike the uniform render", "[adaptive][determinism][render]") {
  auto scene = load_scene(source_path("scenes/cornell-box.json"), {std::make_pair(48, 48)});
  RenderSettings st;
  st.spp = 16;
  st.seed = 42;
  st.adaptive = true;
  st.threads = 1;
  RenderResult a = render(*scene, st);
  st.threads = 2;
  RenderResult b = render(*scene, st);
  REQUIRE(a.pixel_spp.size() == a.image.px.size());
  CHECK(a.pixel_spp == b.pixel_spp);
  CHECK(std::memcmp(a.image.px.data(), b.image.px.data(), a.image.px.size() * sizeof(Color)) == 0);
  CHECK(std::memcmp(a.variance.px.data(), b.variance.px.data(), a.variance.px.size() * sizeof(Color)) == 0);
  // The pixels really get different counts, more on the light's edge than the mean.
  CHECK(a.stats.max_pixel_spp > 2 * 16);
  CHECK(a.stats.min_pixel_spp < 16);
  CHECK(a.stats.pilot_spp == kPilotSpp);
  std::uint64_t total = std::uint64_t(48) * 48 * kPilotSpp;
  for (auto n : a.pixel_spp) total += n;
  CHECK(a.stats.paths == total);
  st.adaptive = false;
  RenderResult c = render(*scene, st);
  CHECK(c.pixel_spp.empty());
  CHECK(std::memcmp(a.image.px.data(), c.image.px.data(), a.image.px.size() * sizeof(Color)) != 0);
}

TEST_CASE("adaptive: refused with sample ranges, checkpoints and resume, the local models take it", "[adaptive][cli]") {
  rendeq::testing::TempDir t("adaptive");
  const std::string bin = RENDEQ_BINARY, scene = source_path("scenes/cornell-box.json");
  const char* extra[] = {"--samples 0:8", "--checkpoint ck.partial", "--resume ck.partial"};
  for (const char* e : extra) {
    std::string out;
    int rc = rendeq::testing::run_command("cd '" + t.dir.string() + "' && " + bin + " render '" + scene +
                                              "' -q --resolution 16x16 --spp 4 --adaptive -o a.exr " + e,
                                          &out);
    INFO(e << ": " << out);
    CHECK(rc == 2);  // a usage error
    CHECK(out.find("--adaptive") != std::string::npos);
    CHECK(t.files().empty());
  }
  std::string out;
  int rc = rendeq::testing::run_command("cd '" + t.dir.string() + "' && " + bin + " render '" + scene +
                                            "' -q --resolution 16x16 --spp 4 --adaptive -o a.exr --stats s.json",
                                        &out);
  INFO(out);
  REQUIRE(rc == 0);
  const std::string js = rendeq::testing::read_text(t.path("s.json"));
  CHECK(js.find("\"pilot_spp\": 8") != std::string::npos);
  rc = rendeq::testing::run_command("cd '" + t.dir.string() + "' && " + bin + " render '" + scene +
                                        "' -q --resolution 16x16 --spp 4 --adaptive --integrator local -o l.exr",
                                    &out);
  CHECK(rc == 0);
}

TEST_CASE("converge --samplers sobol+adaptive adds an adaptive series, an unknown variant is refused", "[adaptive][converge][cli]") {
  rendeq::testing::TempDir t("adaptive-converge");
  const std::string bin = RENDEQ_BINARY, scene = source_path("scenes/cornell-box.json");
  const std::string base = "cd '" + t.dir.string() + "' && " + bin + " converge '" + scene +
                           "' -o out --resolution 16x16 --max-spp 2 --max-time 0.05 --ref-spp 16 --estimators mis --no-local";
  std::string out;
  int rc = rendeq::testing::run_command(base + " --samplers sobol,sobol+adaptive", &out);
  INFO(out);
  REQUIRE(rc == 0);
  const std::string csv = rendeq::testing::read_text(t.path("out/convergence.csv"));
  CHECK(csv.find("\nmis/sobol+adaptive,mis,sobol+adaptive,1,") != std::string::npos);
  CHECK(csv.find("\nmis/sobol,mis,sobol,1,") != std::string::npos);
  rc = rendeq::testing::run_command(base + " --samplers sobol+fast", &out);
  CHECK(rc == 2);
  CHECK(out.find("unknown sampler 'sobol+fast'") != std::string::npos);
}
