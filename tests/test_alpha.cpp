// Alpha masks on every ray (docs/textures.md, "Alpha masks"): a masked quad between a light and a floor
// passes the open fraction of the light under path, direct, bdpt and lighttrace; camera and shadow rays
// see the same cut-outs; the stochastic test is deterministic. Statistical comparisons: Welch's t per
// block and channel on replica means (bdpt_support.hpp), family-wise level 1 %, Bonferroni over every
// block and channel of the test case; the broken variant (shadow rays ignore masks: the meshes'
// Embree geometry without its occlusion filter, break_shadow_masks below) must be caught at the same level.
#include <catch2/catch.hpp>
#include <cstring>
#include <regex>
#include "bdpt_support.hpp"
#include "rendeq/integrators/effects.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {

// A floor (albedo 0.5, 2 x 2) at z = 0 seen from z = 0.5 below a quad light (2 x 2) at z = 2 (radiance
// L, facing down); at z = 1 between them, a black 3 x 3 quad with alpha `mask` (none: no quad). Every other surface is
// black, so the image is the floor's direct light through the mask.
std::string mask_scene(const std::string& mask, double L) {
  std::string shapes = R"({"type": "quad", "vertices": [[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]], "material": "floor"},
      {"type": "quad", "vertices": [[-1,-1,2],[-1,1,2],[1,1,2],[1,-1,2]], "material": "black",
       "emission": {"radiance": [)" + std::to_string(L) + "," + std::to_string(L) + "," + std::to_string(L) + "]}}";
  std::string materials = R"("floor": {"type": "lambert", "albedo": 0.5}, "black": {"type": "lambert", "albedo": 0})";
  if (!mask.empty()) {
    shapes += R"(, {"type": "quad", "vertices": [[-1.5,-1.5,1],[1.5,-1.5,1],[1.5,1.5,1],[-1.5,1.5,1]], "material": "mask"})";
    materials += R"(, "mask": {"type": "lambert", "albedo": 0, "alpha": )" + mask + "}";
  }
  return R"({"camera": {"position": [0,0,0.5], "look_at": [0,0,0], "fov": 90, "resolution": [16,16]},
    "materials": {)" + materials + R"(}, "shapes": [)" + shapes + "]}";
}
// Checker cells of 3/150 = 0.02 (open where alpha b = 1): the cosine-weighted open fraction seen from
// the floor is 1/2 up to O(cell^2) (a linear weight cancels over each 2 x 2 period), ~1e-4.
const char* kChecker = R"({"checker": {"a": 0, "b": 1}, "scale": [150, 150]})";

// The broken variant, built here: the committed scene's triangle geometries lose their occlusion
// filter (scene/alpha.hpp, set_alpha_filters), so shadow rays stop at every masked triangle.
void break_shadow_masks(Scene& s) {
  for (unsigned id = 0; id < s.geoms().size(); ++id) {
    if (s.geoms()[id].kind != GeomRef::Kind::kMesh) continue;
    RTCGeometry g = rtcGetGeometry(s.rtc(), id);
    rtcSetGeometryOccludedFilterFunction(g, nullptr);
    rtcCommitGeometry(g);
  }
  rtcCommitScene(s.rtc());
}

RenderSettings settings(IntegratorKind k, int spp, std::uint64_t seed) {
  RenderSettings st;
  st.integrator = k, st.spp = spp, st.seed = seed, st.threads = 2, st.sampler = SamplerKind::kIndependent;
  return st;
}

}  // namespace

TEST_CASE("an alpha mask in front of a light passes its open fraction under path, direct, bdpt and lighttrace",
          "[alpha][bdpt]") {
  // Two masks: the checker (open fraction 1/2) and a constant alpha 0.25 (open 0.75 by the stochastic
  // test), each against the unmasked light at that fraction of the radiance (path). 16 blocks x 3
  // channels per comparison, 8 comparisons and the broken one: Bonferroni 1 % / 432.
  const double level = 0.01 / (9 * 48);
  struct Case {
    const char* mask;
    double open;
  };
  std::uint64_t seed = 100;
  for (const Case& c : {Case{kChecker, 0.5}, Case{"0.25", 0.75}}) {
    auto masked = load_scene_from_string(mask_scene(c.mask, 4.0), "test-scene.json");
    auto open = load_scene_from_string(mask_scene("", 4.0 * c.open), "test-scene.json");
    const ReplicaBlocks ref = replica_blocks(*open, settings(IntegratorKind::kPath, 16, ++seed), 4, 4);
    for (IntegratorKind k : {IntegratorKind::kPath, IntegratorKind::kDirect, IntegratorKind::kBdpt, IntegratorKind::kLightTrace}) {
      const int spp = k == IntegratorKind::kLightTrace ? 64 : 16;
      const WelchResult w = welch_blocks(ref, replica_blocks(*masked, settings(k, spp, ++seed), 4, 4));
      INFO("mask " << c.mask << ", " << enum_name(k) << ": p " << w.p_min << " (t " << w.t << ", " << w.tests
                   << " tests), level " << level);
      CHECK(w.tests == 48);
      CHECK(w.p_min > level);
    }
    if (c.open != 0.5) continue;
    // The broken case: shadow rays ignore the mask (NEE sees the whole light, BSDF rays the mask).
    break_shadow_masks(*masked);
    const WelchResult w = welch_blocks(ref, replica_blocks(*masked, settings(IntegratorKind::kPath, 16, ++seed), 4, 4));
    INFO("shadow rays without the mask: p " << w.p_min << " (t " << w.t << "), level " << level);
    CHECK(w.p_min < level);
  }
}

namespace {
// An orthographic view of a checker-masked quad (albedo 0.8) at z = 0.5 over a floor (albedo 0.2) at
// z = 0, a directional light straight down (E = 2), direct light only (max depth 1): a pixel sees
// the quad lit (0.8 E/pi) or, through an open cell, the floor lit through it (0.2 E/pi). The cells
// (scale 4 on [-1, 1]^2: 1/2 wide) fall on pixel edges.
const char* kMaskedOver = R"({"camera": {"type": "orthographic", "position": [0,0,5], "look_at": [0,0,0], "height": 2, "resolution": [16,16]},
    "materials": {"floor": {"type": "lambert", "albedo": 0.2},
                  "mask": {"type": "lambert", "albedo": 0.8, "alpha": {"checker": {"a": 0, "b": 1}, "scale": [4, 4]}}},
    "shapes": [{"type": "quad", "vertices": [[-2,-2,0],[2,-2,0],[2,2,0],[-2,2,0]], "material": "floor"},
               {"type": "quad", "vertices": [[-1,-1,0.5],[1,-1,0.5],[1,1,0.5],[-1,1,0.5]], "material": "mask"}],
    "lights": [{"type": "directional", "direction": [0,0,-1], "irradiance": 2}]})";

// Counts the pixels at 0.8 E/pi and at 0.2 E/pi (relative 1e-5); `bad`: pixels of neither value.
std::pair<int, int> mask_pixels(const Image& img, int& bad) {
  const double hi = 0.8 * 2 / M_PI, lo = 0.2 * 2 / M_PI;
  int nh = 0, nl = 0;
  bad = 0;
  for (const Color& c : img.px) {
    if (std::fabs(c.x - hi) < 1e-5 * hi) ++nh;
    else if (std::fabs(c.x - lo) < 1e-5 * lo) ++nl;
    else ++bad;
  }
  return {nh, nl};
}
}  // namespace

TEST_CASE("camera and shadow rays see the same cut-outs (exact), a shadow ray ignoring the mask is caught",
          "[alpha]") {
  auto s = load_scene_from_string(kMaskedOver, "test-scene.json");
  for (IntegratorKind k : {IntegratorKind::kPath, IntegratorKind::kDirect, IntegratorKind::kBdpt, IntegratorKind::kLocal}) {
    RenderSettings st = settings(k, 4, 3);
    st.max_depth = 1;
    int bad = 0;
    const auto [nh, nl] = mask_pixels(render(*s, st).image, bad);
    INFO(enum_name(k) << ": quad " << nh << ", floor " << nl << ", neither " << bad);
    CHECK(bad == 0);
    CHECK(nh == 128);  // half the pixels see the quad, half the floor through it
    CHECK(nl == 128);
  }
  // The broken case: shadow rays from the floor meet the quad as if it were opaque: the floor is dark.
  break_shadow_masks(*s);
  RenderSettings st = settings(IntegratorKind::kPath, 4, 3);
  st.max_depth = 1;
  int bad = 0;
  const auto [nh, nl] = mask_pixels(render(*s, st).image, bad);
  CHECK(nh == 128);
  CHECK(nl == 0);
  CHECK(bad == 128);
}

TEST_CASE("alpha masks: bit-identical for 1 and 2 threads (path, bdpt), on spheres and instances", "[alpha][determinism]") {
  // A constant alpha 0.5 (the stochastic test on every ray) on a sphere, a box and an instance of it.
  auto s = load_scene_from_string(R"({"camera": {"position": [0,1,4], "look_at": [0,0.3,0], "fov": 40, "resolution": [16,16]},
      "materials": {"half": {"type": "lambert", "albedo": 0.7, "alpha": 0.5}, "white": {"type": "lambert", "albedo": 0.6}},
      "shapes": [{"type": "quad", "vertices": [[-3,0,3],[3,0,3],[3,0,-3],[-3,0,-3]], "material": "white"},
                 {"type": "sphere", "center": [-0.6,0.4,0], "radius": 0.4, "material": "half"},
                 {"type": "box", "name": "b", "material": "half", "transform": {"scale": 0.5, "translate": [0.6,0.25,0]}},
                 {"type": "instance", "of": "b", "transform": {"translate": [0, 0, -1]}},
                 {"type": "quad", "emission": {"radiance": [5,5,5]}, "vertices": [[-0.5,2.5,-0.5],[0.5,2.5,-0.5],[0.5,2.5,0.5],[-0.5,2.5,0.5]]}]})",
                                  "test-scene.json");
  for (IntegratorKind k : {IntegratorKind::kPath, IntegratorKind::kBdpt}) {
    RenderSettings st = settings(k, 8, 5);
    st.threads = 1;
    const RenderResult a = render(*s, st);
    st.threads = 2;
    const RenderResult b = render(*s, st);
    INFO(enum_name(k));
    CHECK(std::memcmp(a.image.px.data(), b.image.px.data(), a.image.px.size() * sizeof(Color)) == 0);
  }
  // The plan keeps shadow rays for one convex solid with a mask (light reaches its inside).
  auto box = load_scene_from_string(R"({"camera": {"position": [0,1,4], "look_at": [0,0,0], "resolution": [8,8]},
      "materials": {"half": {"type": "lambert", "alpha": 0.5}},
      "shapes": [{"type": "box", "material": "half"}], "lights": [{"type": "point", "position": [2,2,2], "intensity": 5}]})",
                                    "test-scene.json");
  bool on = false;
  for (const EffectRule& r : plan_effects(*box, Estimator::kMis, -1, EffectLimits{}).rules)
    if (r.name == "shadow rays") on = r.decision == "on" && r.reason.find("alpha") != std::string::npos;
  CHECK(on);
}
