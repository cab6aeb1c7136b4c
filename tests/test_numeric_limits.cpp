// Numeric ranges (issue 29, items 7 and 9): values beyond the range where rendeq stays finite are
// refused with their place, and what the render drops is a warning.
#include <catch2/catch.hpp>
#include <limits>
#include <string>
#include "rendeq/bsdf/list.hpp"
#include "rendeq/app/stats.hpp"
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

namespace {

std::string scene_with(const std::string& camera, const std::string& shapes, const std::string& lights) {
  return R"({"camera": )" + camera + R"(, "shapes": [)" + shapes + R"(], "lights": [)" + lights + "]}";
}
const std::string kCamera = R"({"position": [0,1,4], "look_at": [0,0,0], "resolution": [4,4]})";
const std::string kQuad = R"({"type": "quad", "vertices": [[-5,0,-5],[-5,0,5],[5,0,5],[5,0,-5]]})";
const std::string kLight = R"({"type": "point", "position": [0,2,0], "intensity": 1})";

}  // namespace

// Embree's ray.valid() assertion aborted the process (exit 134) for rays beyond about 1.8e18:
// coordinates beyond 1e16 are refused with their place (loader.hpp, kMaxCoordinate).
TEST_CASE("coordinates beyond 1e16 are refused with their place", "[limits][badinput][sanitize]") {
  const std::string beyond = "is beyond the limit of 1e16";
  CHECK(scene_load_error(scene_with(kCamera, kQuad, kLight), "s.json").empty());
  expect_scene_error(scene_with(R"({"position": [2e19,1,4], "look_at": [0,0,0]})", kQuad, kLight), "s.json",
                     {"s.json: /camera/position/0: position coordinate 2e+19 " + beyond});
  // Was "up must not be parallel to the view direction".
  const std::string far = expect_scene_error(scene_with(R"({"position": [0,1,1e30], "look_at": [0,0,0]})", kQuad, kLight),
                                             "s.json", {"/camera/position/2: ", beyond});
  CHECK(far.find("parallel") == std::string::npos);
  expect_scene_error(scene_with(R"({"position": [0,1,4], "look_at": [0,-3e17,0]})", kQuad, kLight), "s.json",
                     {"/camera/look_at/1: ", beyond});
  expect_scene_error(scene_with(R"({"type": "orthographic", "position": [0,1,4], "look_at": [0,0,0], "height": 1e19})",
                                kQuad, kLight), "s.json", {"/camera/height: the orthographic image's corner", beyond});
  // The image's width follows the aspect ratio: 1e13 high at 4000:1 reaches 2e16.
  expect_scene_error(scene_with(R"({"type": "orthographic", "position": [0,1,4], "look_at": [0,0,0], "height": 1e13,
                                   "resolution": [4000, 1]})", kQuad, kLight), "s.json", {"/camera/height: ", beyond});
  expect_scene_error(scene_with(kCamera, kQuad, R"({"type": "point", "position": [0,1e19,0], "intensity": 1})"), "s.json",
                     {"/lights/0/position/1: position coordinate 1e+19 " + beyond});
  expect_scene_error(scene_with(kCamera, R"({"type": "triangles", "vertices": [[0,0,0],[1,0,0],[0,5e17,0]], "indices": [0,1,2]})",
                                kLight), "s.json", {"/shapes/0/vertices/2/1: vertex coordinate 5e+17 " + beyond});
  // After the transform: a translation, a scale.
  expect_scene_error(scene_with(kCamera, R"({"type": "box", "transform": {"translate": [0,0,2e16]}})", kLight), "s.json",
                     {"/shapes/0: vertex ", "(after the transform) coordinate", beyond});
  expect_scene_error(scene_with(kCamera, R"({"type": "quad", "vertices": [[-5,0,-5],[-5,0,5],[5,0,5],[5,0,-5]],
                                            "transform": {"scale": 1e16}})", kLight), "s.json", {"/shapes/0: vertex ", beyond});
  expect_scene_error(scene_with(kCamera, R"({"type": "sphere", "center": [0,0,0], "radius": 2e16})", kLight), "s.json",
                     {"/shapes/0: extent (center +- radius, after the transform) coordinate 2e+16 " + beyond});
  expect_scene_error(scene_with(kCamera, R"({"type": "sphere", "center": [0,0,3e16]})", kLight), "s.json",
                     {"/shapes/0/center/2: center coordinate 3e+16 " + beyond});
}

TEST_CASE("a shape's matrix must be affine and invertible", "[limits][badinput][sanitize]") {
  auto with_matrix = [](const std::string& m) {
    return scene_with(kCamera, R"({"type": "box", "transform": {"matrix": [)" + m + "]}}", kLight);
  };
  CHECK(scene_load_error(with_matrix("1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1"), "s.json").empty());
  expect_scene_error(with_matrix("1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0.5,1"), "s.json",
                     {"/shapes/0/transform/matrix: the last row must be 0, 0, 0, 1", "projective"});
  expect_scene_error(with_matrix("1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,2"), "s.json", {"/shapes/0/transform/matrix: the last row"});
  expect_scene_error(with_matrix("0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,1"), "s.json", {"/shapes/0/transform/matrix: ", "singular"});
  expect_scene_error(with_matrix("1,0,0,0, 2,0,0,0, 0,0,1,0, 0,0,0,1"), "s.json", {"singular"});
}

TEST_CASE("an emitter of zero area is a warning", "[limits][warnings]") {
  LoadOptions lo;
  lo.commit = false;
  auto s = load_scene_from_string(scene_with(kCamera, kQuad + R"(, {"type": "triangles", "vertices": [[0,1,0],[1,1,0],[2,1,0]],
      "indices": [0,1,2], "emission": {"radiance": 5}})", kLight), "s.json", lo);
  bool said = false;
  for (const std::string& w : s->warnings) said = said || w == "s.json: /shapes/1: 1 of its emitting triangles have zero area and emit nothing";
  INFO(s->warnings.size() << " warnings");
  CHECK(said);
  auto sphere = load_scene_from_string(scene_with(kCamera, kQuad + R"(, {"type": "sphere", "center": [0,1,0], "radius": 1e-30,
      "emission": {"radiance": 5}})", kLight), "s.json", lo);
  said = false;
  for (const std::string& w : sphere->warnings)
    said = said || w == "s.json: /shapes/1: the emitting sphere has zero area in single precision: it emits nothing";
  CHECK(said);
}

TEST_CASE("an instance beyond 1e16 is refused", "[limits][badinput][instances]") {
  const std::string box = R"({"type": "box", "name": "b"})";
  CHECK(scene_load_error(scene_with(kCamera, box + R"(, {"type": "instance", "of": "b", "transform": {"translate": [0,0,5]}})",
                                    kLight), "s.json").empty());
  expect_scene_error(scene_with(kCamera, box + R"(, {"type": "instance", "of": "b", "transform": {"translate": [0,0,2e16]}})",
                                kLight), "s.json", {"/shapes/1/transform: the copy's bounding-box corner coordinate", "1e16"});
}

TEST_CASE("an out-of-range coordinate is shown in short scientific notation", "[limits][badinput]") {
  const std::string msg = expect_scene_error(
      scene_with(R"({"type": "orthographic", "position": [0,1,4], "look_at": [0,0,0], "height": 1e19})", kQuad, kLight),
      "s.json", {"/camera/height: the orthographic image's corner coordinate 7.07107e+18 is beyond the limit of 1e16"});
  CHECK(msg.find("7071067798081452032") == std::string::npos);
}
