// Each bidirectional strategy alone is unbiased (docs/bdpt.md, "Tests"): rendered by itself with
// weight 1 (Alone<s, t>, bdpt_variants.hpp), every strategy (s, t) with s + t = k + 2 estimates the
// same image, the light carried by paths of exactly k + 1 segments (max_depth = k keeps none
// longer; a strategy alone has none shorter). MIS weights summing to 1 (test_bdpt.cpp) and every
// strategy unbiased together make the combination unbiased [Veach 1997, sec. 9.2.2, 10.3].
// Each strategy is compared with NEE (s = 1) of the same length by a Welch t-test per block and
// channel on replica means (bdpt_support.hpp), overall level 0.01 with a Bonferroni correction over
// every block, channel and strategy of the test case.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include "bdpt_support.hpp"
#include "bdpt_variants.hpp"
#include "rendeq/integrators/bdpt.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {

std::unique_ptr<Scene> cornell_box(int w, int h) {
  std::ifstream f(source_path("scenes/cornell-box.json"));
  std::stringstream ss;
  ss << f.rdbuf();
  auto scene = load_scene_from_string(ss.str(), "cornell-box.json");
  scene->camera.width = w, scene->camera.height = h;
  scene->camera.finalize();
  return scene;
}

RenderSettings alone(int s, int t, int spp, std::uint64_t seed) {
  RenderSettings st;
  st.integrator = IntegratorKind::kBdpt;
  st.spp = spp, st.seed = seed, st.threads = 2;
  st.max_depth = s + t - 2;
  return st;
}
// The kernel of strategy (s, t) alone (bdpt_variants.hpp), for the strategies the cases use.
PathKernel alone_kernel(int s, int t) {
  switch (s * 10 + t) {
    case 12: return bdpt_variant<Alone<1, 2>>();
    case 13: return bdpt_variant<Alone<1, 3>>();
    case 3: return bdpt_variant<Alone<0, 3>>();
    case 4: return bdpt_variant<Alone<0, 4>>();
    case 21: return bdpt_variant<Alone<2, 1>>();
    case 22: return bdpt_variant<Alone<2, 2>>();
    case 31: return bdpt_variant<Alone<3, 1>>();
    default: throw std::logic_error("no kernel for that strategy alone");
  }
}

struct Case {
  int s, t, spp;
};
// Paths of 2 segments (direct light) and 3 segments (one bounce). BSDF sampling alone (s = 0) hits
// the small light rarely and light tracing (t = 1) splats sparsely: they get more samples.
const Case kCases[] = {{0, 3, 256}, {2, 1, 64}, {0, 4, 256}, {2, 2, 64}, {3, 1, 64}};

}  // namespace

TEST_CASE("each bdpt strategy alone estimates the same image as NEE of the same length", "[bdpt][strategies]") {
  auto scene = cornell_box(16, 16);
  const int R = 6, block = 8;
  const std::size_t tests = std::size(kCases) * 4 * 3;  // strategies x blocks x channels
  const double level = 0.01 / double(tests);
  for (const Case& c : kCases) {
    const int k = c.s + c.t - 2;
    const ReplicaBlocks nee = replica_blocks(*scene, alone(1, k + 1, 64, 500 + k), R, block, alone_kernel(1, k + 1));
    const ReplicaBlocks one = replica_blocks(*scene, alone(c.s, c.t, c.spp, 600 + c.s), R, block, alone_kernel(c.s, c.t));
    const WelchResult w = welch_blocks(one, nee);
    INFO("strategy (" << c.s << ", " << c.t << ") vs (1, " << k + 1 << "): smallest p " << w.p_min << " (t " << w.t
                      << ", block*3+c " << w.where << ") of " << w.tests << ", level " << level);
    CHECK(w.p_min > level);
    // Not an empty comparison: both carry light.
    double sum = 0;
    for (double m : one.mean) sum += m;
    CHECK(sum > 0);
  }
}

TEST_CASE("a strategy alone catches the broken connection cosine and camera Jacobian", "[bdpt][strategies][broken]") {
  // The broken variants touch one kind of strategy each: (2, 2) joins two subpaths, (3, 1) reaches
  // the camera. Alone, each is wrong outright (not just mis-weighted), at the same level as above.
  auto scene = cornell_box(16, 16);
  const std::size_t tests = 2 * 4 * 3;
  const ReplicaBlocks nee = replica_blocks(*scene, alone(1, 3, 64, 502), 6, 8, alone_kernel(1, 3));
  const ReplicaBlocks join =
      replica_blocks(*scene, alone(2, 2, 64, 602), 6, 8, bdpt_variant<Alone<2, 2, NoConnectionCosine>>());
  const ReplicaBlocks cam = replica_blocks(*scene, alone(3, 1, 64, 603), 6, 8, bdpt_variant<Alone<3, 1, NoCameraJacobian>>());
  const WelchResult wj = welch_blocks(join, nee), wc = welch_blocks(cam, nee);
  INFO("no connection cosine: p " << wj.p_min << "; no camera Jacobian: p " << wc.p_min);
  CHECK(wj.p_min < 0.01 / double(tests));
  CHECK(wc.p_min < 0.01 / double(tests));
}
