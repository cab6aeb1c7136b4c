// bdpt's splits (docs/bdpt.md, "The estimator"). The caustic split: a caustic seen through a mirror
// (camera, mirror, diffuse floor, mirror, light) has every edge at a delta vertex, so only s = 0
// samples it, and bdpt averages the camera subpath's estimate with kCausticProbes more BSDF samples of
// the floor vertex (split_caustic, src/integrators/bdpt.cpp). Statistical comparisons: Welch's t per
// block and channel on replica means (bdpt_support.hpp), family-wise level 1 %, Bonferroni over every
// block and channel of the test case; the broken variant (the mean without the sample's own estimate,
// SplitMean in bdpt_variants.hpp, 9/8 too bright) must be caught at the same level. The split mask
// (bdpt_split_mask): the pixels left out are those where the splits find nothing, so the images are
// bit-identical with and without it.
#include <catch2/catch.hpp>
#include <cstring>
#include "bdpt_support.hpp"
#include "bdpt_variants.hpp"
#include "rendeq/integrators/bdpt.hpp"
#include "rendeq/scene/intersect.hpp"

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
  st.seed = 63;
  const ReplicaBlocks broken = replica_blocks(*s, st, 4, 8, bdpt_variant<SplitMean>());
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
  // The probes pay: with 8 times fewer samples than path, bdpt's standard error is the smaller (the
  // same s = 0 estimator without them would have about sqrt(8) times path's).
  CHECK(se_bdpt < se_path);
}

namespace {

std::unique_ptr<Scene> shipped(const char* name, int res) {
  LoadOptions lo;
  lo.resolution = std::pair{res, res};
  return load_scene(source_path(std::string("scenes/") + name), lo);
}

// Whether a camera ray through film point (fx, fy) meets an emitter or a delta surface first.
bool meets_split_term(const Scene& s, float fx, float fy) {
  SurfaceHit hit;
  if (!intersect(s, s.camera.generate(fx, fy), hit)) return s.environment >= 0;
  const Material& m = s.materials[hit.material];
  return hit.light >= 0 || (std::visit([](const auto& b) { return unsigned(b.flags()); }, m.bsdf) & kSpecular);
}

}  // namespace

TEST_CASE("bdpt's split mask holds every pixel whose rays meet an emitter or a delta surface, and few more",
          "[bdpt][caustic][mask]") {
  struct Case {
    const char* scene;
    double most;  // the largest fraction of pixels it may mark
  };
  // The Cornell box: the light only (0.6 % of the image; 3.1 % at 64 x 64 with the 2 pixels around
  // it); the box with spheres: the light and the mirror sphere's screen bounds (17 %); the box with
  // glass: the light and the glass spheres (18 %); the sky: everything (an environment light).
  for (const Case& c : {Case{"cornell-box.json", 0.04}, Case{"cornell-box-spheres.json", 0.2},
                        Case{"cornell-box-glass.json", 0.3}, Case{"sky.json", 1.0}}) {
    auto s = shipped(c.scene, 64);
    const std::vector<std::uint8_t> mask = bdpt_split_mask(*s);
    REQUIRE(mask.size() == 64u * 64u);
    int marked = 0, missed = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const std::uint8_t m = mask[std::size_t(y) * 64 + std::size_t(x)];
        marked += m;
        // A 5 x 5 grid over the pixel, its edges included.
        for (int j = 0; j < 5 && !m; ++j)
          for (int i = 0; i < 5; ++i)
            if (meets_split_term(*s, float(x) + 0.25f * float(i) * 0.999f, float(y) + 0.25f * float(j) * 0.999f)) {
              ++missed;
              break;
            }
      }
    INFO(c.scene << ": " << marked << " of 4096 pixels marked, " << missed << " missed");
    CHECK(missed == 0);
    CHECK(marked > 0);
    CHECK(double(marked) <= c.most * 4096.0);
    if (s->environment >= 0) CHECK(marked == 4096);
  }
}

TEST_CASE("bdpt's split mask leaves the images bit-identical", "[bdpt][caustic][mask]") {
  for (const char* name : {"cornell-box-spheres.json", "cornell-box-glass.json"}) {
    auto s = shipped(name, 32);
    RenderSettings st;
    st.integrator = IntegratorKind::kBdpt, st.spp = 8, st.seed = 71, st.threads = 2;
    const RenderResult a = render(*s, st);
    const RenderResult b = render(*s, st, bdpt_variant<NoSplitMask>());
    INFO(name);
    CHECK(std::memcmp(a.image.px.data(), b.image.px.data(), a.image.px.size() * sizeof(Color)) == 0);
  }
}
