// Oracles for glass (bsdf/dielectric.hpp) in the integrators: a glass sphere without absorption in a
// white furnace disappears (path and bdpt); a smooth slab at normal incidence transmits
// (1 - R)^2 / (1 - R^2) with its multiple reflections; a light inside a glass sphere renders the
// same by path, bdpt and light tracing (importance is not scaled by eta^2: the adjoint BSDF); glass
// seen at grazing incidence in the furnace. Each can fail: the same statistic rejects a truncated
// path, the single-pass slab value and a light path scaled by eta^2. Fixed seeds; levels stated.
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include "hard_support.hpp"
#include "rendeq/bsdf/dielectric.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {

// A furnace render against L over the pixels `use` selects: their mean within z se of L (z at 0.01
// Sidak-corrected over the 3 channels), and every 2 x 2 block of selected pixels within z_block
// se_block (Sidak over blocks and channels; a block whose se is 0 must equal L to 1e-5). Blocks, not
// pixels: a pixel's variance of the mean comes from its two replicas (Film::replica_variance), one
// degree of freedom, too few for a z-test.
struct FurnaceVerdict {
  double mean = 0.0, mean_z = 0.0, worst_block_z = 0.0;
  int blocks = 0, worst_bx = -1, worst_by = -1;
  double worst_value = 0.0, worst_se = 0.0;
};
template <class Use> FurnaceVerdict furnace_verdict(const RenderResult& r, double L, Use&& use) {
  FurnaceVerdict v;
  const int w = r.image.width, h = r.image.height;
  for (int c = 0; c < 3; ++c) {
    double sum = 0.0, var = 0.0;
    int n = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (use(x, y)) sum += r.image.at(x, y)[c] - L, var += r.variance.at(x, y)[c], ++n;
    const double se = std::sqrt(var) / n, d = std::fabs(sum / n);
    if (c == 0) v.mean = L + sum / n;
    v.mean_z = std::max(v.mean_z, d <= 1e-5 ? 0.0 : se > 0.0 ? d / se : 1e30);
    v.blocks = 0;
    for (int by = 0; by < h / 2; ++by)
      for (int bx = 0; bx < w / 2; ++bx) {
        if (!use(2 * bx, 2 * by) || !use(2 * bx + 1, 2 * by) || !use(2 * bx, 2 * by + 1) || !use(2 * bx + 1, 2 * by + 1)) continue;
        ++v.blocks;
        const RegionStat b = region(r, 2 * bx, 2 * by, 2 * bx + 2, 2 * by + 2, c);
        const double db = std::fabs(b.mean - L), z = db <= 1e-5 ? 0.0 : b.se > 0.0 ? db / b.se : 1e30;
        if (z > v.worst_block_z) v.worst_block_z = z, v.worst_bx = bx, v.worst_by = by, v.worst_value = b.mean, v.worst_se = b.se;
      }
  }
  return v;
}
std::string describe(const FurnaceVerdict& v) {
  std::ostringstream os;
  os << "mean " << v.mean << ", |z| " << v.mean_z << "; largest |z| of " << v.blocks << " blocks " << v.worst_block_z
     << " (block " << v.worst_bx << ", " << v.worst_by << " = " << v.worst_value << " +- " << v.worst_se << ")";
  return os.str();
}
bool all_pixels(int, int) { return true; }

const char* kFurnaceSphere = R"({
  "camera": {"type": "orthographic", "position": [0,0,4], "look_at": [0,0,0], "height": 2.4, "resolution": [16,16]},
  "materials": {"g": {"type": "dielectric", "ior": 1.5}},
  "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "g"}],
  "lights": [{"type": "environment", "radiance": 1}]})";

}  // namespace

TEST_CASE("furnace: a glass sphere without absorption disappears (path and bdpt)", "[oracle][render][dielectric]") {
  RenderSettings st;
  st.sampler = SamplerKind::kIndependent;
  st.spp = 64;
  st.seed = 3;
  st.integrator = GENERATE(IntegratorKind::kPath, IntegratorKind::kBdpt);
  INFO("integrator " << enum_name(st.integrator));
  const RenderResult r = render_json(kFurnaceSphere, st);
  // Pixels of 0.15 x 0.15 on the unit sphere: inside (the footprint within r 0.9) and outside (beyond
  // r 1: the environment alone, exactly L); the rim between is checked for finiteness and for no
  // energy gained only: light entering at grazing incidence meets R ~ 1 inside again and needs
  // hundreds of bounces to leave, which Russian roulette (survival <= 0.95) turns into a tail too
  // heavy for a z-test at 64 spp.
  auto radius = [](int x, int y) { return std::hypot(-1.2 + 0.15 * (x + 0.5), 1.2 - 0.15 * (y + 0.5)); };
  const double half_diagonal = 0.15 * std::sqrt(0.5);
  auto inside = [&](int x, int y) { return radius(x, y) + half_diagonal <= 0.9; };
  auto outside = [&](int x, int y) { return radius(x, y) - half_diagonal >= 1.0; };
  auto rim = [&](int x, int y) { return !inside(x, y) && !outside(x, y); };
  const FurnaceVerdict v = furnace_verdict(r, 1.0, inside);
  const double z_mean = z_threshold(sidak(0.01, 3)), z_block = z_threshold(sidak(0.01, 3 * v.blocks));
  INFO(describe(v) << "; limits " << z_mean << ", " << z_block);
  CHECK(v.mean_z < z_mean);
  CHECK(v.worst_block_z < z_block);
  CHECK(v.blocks >= 8);
  const FurnaceVerdict env = furnace_verdict(r, 1.0, outside);
  CHECK(env.mean_z == 0.0);
  const FurnaceVerdict edge = furnace_verdict(r, 1.0, rim);
  INFO("rim: " << describe(edge));
  CHECK((edge.mean <= 1.0 || edge.mean_z < z_mean));
  CHECK(r.stats.nan_samples == 0);
  // Teeth: paths cut after one bounce lose the light that leaves the sphere; the same test sees it.
  st.max_depth = 1;
  const FurnaceVerdict cut = furnace_verdict(render_json(kFurnaceSphere, st), 1.0, inside);
  CHECK(cut.mean_z > z_mean);
}

TEST_CASE("furnace: glass seen at grazing incidence (89.9 degrees): finite, no energy gained", "[oracle][render][dielectric][hard]") {
  // A closed glass slab (six quads, 100 x 100 x 0.5, outward faces: light refracted into it leaves by a
  // face, never by an open edge, which would drop the 1/eta^2 it carries inside) seen by an
  // orthographic camera theta from its top's normal, 40 away so that every camera ray starts above it.
  // At 80 degrees the furnace is exact. At 89.9 degrees R = 0.98 and what enters meets R ~ 0.98 at
  // each face inside (the same angle, by Snell), so it leaves after ~50 bounces, a tail that Russian
  // roulette (survival <= 0.95) makes too heavy for a z-test at 64 spp: there the render must be
  // finite, at least the first reflection R and not above L.
  auto scene = [](double deg) {
    const double t = deg * M_PI / 180.0;
    const std::string cam = "[0, " + std::to_string(40.0 * std::sin(t)) + ", " + std::to_string(40.0 * std::cos(t)) + "]";
    return R"({
    "camera": {"type": "orthographic", "position": )" + cam + R"(, "look_at": [0,0,0], "up": [0,0,1], "height": 0.02, "resolution": [8,8]},
    "materials": {"g": {"type": "dielectric", "ior": 2.4}},
    "shapes": [{"type": "quad", "material": "g", "vertices": [[-50,-50,0],[50,-50,0],[50,50,0],[-50,50,0]]},
               {"type": "quad", "material": "g", "vertices": [[-50,-50,-0.5],[-50,50,-0.5],[50,50,-0.5],[50,-50,-0.5]]},
               {"type": "quad", "material": "g", "vertices": [[50,-50,-0.5],[50,50,-0.5],[50,50,0],[50,-50,0]]},
               {"type": "quad", "material": "g", "vertices": [[-50,-50,-0.5],[-50,-50,0],[-50,50,0],[-50,50,-0.5]]},
               {"type": "quad", "material": "g", "vertices": [[-50,50,-0.5],[-50,50,0],[50,50,0],[50,50,-0.5]]},
               {"type": "quad", "material": "g", "vertices": [[-50,-50,-0.5],[50,-50,-0.5],[50,-50,0],[-50,-50,0]]}],
    "lights": [{"type": "environment", "radiance": 1}]})";
  };
  testing::keep_scene(nlohmann::json::parse(scene(89.9)), "glass-grazing-89.9-furnace", 8, 8);  // scenes/hard/
  RenderSettings st;
  st.sampler = SamplerKind::kIndependent;
  st.spp = 64;
  st.seed = 4;
  const RenderResult r80 = render_json(scene(80.0), st);
  const FurnaceVerdict v = furnace_verdict(r80, 1.0, all_pixels);
  INFO("80 degrees: " << describe(v));
  CHECK(v.mean_z < z_threshold(sidak(0.01, 3)));
  CHECK(v.worst_block_z < z_threshold(sidak(0.01, 3 * 16)));
  CHECK(r80.stats.nan_samples == 0);
  const RenderResult r = render_json(scene(89.9), st);
  const double R = fresnel_dielectric(std::cos(89.9 * M_PI / 180.0), 2.4);
  const RegionStat g = region(r, 0, 0, 8, 8, 0);
  const double z = z_threshold(sidak(0.01, 2));
  INFO("89.9 degrees: mean " << g.mean << " +- " << g.se << ", R " << R);
  CHECK(g.mean > R - z * g.se);
  CHECK(g.mean < 1.0 + z * g.se);
  CHECK(r.stats.nan_samples == 0);
  CHECK(r.stats.seconds < 30.0);
}

TEST_CASE("slab: a smooth dielectric slab transmits (1 - R)^2 / (1 - R^2) at normal incidence", "[oracle][render][dielectric]") {
  // Diamond (eta 2.4, R = (1.4 / 3.4)^2 = 0.1696 [Hecht, "Optics", eq. 4.47]) between an
  // orthographic camera and an area light of radiance 1 behind it; nothing in front of the slab, so
  // what the camera sees is the transmitted sum T^2 (1 + R^2 + R^4 + ...) (eta^2 cancels in and out).
  const std::string scene = R"({
    "camera": {"type": "orthographic", "position": [0,0,2], "look_at": [0,0,0], "height": 0.5, "resolution": [8,8]},
    "materials": {"g": {"type": "dielectric", "ior": 2.4}, "black": {"type": "lambert", "albedo": 0}},
    "shapes": [{"type": "quad", "material": "g", "vertices": [[-2,-2,0],[2,-2,0],[2,2,0],[-2,2,0]]},
               {"type": "quad", "material": "g", "vertices": [[-2,-2,-0.1],[-2,2,-0.1],[2,2,-0.1],[2,-2,-0.1]]},
               {"type": "quad", "material": "black", "vertices": [[-4,-4,-1],[4,-4,-1],[4,4,-1],[-4,4,-1]],
                "emission": {"radiance": 1}}]})";
  RenderSettings st;
  st.sampler = SamplerKind::kIndependent;
  st.spp = 256;
  st.seed = 6;
  const RenderResult r = render_json(scene, st);
  const double R = std::pow(1.4 / 3.4, 2.0), multiple = (1 - R) * (1 - R) / (1 - R * R), single = (1 - R) * (1 - R);
  const double z = z_threshold(sidak(0.01, 3));
  for (int c = 0; c < 3; ++c) {
    const RegionStat s = region(r, 0, 0, 8, 8, c);
    INFO("channel " << c << ": " << s.mean << " +- " << s.se << ", expected " << multiple << " (one pass: " << single << ")");
    CHECK(std::fabs(s.mean - multiple) < z * s.se);
    CHECK(std::fabs(s.mean - single) > z * s.se);  // the test tells the multiple reflections apart
  }
  CHECK(r.stats.nan_samples == 0);
}

TEST_CASE("a light inside a glass sphere: path, bdpt and light tracing agree (no eta^2 on importance)",
          "[oracle][render][dielectric][bdpt][hard]") {
  // An emitting sphere (radius 0.3) inside a glass sphere (radius 0.5, eta 1.5) over a Lambert floor;
  // the camera sees only the floor, lit through the glass (caustics: path tracing finds them by BSDF
  // sampling only). Light tracing carries importance, for which refraction is not scaled: had it
  // been scaled by eta^2 (or 1/eta^2) on leaving the glass, its image would be 2.25 times off.
  const std::string scene = R"({
    "camera": {"type": "pinhole", "position": [2.2, 1.6, 0], "look_at": [1.4, 0, 0], "up": [0,1,0], "fov": 40, "resolution": [16,16]},
    "materials": {"g": {"type": "dielectric", "ior": 1.5}, "floor": {"type": "lambert", "albedo": 0.5},
                  "black": {"type": "lambert", "albedo": 0}},
    "shapes": [{"type": "sphere", "center": [0,0.6,0], "radius": 0.5, "material": "g"},
               {"type": "sphere", "center": [0,0.6,0], "radius": 0.3, "material": "black", "emission": {"radiance": 4}},
               {"type": "quad", "material": "floor", "vertices": [[-4,0,-4],[-4,0,4],[4,0,4],[4,0,-4]]}]})";
  testing::keep_scene(nlohmann::json::parse(scene), "light-inside-glass-sphere", 16, 16);  // scenes/hard/
  auto mean_of = [](const RenderResult& r, double& se) {
    RegionStat s = region(r, 0, 0, r.image.width, r.image.height, 1);
    se = s.se;
    return s.mean;
  };
  RenderSettings st;
  st.sampler = SamplerKind::kIndependent;
  st.seed = 9;
  st.spp = 256;
  st.integrator = IntegratorKind::kPath;
  const RenderResult path = render_json(scene, st);
  st.integrator = IntegratorKind::kLightTrace;
  const RenderResult lt = render_json(scene, st);
  st.integrator = IntegratorKind::kBdpt;
  st.spp = 64;
  const RenderResult bd = render_json(scene, st);
  for (const RenderResult* r : {&path, &lt, &bd}) {
    CHECK(r->stats.nan_samples == 0);
    CHECK(r->stats.seconds < 60.0);
  }
  double se_p, se_l, se_b;
  const double mp = mean_of(path, se_p), ml = mean_of(lt, se_l), mb = mean_of(bd, se_b);
  const double z = z_threshold(sidak(0.01, 2 + 2));
  INFO("floor mean (green): path " << mp << " +- " << se_p << ", lighttrace " << ml << " +- " << se_l << ", bdpt " << mb
                                   << " +- " << se_b);
  REQUIRE(mp > 0.0);
  CHECK(std::fabs(ml - mp) < z * std::hypot(se_l, se_p));
  CHECK(std::fabs(mb - mp) < z * std::hypot(se_b, se_p));
  for (double f : {2.25, 1.0 / 2.25}) CHECK(std::fabs(f * ml - mp) > z * std::hypot(f * se_l, se_p));
  // Block by block too (4 x 4 blocks of 4 x 4 pixels).
  const double zb = z_threshold(sidak(0.01, 16 * 3 * 2));
  CHECK(test::block_z(lt, path, 4).z < zb);
  CHECK(test::block_z(bd, path, 4).z < zb);
}
