// The effect plan: for each rule a scene that triggers it, the expected plan, and the specialised
// kernel's image equal to the general (everything-on) kernel's. Every rule here skips only work that
// provably contributes exactly zero, and random numbers have fixed slots per (pixel, sample, bounce,
// dimension), so the images must be bit-identical.
#include <catch2/catch.hpp>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include "cli_support.hpp"
#include "rendeq/io/output.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {
bool same_pixels(const Image& a, const Image& b) {
  return a.px.size() == b.px.size() && std::memcmp(a.px.data(), b.px.data(), a.px.size() * sizeof(Color)) == 0;
}
std::string decision(const EffectPlan& p, const std::string& rule) {
  std::string d = "(absent)";
  for (const auto& r : p.rules)
    if (r.name == rule) d = r.decision;  // the last decision for the rule
  return d;
}
struct Pair {
  RenderResult planned, general;
};
Pair render_both(const std::string& json, Estimator est = Estimator::kMis) {
  auto scene = load_scene_from_string(json, "effects.json");
  RenderSettings st;
  st.spp = 8;
  st.seed = 5;
  st.estimator = est;
  Pair p{render(*scene, st), {}};
  st.general_kernel = true;
  p.general = render(*scene, st);
  return p;
}
const char* kCamera = R"("camera": {"position": [0,1,6], "look_at": [0,0.5,0], "fov": 40, "resolution": [24,24]})";
}  // namespace

TEST_CASE("effect plan: nothing reflects -> depth 0, no NEE", "[effects]") {
  Pair p = render_both(std::string("{") + kCamera + R"(,
    "materials": {"black": {"type": "lambert", "albedo": 0}},
    "shapes": [{"type": "quad", "vertices": [[-3,0,-3],[-3,0,3],[3,0,3],[3,0,-3]], "material": "black"},
               {"type": "sphere", "center": [0,1,0], "radius": 0.5, "material": "black", "emission": {"radiance": 2}}],
    "lights": [{"type": "point", "position": [0,3,0], "intensity": 10}]})");
  const EffectPlan& plan = p.planned.stats.plan;
  CHECK(plan.max_depth == 0);
  CHECK_FALSE(plan.nee);
  CHECK(same_pixels(p.planned.image, p.general.image));
  CHECK(p.planned.stats.shadow_rays == 0);
  CHECK(p.general.stats.shadow_rays == 0);  // NEE at black surfaces never reaches a shadow ray either
  CHECK(p.planned.image.at(12, 10).x > 0.f);  // the emitter is seen
}

TEST_CASE("effect plan: only delta lights -> no MIS", "[effects]") {
  Pair p = render_both(std::string("{") + kCamera + R"(,
    "materials": {"w": {"type": "lambert", "albedo": 0.7}, "g": {"type": "phong", "kd": 0.3, "ks": 0.5, "shininess": 40}},
    "shapes": [{"type": "quad", "vertices": [[-3,0,-3],[-3,0,3],[3,0,3],[3,0,-3]], "material": "w"},
               {"type": "sphere", "center": [0,0.5,0], "radius": 0.5, "material": "g"}],
    "lights": [{"type": "point", "position": [1,3,2], "intensity": 10},
               {"type": "directional", "direction": [-1,-2,-1], "irradiance": 0.5}]})");
  const EffectPlan& plan = p.planned.stats.plan;
  CHECK(plan.nee);
  CHECK_FALSE(plan.mis);
  CHECK(plan.shadows);
  CHECK(decision(plan, "MIS") == "off");
  CHECK(same_pixels(p.planned.image, p.general.image));
}

TEST_CASE("effect plan: one convex solid lit from outside -> no shadow rays, depth 1", "[effects]") {
  Pair p = render_both(std::string("{") + kCamera + R"(,
    "materials": {"w": {"type": "blinn_phong", "kd": 0.5, "ks": 0.4, "shininess": 30}},
    "shapes": [{"type": "sphere", "center": [0,0.5,0], "radius": 1, "material": "w"}],
    "lights": [{"type": "point", "position": [1,3,2], "intensity": 10}, {"type": "environment", "radiance": 0.3}]})");
  const EffectPlan& plan = p.planned.stats.plan;
  CHECK_FALSE(plan.shadows);
  CHECK_FALSE(plan.shadows_possible);
  CHECK(plan.max_depth == 1);
  CHECK(p.planned.stats.shadow_rays == 0);
  CHECK(p.general.stats.shadow_rays > 0);
  CHECK(same_pixels(p.planned.image, p.general.image));

  // The same with a box (a convex mesh) under an affine transform.
  Pair b = render_both(std::string("{") + kCamera + R"(,
    "materials": {"w": {"type": "lambert", "albedo": 0.6}},
    "shapes": [{"type": "box", "material": "w", "transform": {"scale": [1,2,0.5], "rotate": {"axis": [1,1,0], "angle": 30}}}],
    "lights": [{"type": "point", "position": [1,3,2], "intensity": 10}]})");
  CHECK_FALSE(b.planned.stats.plan.shadows);
  CHECK(same_pixels(b.planned.image, b.general.image));
}

TEST_CASE("effect plan: camera inside a convex solid with a light outside keeps shadow rays", "[effects]") {
  auto scene = load_scene_from_string(R"({
    "camera": {"position": [0,0,0], "look_at": [0,0,-1], "resolution": [8,8]},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1}],
    "lights": [{"type": "point", "position": [0,5,0], "intensity": 10}]})", "inside.json");
  EffectPlan plan = plan_effects(*scene, Estimator::kMis, -1, {});
  CHECK(plan.shadows);
  RenderSettings st;
  st.spp = 4;
  CHECK(render(*scene, st).image.at(4, 4).y == 0.f);  // the light cannot get in
}

TEST_CASE("effect plan: only mirrors -> no NEE, and the BSDF estimator -> no NEE", "[effects]") {
  const std::string s = std::string("{") + kCamera + R"(,
    "materials": {"m": {"type": "mirror", "reflectance": 0.9}},
    "shapes": [{"type": "quad", "vertices": [[-3,0,-3],[-3,0,3],[3,0,3],[3,0,-3]], "material": "m"},
               {"type": "sphere", "center": [0,1,0], "radius": 0.5, "material": "m", "emission": {"radiance": 1}}],
    "lights": [{"type": "environment", "radiance": [0.2, 0.3, 0.4]}]})";
  Pair p = render_both(s);
  CHECK_FALSE(p.planned.stats.plan.nee);
  CHECK(same_pixels(p.planned.image, p.general.image));
  Pair q = render_both(s, Estimator::kBsdf);
  CHECK_FALSE(q.planned.stats.plan.nee);
  CHECK(same_pixels(q.planned.image, q.general.image));
}

TEST_CASE("effect plan: a scene that needs everything gets the full kernel", "[effects]") {
  auto scene = load_scene(source_path("scenes/cornell-box-spheres.json"));
  EffectPlan plan = plan_effects(*scene, Estimator::kMis, -1, {});
  CHECK(plan.nee);
  CHECK(plan.mis);
  CHECK(plan.shadows);
  CHECK(plan.max_depth == -1);
  CHECK(plan.kernel_name() == "path<nee,mis,shadows>");
  CHECK((plan.lobes & kAllLobes) == (kDiffuse | kGlossy | kSpecular));
}

TEST_CASE("the --effects option restricts the plan and rejects unknown effects", "[effects]") {
  const ParsedEffects e = parse_effects("no-shadows,max-depth=2,no-specular-chains");
  CHECK_FALSE(e.limits.shadows);
  CHECK(e.max_depth == 2);
  CHECK((e.limits.continue_lobes & kSpecular) == 0);
  CHECK_FALSE(parse_effects("no-shadows").max_depth.has_value());
  CHECK(parse_effects("max-depth=0").max_depth == 0);
  CHECK_THROWS_WITH(parse_effects("no-shadow"), Catch::Contains("unknown effect 'no-shadow'"));
  CHECK_THROWS(parse_effects("max-depth=x"));
}

// One depth setting: --max-depth and --effects max-depth=D make RenderSettings::max_depth, the
// tighter of the two, and the EXR and the stats record that effective depth (--effects max-depth=2
// alone once recorded -1). The same depth, however given, renders the same pixels.
TEST_CASE("render: --max-depth and --effects max-depth=D are one setting, recorded as the effective depth",
          "[effects][cli]") {
  rendeq::testing::TempDir t("effects-depth");
  const std::string cmd = "cd '" + t.dir.string() + "' && " + std::string(RENDEQ_BINARY) + " render '" +
                          source_path("scenes/cornell-box-spheres.json") +
                          "' -q --resolution 16x16 --spp 2 --seed 1 ";
  const std::pair<const char*, int> cases[] = {{"", -1},
                                               {"--max-depth 2", 2},
                                               {"--effects max-depth=2", 2},
                                               {"--max-depth 3 --effects max-depth=2", 2},
                                               {"--effects max-depth=3 --max-depth 2", 2},
                                               {"--effects no-shadows,max-depth=2 --max-depth -1", 2},
                                               {"--integrator direct", 1},
                                               {"--integrator direct --effects max-depth=0", 0}};
  Image depth2;
  for (std::size_t i = 0; i < std::size(cases); ++i) {
    const auto& [args, want] = cases[i];
    const std::string out = "o" + std::to_string(i);
    std::string log;
    const std::string outputs = " -o " + out + ".exr --stats " + out + ".json";
    const int rc = rendeq::testing::run_command(cmd + args + outputs, &log);
    INFO(args << ": " << log);
    REQUIRE(rc == 0);
    const auto js = nlohmann::json::parse(rendeq::testing::read_text(t.path(out + ".json")));
    CHECK(js.at("max_depth").get<int>() == want);
    std::map<std::string, std::string> attrs;
    const Image img = read_exr(t.path(out + ".exr"), "", &attrs);
    CHECK(attrs.at("rendeq:max_depth") == std::to_string(want));
    if (i == 1) depth2 = img;
    if (want == 2 && i <= 4) CHECK(same_pixels(img, depth2));
  }
}

TEST_CASE("effect plan: a restricted continuation names the lobes that continue and why", "[effects]") {
  auto rule = [](const EffectPlan& p) {
    for (const auto& r : p.rules)
      if (r.name == "path continuation") return r.decision + "  (" + r.reason + ")";
    return std::string("(absent)");
  };
  auto cornell = load_scene(source_path("scenes/cornell-box-spheres.json"));  // diffuse, glossy, specular
  EffectPlan p = plan_effects(*cornell, Estimator::kMis, -1, parse_effects("no-specular-chains").limits);
  CHECK(rule(p) == "diffuse and glossy  (specular chains cut by --effects no-specular-chains)");
  CHECK(p.explain().find("  path continuation: diffuse and glossy  (specular chains cut by --effects "
                         "no-specular-chains)\n") != std::string::npos);
  p = plan_effects(*cornell, Estimator::kMis, -1, parse_effects("no-glossy-chains,no-specular-chains").limits);
  CHECK(rule(p) == "diffuse  (glossy and specular chains cut by --effects no-glossy-chains,no-specular-chains)");
  p = plan_effects(*cornell, Estimator::kMis, -1,
                   parse_effects("no-diffuse-chains,no-glossy-chains,no-specular-chains").limits);
  CHECK(rule(p) == "none  (diffuse, glossy and specular chains cut by --effects "
                   "no-diffuse-chains,no-glossy-chains,no-specular-chains)");
  // A cut that changes nothing says so: a lobe the scene lacks, and paths that end after one bounce.
  auto diffuse_only = load_scene(source_path("scenes/cornell-box.json"));
  p = plan_effects(*diffuse_only, Estimator::kMis, 1, parse_effects("no-glossy-chains").limits);
  CHECK(rule(p) == "diffuse and specular  (glossy chains cut by --effects no-glossy-chains; the scene has no "
                   "glossy lobe, cutting it changes nothing; max depth 1: a path ends with what its first bounce "
                   "finds, the cut changes nothing)");
  CHECK(rule(plan_effects(*cornell, Estimator::kMis, -1, {})) == "(absent)");  // nothing restricted, no rule
}
