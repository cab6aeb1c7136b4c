// Numeric ranges (issue 29, items 7 and 9): values beyond the range where rendeq stays finite are
// refused with their place, and what the render drops is a warning.
#include <catch2/catch.hpp>
#include <limits>
#include <string>
#include "rendeq/bsdf/list.hpp"
#include "rendeq/io/stats.hpp"
#include "rendeq/scene/loader.hpp"
#include "scene_error_support.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {

std::string glossy_scene(const std::string& type, const std::string& shininess) {
  return R"({"camera": {"position": [0,1,4], "look_at": [0,0,0], "resolution": [4,4]},
    "materials": {"g": {"type": ")" + type + R"(", "kd": 0, "ks": 1, "shininess": )" + shininess + R"(}},
    "shapes": [{"type": "quad", "vertices": [[-5,0,-5],[-5,0,5],[5,0,5],[5,0,-5]], "material": "g"}],
    "lights": [{"type": "environment", "radiance": 1}]})";
}

}  // namespace

// Beyond 1e6 the lobe is narrower than single-precision directions resolve: Phong at 1e30 and
// Blinn-Phong at 1e20 made up to 43 % of the samples NaN (dropped) and the image 25 % darker. The
// BRDF refuses such exponents (its header owns the check), so scenes, MTL files and brdf-test agree.
TEST_CASE("shininess above 1e6 is refused with its place", "[hard][brdf][limits][sanitize]") {
  for (std::string type : {"phong", "blinn_phong"}) {
    INFO(type);
    CHECK(scene_load_error(glossy_scene(type, "1e6"), "g.json").empty());
    for (std::string n : {"1.5e6", "1e20", "1e30"})
      expect_scene_error(glossy_scene(type, n), "g.json",
                         {"g.json: /materials/g: " + type + ": shininess 1", "above the limit of 1e6"});
    CHECK_THROWS_AS(make_bsdf(type, make_params({{"shininess", {1e30}}})), ParamError);
  }
}

// Dropped samples are said (stderr and the stats' warnings, also with --quiet): a NaN point light
// planted after loading (the loader refuses one) makes every lit sample NaN.
TEST_CASE("dropped NaN samples give a warning", "[nan][render][limits]") {
  auto scene = load_scene_from_string(R"({
    "camera": {"position": [0,1,4], "look_at": [0,0,0], "resolution": [4,4]},
    "shapes": [{"type": "quad", "vertices": [[-5,0,-5],[-5,0,5],[5,0,5],[5,0,-5]]}],
    "lights": [{"type": "point", "position": [0,2,0], "intensity": 1}]})", "nan.json");
  RenderSettings st;
  st.spp = 2;
  CHECK(dropped_samples_warning("nan.json", render(*scene, st).stats).empty());
  scene->lights[0].value = Color(std::numeric_limits<float>::quiet_NaN());
  RenderResult r = render(*scene, st);
  REQUIRE(r.stats.nan_samples > 0);
  const std::string w = dropped_samples_warning("nan.json", r.stats);
  INFO(w);
  CHECK(w.find("nan.json: " + std::to_string(r.stats.nan_samples) + " of 32 samples") == 0);
  CHECK(w.find("NaN, infinite or negative and were dropped") != std::string::npos);
}
