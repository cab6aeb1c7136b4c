// Where the new features meet each other and the integrators (issues 15 and 18), the scenes part:
// environment maps under bdpt, light tracing, the effect plan and --integrator auto; instances under
// bdpt and light tracing and in the effect plan's convex-solid rule; determinism and the CLI on a
// scene with textures, an environment map and instances (textures alone:
// tests/test_feature_interactions.cpp). Statistical comparisons:
// Welch's t on replica block means (bdpt_support.hpp), family-wise level 1 %, Bonferroni over every
// block and channel of the test; each is shown to catch a deliberately different scene.
#include <catch2/catch.hpp>
#include <cstring>
#include <regex>
#include <nlohmann/json.hpp>
#include "bdpt_support.hpp"
#include "cli_support.hpp"
#include "interactions_support.hpp"
#include "rendeq/integrators/bdpt.hpp"
#include "rendeq/integrators/effects.hpp"
#include "rendeq/io/output.hpp"

using namespace rendeq;
using namespace rendeq::test;
using rendeq::testing::TempDir;
using namespace rendeq::test::interactions;

namespace {

// A 64 x 32 sky: blue above the horizon, grey below, one bright texel (a sun).
void write_sky(const TempDir& d) {
  Image img(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) img.at(x, y) = y < 16 ? Color(0.3f, 0.4f, 0.8f) : Color(0.1f);
  img.at(44, 8) = Color(300.f, 280.f, 250.f);
  write_exr(d.path("sky.exr"), {{"", &img}});
}

// A floor, an instance of a named box (rotated and moved; "visible" as given) and `lights`.
std::string box_scene(const std::string& lights, const std::string& floor_material, bool box_visible = false,
                      const std::string& extra_shapes = "") {
  return R"({"camera": {"position": [0,1.5,4], "look_at": [0,0.4,0], "fov": 40, "resolution": [16,16]},
    "materials": {"tex": )" + std::string(kChecker) + R"(, "white": {"type": "lambert", "albedo": 0.6},
                  "shiny": {"type": "phong", "kd": 0.4, "ks": 0.3, "shininess": 30}},
    "shapes": [{"type": "quad", "vertices": [[-3,0,3], [3,0,3], [3,0,-3], [-3,0,-3]], "material": ")" + floor_material + R"("},
               {"type": "box", "name": "b", "visible": )" + (box_visible ? "true" : "false") + R"(, "material": "shiny",
                "transform": {"scale": 0.5, "translate": [0, 0.25, 0]}},
               {"type": "instance", "of": "b", "transform": {"rotate": {"axis": [0,1,0], "angle": 30}, "translate": [-0.6, 0, 0.3]}},
               {"type": "instance", "of": "b", "material": "tex", "transform": {"translate": [0.7, 0.2, -0.4]}})" + extra_shapes + R"(],
    "lights": [)" + lights + "]}";
}
const char* kSun = R"({"type": "environment", "file": "sky.exr", "rotate": {"axis": [0,1,0], "angle": 20}})";

// The scene without the texture: its shapes white, the textured material's definition gone (the
// instance comparisons below test instances alone; textures under bdpt: tests/test_bdpt_textures.cpp).
std::string untextured(std::string json) {
  json = std::regex_replace(json, std::regex(R"x("material": "(tex|shiny)")x"), R"("material": "white")");
  const std::string def = std::string(R"("tex": )") + kChecker + ", ";
  return json.replace(json.find(def), def.size(), "");
}

std::string plan_rule(const EffectPlan& p, const std::string& name) {
  for (const EffectRule& r : p.rules)
    if (r.name == name) return r.decision + ": " + r.reason;
  return "";
}

}  // namespace

TEST_CASE("environment maps: bdpt renders them, lighttrace refuses, the plan lists them, auto chooses path",
          "[interactions][envmap]") {
  TempDir d("interactions-env");
  write_sky(d);
  auto s = load_scene_from_string(untextured(box_scene(kSun, "white")), d.path("scene.json"));
  RenderSettings st;
  st.spp = 2, st.seed = 1;
  st.integrator = IntegratorKind::kBdpt;
  CHECK(render_error(*s, st).empty());
  st.integrator = IntegratorKind::kLightTrace;
  const std::string e = render_error(*s, st);
  INFO(e);
  CHECK(e.find("environment") != std::string::npos);
  const EffectPlan p = plan_effects(*s, Estimator::kMis, -1, EffectLimits{});
  CHECK(plan_rule(p, "lights").rfind("environment-map", 0) == 0);
  CHECK(plan_rule(p, "shadow rays").rfind("on", 0) == 0);
  CHECK(choose_integrator(*s).kind == IntegratorKind::kPath);
}

TEST_CASE("the effect plan: an instance of a box is not the box alone", "[interactions][instance][effects]") {
  auto plan = [](const std::string& shapes) {
    auto s = load_scene_from_string(R"({"camera": {"position": [0,1,4], "look_at": [0,0,0], "resolution": [8,8]},
      "shapes": [)" + shapes + R"(], "lights": [{"type": "point", "position": [2,2,2], "intensity": 5}]})",
                                    "test-scene.json");
    return plan_rule(plan_effects(*s, Estimator::kMis, -1, EffectLimits{}), "shadow rays");
  };
  const std::string box = R"({"type": "box", "name": "b", "visible": VIS, "transform": {"scale": 0.5}})";
  auto with = [&](const char* vis) { return std::regex_replace(box, std::regex("VIS"), vis); };
  CHECK(plan(with("true")).rfind("off", 0) == 0);  // one convex solid: nothing occludes
  // Two copies of the box occlude each other.
  CHECK(plan(with("true") + R"(, {"type": "instance", "of": "b", "transform": {"translate": [1.5, 0, 0]}})").rfind("on", 0) == 0);
  CHECK(plan(with("false") + R"(, {"type": "instance", "of": "b", "transform": {"translate": [1.5, 0, 0]}},
                                 {"type": "instance", "of": "b"})").rfind("on", 0) == 0);
}

TEST_CASE("instances under bdpt and lighttrace agree with path within noise", "[interactions][instance][bdpt]") {
  // Diffuse floor and boxes only (light tracing renders no delta BSDF) under a quad light. Welch's t per
  // 4 x 4 block and channel (48 tests per comparison), 3 comparisons, Bonferroni: 1 % / 144.
  TempDir d("interactions-inst-bdpt");
  std::string json = box_scene("", "white", false, R"(, {"type": "quad", "emission": {"radiance": [8, 8, 8]},
      "vertices": [[-0.5,2.5,-0.5],[0.5,2.5,-0.5],[0.5,2.5,0.5],[-0.5,2.5,0.5]]})");
  json = untextured(json);
  auto s = load_scene_from_string(json, d.path("scene.json"));
  // The broken case: the second box moved by 0.3 (a wrong instance transform in the light paths).
  auto moved = load_scene_from_string(std::regex_replace(json, std::regex(R"(\[0.7, 0.2, -0.4\])"), "[0.4, 0.2, -0.4]"),
                                      d.path("scene.json"));
  RenderSettings st;
  st.spp = 16, st.seed = 11, st.threads = 2, st.sampler = SamplerKind::kIndependent;
  const ReplicaBlocks path = replica_blocks(*s, st, 4, 4), moved_path = replica_blocks(*moved, st, 4, 4);
  st.integrator = IntegratorKind::kBdpt, st.seed = 12;
  const ReplicaBlocks bdpt = replica_blocks(*s, st, 4, 4);
  st.integrator = IntegratorKind::kLightTrace, st.seed = 13, st.spp = 32;
  const ReplicaBlocks lt = replica_blocks(*s, st, 4, 4);
  const double level = kAlpha / 144;
  const WelchResult wb = welch_blocks(path, bdpt), wl = welch_blocks(path, lt), wm = welch_blocks(moved_path, bdpt);
  INFO("bdpt p " << wb.p_min << " (t " << wb.t << "), lighttrace p " << wl.p_min << " (t " << wl.t
                 << "), moved box p " << wm.p_min << " (t " << wm.t << "), level " << level);
  CHECK(wb.tests > 20);  // blocks of black sky (se 0) are not tested
  CHECK(wb.p_min > level);
  CHECK(wl.p_min > level);
  CHECK(wm.p_min < level);  // the broken case is caught
}

TEST_CASE("instances under an environment map: bdpt agrees with path within noise", "[interactions][instance][envmap][bdpt]") {
  // bdpt's s = 0 / s = 1 environment strategies with hits on instances (a Phong and a Lambert box).
  // Welch's t per 4 x 4 block and channel (48 tests per comparison), 2 comparisons, Bonferroni: 1 % / 96.
  TempDir d("interactions-env-bdpt");
  write_sky(d);
  const std::string json = untextured(box_scene(kSun, "white"));
  std::string mj = std::regex_replace(json, std::regex(R"(\[0.7, 0.2, -0.4\])"), "[0.2, 0.2, -0.4]");
  auto s = load_scene_from_string(json, d.path("scene.json")), moved = load_scene_from_string(mj, d.path("scene.json"));
  RenderSettings st;
  st.spp = 64, st.seed = 21, st.threads = 2, st.sampler = SamplerKind::kIndependent;
  const ReplicaBlocks path = replica_blocks(*s, st, 4, 4);
  st.integrator = IntegratorKind::kBdpt, st.seed = 22;
  const ReplicaBlocks bdpt = replica_blocks(*s, st, 4, 4), moved_bdpt = replica_blocks(*moved, st, 4, 4);
  const double level = kAlpha / 96;
  const WelchResult wb = welch_blocks(path, bdpt), wm = welch_blocks(path, moved_bdpt);
  INFO("bdpt p " << wb.p_min << " (t " << wb.t << ", " << wb.tests << " tests), moved box p " << wm.p_min
                 << " (t " << wm.t << "), level " << level);
  CHECK(wb.tests == 48);
  CHECK(wb.p_min > level);
  CHECK(wm.p_min < level);  // the broken case is caught
}

TEST_CASE("textures, an environment map and instances: bit-identical for 1 and 2 threads and split sample ranges",
          "[interactions][determinism]") {
  TempDir d("interactions-determinism");
  write_sky(d);
  auto s = load_scene_from_string(box_scene(kSun, "tex"), d.path("scene.json"));
  RenderSettings st;
  st.sampler = GENERATE(SamplerKind::kSobol, SamplerKind::kIndependent);
  st.spp = 8, st.seed = 42, st.threads = 1;
  const RenderResult a = render(*s, st);
  st.threads = 2;
  const RenderResult b = render(*s, st);
  const std::size_t bytes = a.image.px.size() * sizeof(Color);
  CHECK(std::memcmp(a.image.px.data(), b.image.px.data(), bytes) == 0);
  CHECK(std::memcmp(a.variance.px.data(), b.variance.px.data(), bytes) == 0);
  RenderSettings p1 = st, p2 = st;
  p1.spp = 3;
  p2.sample_begin = 3, p2.spp = 5;
  Film split = render(*s, p1).film;
  split.add_sums(render(*s, p2).film);
  const Image m = split.mean(8);
  CHECK(std::memcmp(a.image.px.data(), m.px.data(), bytes) == 0);
  st.seed = 43;  // the seed is used
  CHECK(std::memcmp(a.image.px.data(), render(*s, st).image.px.data(), bytes) != 0);
}

TEST_CASE("rendeq render on a scene with textures, an environment map and instances", "[interactions][cli]") {
  TempDir d("interactions-cli");
  write_sky(d);
  d.write("scene.json", box_scene(std::string(kSun) + R"(, {"type": "point", "position": [1,2,2], "intensity": 3})",
                                  "tex", true));
  const std::string bin = RENDEQ_BINARY;
  for (const char* integrator : {"path", "auto", "local"}) {
    std::string out;
    const int rc = testing::run_command(bin + " render " + d.path("scene.json") + " -o " + d.path("out.exr") +
                                            " --spp 4 -q --integrator " + integrator + " --stats " + d.path("stats.json"),
                                        &out);
    INFO(integrator << ": " << out);
    REQUIRE(rc == 0);
    CHECK(out.find("warning") == std::string::npos);
    const auto j = nlohmann::json::parse(testing::read_text(d.path("stats.json")));
    CHECK(j["warnings"].empty());
    CHECK(j["scene_load"]["instances"] == 3);  // the visible box as its own identity instance, and two copies
    CHECK(j["scene_load"]["environment_map"]["file"].get<std::string>().find("sky.exr") != std::string::npos);
    CHECK(j["scene_load"]["environment_map"]["width"] == 64);
  }
}
