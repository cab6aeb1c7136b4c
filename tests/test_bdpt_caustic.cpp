// bdpt's caustic split (docs/bdpt.md, "The estimator"): a caustic seen through a mirror (camera,
// mirror, diffuse floor, mirror, light) has every edge at a delta vertex, so only s = 0 samples it,
// and bdpt averages the camera subpath's estimate with kCausticProbes more BSDF samples of the floor
// vertex (split_caustic, src/integrators/bdpt.cpp). Statistical comparisons: Welch's t per block and
// channel on replica means (bdpt_support.hpp), family-wise level 1 %, Bonferroni over every block and
// channel of the test case; the broken variant (the mean without the sample's own estimate,
// BdptBroken::kSplitMean, 9/8 too bright) must be caught at the same level.
#include <catch2/catch.hpp>
#include "bdpt_support.hpp"
#include "rendeq/integrators/bdpt.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {

// A Lambert floor (albedo 0.8) under a mirror ceiling at height 2 (reflectance 0.9); a quad light at
// height 1 that emits upwards only, so the floor is lit through the mirror alone; the camera at
// height 0.2 looks up at the ceiling and sees the floor in it, never the light (the light is at
// x >= 1.5, the reflected view reaches |x| <= 1.02 at its height). Depth 3: exactly the paths camera,
// mirror, floor, mirror, light; path reaches them by BSDF sampling at the floor (its NEE sees the
// light's back), bdpt by s = 0 with the probes.
const char* kCausticInMirror = R"({
  "camera": {"position": [0, 0.2, 0], "look_at": [0, 2, 0], "up": [0, 0, 1], "fov": 40, "resolution": [32, 32]},
  "materials": {"floor": {"type": "lambert", "albedo": 0.8}, "mirror": {"type": "mirror", "reflectance": 0.9},
                "black": {"type": "lambert", "albedo": 0}},
  "shapes": [{"type": "quad", "vertices": [[-10,0,-10],[-10,0,10],[10,0,10],[10,0,-10]], "material": "floor"},
             {"type": "quad", "vertices": [[-10,2,-10],[10,2,-10],[10,2,10],[-10,2,10]], "material": "mirror"},
             {"type": "quad", "vertices": [[1.5,1,-1],[1.5,1,1],[3.5,1,1],[3.5,1,-1]], "material": "black",
              "emission": {"radiance": 4}}]})";

}  // namespace

TEST_CASE("bdpt's caustic split: a caustic seen in a mirror agrees with path, the split's mean without its own "
          "estimate is caught",
          "[bdpt][caustic]") {
  auto s = load_scene_from_string(kCausticInMirror, "caustic-in-mirror.json");
  RenderSettings st;
  st.threads = 2, st.max_depth = 3;
  st.spp = 512, st.seed = 61;
  const ReplicaBlocks path = replica_blocks(*s, st, 4, 8);
  st.integrator = IntegratorKind::kBdpt, st.spp = 64, st.seed = 62;
  const ReplicaBlocks bdpt = replica_blocks(*s, st, 4, 8);
  st.bdpt_broken = BdptBroken::kSplitMean, st.seed = 63;
  const ReplicaBlocks broken = replica_blocks(*s, st, 4, 8);
  const WelchResult wb = welch_blocks(path, bdpt), wx = welch_blocks(path, broken);
  const double level = 0.01 / double(wb.tests + wx.tests);
  double se_path = 0, se_bdpt = 0;
  for (std::size_t j = 0; j < path.se.size(); ++j) se_path += path.se[j], se_bdpt += bdpt.se[j];
  INFO("bdpt p " << wb.p_min << " (t " << wb.t << "), broken p " << wx.p_min << " (t " << wx.t << "), " << wb.tests
                 << " tests each, level " << level << "; mean standard error path " << se_path / double(path.se.size())
                 << " (512 spp), bdpt " << se_bdpt / double(bdpt.se.size()) << " (64 spp)");
  CHECK(wb.tests == 48);  // 4 x 4 blocks x 3 channels, none black
  CHECK(wb.p_min > level);
  CHECK(wx.p_min < level);  // the broken case is caught
}
