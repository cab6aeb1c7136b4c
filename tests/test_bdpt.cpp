// Bidirectional path tracing (docs/bdpt.md, "Tests"): agreement with the path tracer and with
// analytic oracles, the mirror-image oracle that only bdpt can render, broken variants caught.
// Every comparison is a Welch t-test per block and channel on replica means (bdpt_support.hpp) at
// overall level 0.01 with a Bonferroni correction over the blocks and channels of the test case.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>
#include "bdpt_support.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::unique_ptr<Scene> load_small(const std::string& json, int w, int h) {
  auto scene = load_scene_from_string(json, "test-scene.json");
  scene->camera.width = w, scene->camera.height = h;
  scene->camera.finalize();
  return scene;
}

RenderSettings settings(IntegratorKind k, int spp, std::uint64_t seed) {
  RenderSettings st;
  st.integrator = k;
  st.spp = spp;
  st.seed = seed;
  st.threads = 2;
  return st;
}

// The smallest Welch p-value between bdpt and path over the blocks, and the Bonferroni level.
std::pair<WelchResult, double> compare(const Scene& scene, int spp_bdpt, int spp_path, int R, int block,
                                       BdptBroken broken = BdptBroken::kNone) {
  RenderSettings b = settings(IntegratorKind::kBdpt, spp_bdpt, 101);
  b.bdpt_broken = broken;
  const ReplicaBlocks rb = replica_blocks(scene, b, R, block);
  const ReplicaBlocks rp = replica_blocks(scene, settings(IntegratorKind::kPath, spp_path, 202), R, block);
  const WelchResult w = welch_blocks(rb, rp);
  return {w, 0.01 / double(w.tests)};
}

const char* kFurnace = R"({
    "camera": {"position": [0,0,4], "look_at": [0,0,0], "fov": 40, "resolution": [16,16]},
    "materials": {"m": {"type": "lambert", "albedo": [0.8, 0.5, 0.2]}},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m"}],
    "lights": [{"type": "environment", "radiance": [1, 2, 0.5]}]})";
const char* kClosedSphere = R"({
    "camera": {"position": [0,0,0.2], "look_at": [0,0,-1], "fov": 60, "resolution": [8,8]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5}},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m",
                "emission": {"radiance": [1, 0.5, 2], "two_sided": true}}]})";
const char* kPointInSphere = R"({
    "camera": {"position": [0,0,0.3], "look_at": [0,0,-1], "fov": 60, "resolution": [8,8]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5}},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m"}],
    "lights": [{"type": "point", "position": [0,0,0], "intensity": 3.14159265358979}]})";

// One region (the whole image) against a known value: its t statistic's p-value.
double oracle_p(const Scene& scene, const RenderSettings& st, int R, const Color& expect, int c) {
  const ReplicaBlocks rb = replica_blocks(scene, st, R, std::max(scene.camera.width, scene.camera.height));
  return t_two_sided_p((rb.mean[std::size_t(c)] - expect[c]) / rb.se[std::size_t(c)], rb.dof);
}

}  // namespace

TEST_CASE("bdpt matches the analytic oracles: furnace, closed emitting sphere, point light in a sphere", "[bdpt][oracle]") {
  const double level = 0.01 / 9.0;  // Bonferroni over 3 scenes x 3 channels
  auto furnace = load_small(kFurnace, 16, 16);
  auto closed = load_small(kClosedSphere, 8, 8);
  auto point = load_small(kPointInSphere, 8, 8);
  for (int c = 0; c < 3; ++c) {
    // The furnace: the four central 4x4 blocks of the 16x16 image lie on the sphere (Bonferroni over them).
    const ReplicaBlocks q = replica_blocks(*furnace, settings(IntegratorKind::kBdpt, 32, 5), 4, 4);
    const Color f = Color(0.8f, 0.5f, 0.2f) * Color(1.f, 2.f, 0.5f);
    double pf = 1;
    for (int by = 1; by <= 2; ++by)
      for (int bx = 1; bx <= 2; ++bx) {
        const std::size_t j = (std::size_t(by) * q.nbx + bx) * 3 + c;
        pf = std::min(pf, 4.0 * t_two_sided_p((q.mean[j] - f[c]) / q.se[j], q.dof));
      }
    INFO("furnace channel " << c << " p " << pf);
    CHECK(pf > level);
    const double pc = oracle_p(*closed, settings(IntegratorKind::kBdpt, 64, 6), 4, Color(1.f, 0.5f, 2.f) / 0.5f, c);
    INFO("closed sphere channel " << c << " p " << pc);
    CHECK(pc > level);
    const double pp = oracle_p(*point, settings(IntegratorKind::kBdpt, 64, 7), 4, Color(1.f), c);
    INFO("point in sphere channel " << c << " p " << pp);
    CHECK(pp > level);
  }
}

TEST_CASE("bdpt and path agree on the Cornell box and the box with spheres", "[bdpt][estimators]") {
  for (const char* name : {"scenes/cornell-box.json", "scenes/cornell-box-spheres.json"}) {
    auto scene = load_small(read_text(source_path(name)), 32, 32);
    const auto [w, level] = compare(*scene, 32, 64, 8, 8);
    INFO(name << ": smallest p " << w.p_min << " (t " << w.t << ", block*3+c " << w.where << ") of " << w.tests
              << " tests, level " << level);
    CHECK(w.p_min > level);
  }
}

TEST_CASE("broken bdpt variants are caught by the agreement test", "[bdpt][broken]") {
  auto scene = load_small(read_text(source_path("scenes/cornell-box.json")), 32, 32);
  for (BdptBroken broken : {BdptBroken::kNoConnectionCosine, BdptBroken::kNoCameraJacobian}) {
    const auto [w, level] = compare(*scene, 32, 64, 8, 8, broken);
    INFO("variant " << int(broken) << ": smallest p " << w.p_min << " level " << level);
    CHECK(w.p_min < level);
  }
}
