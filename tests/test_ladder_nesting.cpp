// The effect ladder nests (docs/effects.md, "The effect ladder"): each nested rung simulates a superset
// of the light paths of the one before, and every contribution is non-negative (radiance, BRDFs and
// cosines are), so its expected image is nowhere darker. And a restriction never biases what it keeps: at
// max depth 1 every path is direct light, so `no-*-chains` must render the unrestricted image.
//
// Statistics: independent samples (the per-pixel variance of the mean is then the sample variance / N,
// well estimated), different seeds for the two images of a comparison (independent estimates), block
// means over B x B pixels per channel, z = (a - b) / sqrt(se_a^2 + se_b^2) [Wasserman, "All of
// Statistics", sec. 10.1, the Wald test]; the family of all blocks, channels and comparisons of a test
// case is held at level kAlpha by Bonferroni [Dunn 1961]. Fixed seeds: the outcome is deterministic,
// and a failure at this level is not bad luck.
#include <catch2/catch.hpp>
#include <bit>
#include <cstring>
#include "rendeq/bsdf/list.hpp"
#include "rendeq/integrators/ladder.hpp"
#include "rendeq/math/rng.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {

constexpr double kAlpha = 1e-3;  // family-wise level of each test case
constexpr int kBlock = 4;        // block side in pixels
constexpr int kSpp = 512;

// A scene with every lobe (Lambert, Phong and Blinn-Phong kd/ks mixtures, a mirror), an area light and
// the environment light.
const char* kEnvScene = R"({
  "camera": {"position": [0, 1.5, 6], "look_at": [0, 0.5, 0], "fov": 40, "resolution": [32, 32]},
  "materials": {
    "floor": {"type": "lambert", "albedo": 0.7},
    "phong": {"type": "phong", "kd": [0.4, 0.2, 0.1], "ks": 0.5, "shininess": 20},
    "blinn": {"type": "blinn_phong", "kd": [0.1, 0.2, 0.4], "ks": 0.5, "shininess": 40},
    "mirror": {"type": "mirror", "reflectance": 0.9},
    "black": {"type": "lambert", "albedo": 0}
  },
  "shapes": [
    {"type": "quad", "vertices": [[-4, 0, -4], [-4, 0, 4], [4, 0, 4], [4, 0, -4]], "material": "floor"},
    {"type": "sphere", "center": [-1.1, 0.6, 0], "radius": 0.6, "material": "phong"},
    {"type": "sphere", "center": [0.2, 0.5, -0.6], "radius": 0.5, "material": "mirror"},
    {"type": "sphere", "center": [1.3, 0.5, 0.3], "radius": 0.5, "material": "blinn"},
    {"type": "quad", "vertices": [[-0.5, 3, -0.5], [0.5, 3, -0.5], [0.5, 3, 0.5], [-0.5, 3, 0.5]],
     "material": "black", "emission": {"radiance": [8, 6, 4]}}
  ],
  "lights": [{"type": "environment", "radiance": [0.3, 0.4, 0.6]}]
})";

struct TestScene {
  std::string name;
  std::unique_ptr<Scene> scene;
};
// The Cornell box with spheres, and the environment scene; with `close_ups` also the Cornell box seen
// close up (4 degrees) on the light's highlights on its Phong and Blinn-Phong spheres, where BSDF
// sampling carries a good part of the direct light.
std::vector<TestScene> test_scenes(bool close_ups) {
  std::vector<TestScene> s;
  LoadOptions lo;
  lo.resolution = std::make_pair(32, 32);
  const std::string cornell = source_path("scenes/cornell-box-spheres.json");
  s.push_back({"cornell-box-spheres", load_scene(cornell, lo)});
  s.push_back({"glossy-mirror-environment", load_scene_from_string(kEnvScene, "env.json")});
  if (!close_ups) return s;
  const std::pair<const char*, Vec3> highlights[] = {{"Phong", Vec3(406, 156, 200)}, {"Blinn-Phong", Vec3(161, 156, 200)}};
  for (const auto& [name, at] : highlights) {
    auto scene = load_scene(cornell, lo);
    scene->camera.look_at = at;
    scene->camera.fov_deg = 4;
    scene->camera.finalize();
    s.push_back({std::string("cornell-box-spheres, the ") + name + " highlight", std::move(scene)});
  }
  return s;
}

RenderResult render_with(const Scene& scene, const std::string& effects, std::uint64_t seed) {
  RenderSettings st;
  st.spp = kSpp;
  st.seed = seed;
  st.sampler = SamplerKind::kIndependent;
  const ParsedEffects e = parse_effects(effects);
  st.effects = e.limits;
  st.max_depth = e.max_depth.value_or(-1);
  return render(scene, st);
}

int blocks_of(const Scene& s) { return (s.camera.width / kBlock) * (s.camera.height / kBlock); }

// The most negative z of (a - b) over the blocks and channels (a block with no noise in either image
// counts as -inf if a < b there, else +inf); `where` names it.
double min_z(const RenderResult& a, const RenderResult& b, std::string& where) {
  double zmin = INFINITY;
  for (int y = 0; y + kBlock <= a.image.height; y += kBlock)
    for (int x = 0; x + kBlock <= a.image.width; x += kBlock)
      for (int c = 0; c < 3; ++c) {
        RegionStat ra = region(a, x, y, x + kBlock, y + kBlock, c), rb = region(b, x, y, x + kBlock, y + kBlock, c);
        const double se = std::sqrt(ra.se * ra.se + rb.se * rb.se), d = ra.mean - rb.mean;
        const double z = se > 0 ? d / se : (d < 0 ? -INFINITY : INFINITY);
        if (z < zmin) {
          zmin = z;
          where = "block (" + std::to_string(x) + "," + std::to_string(y) + ") channel " + std::to_string(c) +
                  ": " + std::to_string(ra.mean) + " vs " + std::to_string(rb.mean) + " (se " + std::to_string(se) +
                  ")";
        }
      }
  return zmin;
}

}  // namespace

TEST_CASE("ladder: every nested rung is, per block, at least as bright as the one before", "[ladder]") {
  std::vector<const LadderRung*> nested;
  for (const LadderRung& r : ladder_rungs())
    if (r.nested) nested.push_back(&r);
  REQUIRE(nested.size() >= 3);  // direct, one-bounce, full
  CHECK(nested.back()->effects.empty());  // the last is the full transport
  auto scenes = test_scenes(false);
  double tests = 0;
  for (const auto& s : scenes) tests += double(blocks_of(*s.scene)) * 3 * double(nested.size() - 1);
  const double zcrit = z_threshold(2 * kAlpha / tests);  // one-sided at kAlpha / tests each
  for (const auto& s : scenes) {
    std::uint64_t seed = 11;
    RenderResult prev = render_with(*s.scene, nested[0]->effects, seed);
    for (std::size_t i = 1; i < nested.size(); ++i) {
      RenderResult next = render_with(*s.scene, nested[i]->effects, ++seed);
      std::string where;
      const double z = min_z(next, prev, where);
      INFO(s.name << ": " << nested[i]->id << " against " << nested[i - 1]->id << ", lowest z " << z << " at "
                  << where << "; threshold -" << zcrit);
      CHECK(z > -zcrit);
      prev = std::move(next);
    }
  }
}

TEST_CASE("ladder: at max depth 1 a restricted continuation renders the unrestricted image", "[ladder]") {
  const std::vector<std::string> restrictions = {"no-glossy-chains", "no-specular-chains", "no-diffuse-chains",
                                                 "no-diffuse-chains,no-glossy-chains,no-specular-chains"};
  auto scenes = test_scenes(true);
  double tests = 0;
  for (const auto& s : scenes) tests += double(blocks_of(*s.scene)) * 3 * double(restrictions.size());
  const double zcrit = z_threshold(kAlpha / tests);  // two-sided at kAlpha / tests each
  for (const auto& s : scenes) {
    RenderResult full = render_with(*s.scene, "max-depth=1", 21);
    for (const std::string& r : restrictions) {
      RenderResult cut = render_with(*s.scene, "max-depth=1," + r, 22);
      std::string lo, hi;
      const double zlo = min_z(cut, full, lo), zhi = -min_z(full, cut, hi);
      INFO(s.name << ": " << r << " against unrestricted, z in [" << zlo << ", " << zhi << "], lowest at " << lo
                  << ", highest at " << hi << "; threshold " << zcrit);
      CHECK(zlo > -zcrit);
      CHECK(zhi < zcrit);
    }
    // With the same seed, bit for bit: a ray sampled by a lobe that does not continue is still traced
    // with the same numbers, and at depth 1 every path ends at that ray's hit
    // (docs/effects.md, "Effect plan").
    RenderResult same = render_with(*s.scene, "max-depth=1,no-diffuse-chains,no-glossy-chains,no-specular-chains", 21);
    CHECK(std::memcmp(same.image.px.data(), full.image.px.data(), full.image.px.size() * sizeof(Color)) == 0);
  }
}

// That eval with a lobe mask splits f into the lobes' terms (what the continuation counts) is
// tested for every BRDF in tests/test_bsdf_context.cpp.
