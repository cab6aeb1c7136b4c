// Bad input, library level: every problem is a SceneError whose what() is one line naming the file,
// the place (JSON pointer, line:column, or OBJ/MTL line) and the problem.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include "rendeq/scene/loader.hpp"
#include "scene_error_support.hpp"

using namespace rendeq;

namespace {

const std::string kDataDir = std::string(RENDEQ_SOURCE_DIR) + "/tests/data";

// A valid minimal scene with `extra` spliced into the top-level object.
std::string scene_with(const std::string& extra, const std::string& camera_extra = "") {
  return R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8])" + camera_extra +
         "}" + (extra.empty() ? "" : ", " + extra) + "}";
}

// Loads (without building the Embree scene) and returns the error message, or "" if it loaded.
std::string load_error(const std::string& text, const std::string& name = kDataDir + "/case.json") {
  return rendeq::test::scene_load_error(text, name);
}

void expect_error(const std::string& text, std::initializer_list<std::string> parts) {
  std::string msg = load_error(text);
  INFO("message: " << msg);
  REQUIRE(!msg.empty());
  CHECK(msg.find('\n') == std::string::npos);  // one line
  CHECK(msg.rfind(kDataDir + "/case.json", 0) == 0);  // starts with the file
  for (const auto& p : parts) CHECK(msg.find(p) != std::string::npos);
}

std::string mesh_scene(const std::string& obj, const std::string& extra = "") {
  return scene_with(R"("shapes": [{"type": "mesh", "file": ")" + obj + "\"" + extra + "}]");
}

void expect_mesh_error(const std::string& obj, std::initializer_list<std::string> parts, const std::string& extra = "") {
  std::string msg = load_error(mesh_scene(obj, extra));
  INFO("message: " << msg);
  REQUIRE(!msg.empty());
  CHECK(msg.find('\n') == std::string::npos);
  for (const auto& p : parts) CHECK(msg.find(p) != std::string::npos);
}

}  // namespace

TEST_CASE("the minimal scene loads (the cases below differ from it in one place)", "[badinput][sanitize]") {
  CHECK(load_error(scene_with("")) == "");
  CHECK(load_error(mesh_scene("degenerate.obj")) == "");
}

TEST_CASE("malformed JSON names line and column", "[badinput][sanitize]") {
  // Line 3, column 3: the '}' after a trailing comma.
  std::string text = "{\n  \"camera\": {\"position\": [0, 0, 3],\n  }\n}\n";
  expect_error(text, {"case.json:3:3:", "syntax error"});
  expect_error("{\"camera\": ", {"case.json:1:12:", "syntax error"});  // unexpected end of input
  expect_error("", {"case.json:1:1:", "syntax error"});
}

TEST_CASE("unknown keys name the key and the closest valid one", "[badinput][sanitize]") {
  expect_error(scene_with(R"("camra": {})"), {": /camra: unknown key 'camra'", "did you mean 'camera'?"});
  expect_error(scene_with("", R"(, "fvo": 40)"), {": /camera/fvo: unknown key 'fvo'", "did you mean 'fov'?"});
  expect_error(scene_with(R"("materials": {"m": {"type": "lambert", "albdo": 0.5}})"),
               {": /materials/m/albdo: unknown key 'albdo'", "did you mean 'albedo'?"});
  expect_error(scene_with(R"("materials": {"m": {"type": "lamber"}})"),
               {": /materials/m/type: unknown material type 'lamber'", "did you mean 'lambert'?"});
  expect_error(scene_with(R"("shapes": [{"type": "sphere", "radus": 1}])"),
               {": /shapes/0/radus: unknown key 'radus'", "did you mean 'radius'?"});
  expect_error(scene_with(R"("lights": [{"type": "pont"}])"), {": /lights/0/type:", "did you mean 'point'?"});
}

TEST_CASE("duplicate keys are refused with their place", "[badinput][sanitize]") {
  expect_error(scene_with("", R"(, "fov": 40, "fov": 50)"), {": /camera/fov: duplicate key 'fov'"});
  expect_error(scene_with(R"("shapes": [{"type": "sphere"}, {"type": "sphere", "radius": 1, "radius": 2}])"),
               {": /shapes/1/radius: duplicate key 'radius'"});
  // The same key in different objects is fine.
  CHECK(load_error(scene_with(R"("shapes": [{"type": "sphere", "radius": 1}, {"type": "sphere", "radius": 2}])")) == "");
}

TEST_CASE("wrong types are refused", "[badinput][sanitize]") {
  expect_error(scene_with("", R"(, "fov": "wide")"), {": /camera/fov: expected a number, found string"});
  expect_error(scene_with(R"("shapes": {"type": "sphere"})"), {": /shapes: expected an array, found object"});
  expect_error(scene_with(R"("shapes": [{"type": "sphere", "center": [0, 0]}])"),
               {": /shapes/0/center: expected an array of 3 elements, found 2"});
  expect_error(scene_with(R"("shapes": [{"type": "sphere", "emission": {"radiance": 1, "two_sided": 1}}])"),
               {": /shapes/0/emission/two_sided: expected true or false, found number"});
  expect_error(scene_with(R"("materials": {"m": {"type": "phong", "renormalize": "yes"}})"),
               {": /materials/m/renormalize: expected true or false, found string"});
  expect_error(R"([1, 2])", {": /: a scene is a JSON object"});
  expect_error(scene_with(R"("shapes": [{"type": "box", "name": 7}])"), {": /shapes/0/name: expected a string, found number"});
}

TEST_CASE("a shape's name stays with its mesh or sphere", "[badinput][sanitize]") {
  LoadOptions lo;
  lo.commit = false;
  auto s = load_scene_from_string(scene_with(R"("shapes": [{"type": "box", "name": "crate"}, {"type": "sphere"},
      {"type": "sphere", "name": "ball"}, {"type": "quad", "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]}])"),
                                  kDataDir + "/case.json", lo);
  REQUIRE(s->meshes.size() == 2);
  REQUIRE(s->spheres.size() == 2);
  CHECK(s->meshes[0].name == "crate");
  CHECK(s->meshes[1].name.empty());
  CHECK(s->spheres[0].name.empty());
  CHECK(s->spheres[1].name == "ball");
}

TEST_CASE("negative or out-of-range or non-finite numbers are refused", "[badinput][sanitize]") {
  expect_error(scene_with(R"("shapes": [{"type": "sphere", "radius": -1}])"), {": /shapes/0/radius: radius must be positive"});
  expect_error(scene_with(R"("materials": {"m": {"type": "lambert", "albedo": -0.5}})"),
               {": /materials/m/albedo: 'albedo' must be non-negative"});
  expect_error(scene_with(R"("materials": {"m": {"type": "lambert", "albedo": 1.5}})"),
               {": /materials/m: lambert: albedo > 1 creates energy"});
  expect_error(scene_with(R"("materials": {"m": {"type": "phong", "shininess": -3}})"), {": /materials/m/shininess:"});
  expect_error(scene_with(R"("lights": [{"type": "point", "position": [0, 1, 0], "intensity": -2}])"),
               {": /lights/0/intensity: colour components must be non-negative"});
  expect_error(scene_with("", R"(, "fov": 200)"), {": /camera/fov: fov (degrees) must lie in [0.001, 179], got 200"});
  expect_error(scene_with("", R"(, "fov": 0)"), {": /camera/fov: fov (degrees) must lie in"});
  expect_error(scene_with(R"("shapes": [{"type": "sphere", "radius": 1e39}])"),
               {": /shapes/0/radius: number is out of range for single precision"});
  // 1e999 overflows a double: nlohmann-json raises out_of_range (no position); the message still
  // names line and column.
  expect_error("{\"camera\": {\"position\": [0, 0, 3],\n \"look_at\": [0, 0, 1e999]}}",
               {"case.json:2:20: number overflow parsing '1e999'"});
  expect_error(scene_with(R"("shapes": [{"type": "sphere", "radius": -1e999}])"), {"number overflow parsing '-1e999'"});
  expect_error(R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8.5, 8]}})",
               {": /camera/resolution/0: resolution must be a whole number of pixels"});
  expect_error(R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [100000, 100000]}})",
               {": /camera/resolution/0: width must lie in [1, 65536], got 100000"});
  expect_error(R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 3]}})", {": /camera: look_at must differ from position"});
  expect_error(scene_with(R"("shapes": [{"type": "triangles", "vertices": [[0,0,0],[1,0,0],[0,1,0]], "indices": [0, 1, 3]}])"),
               {": /shapes/0/indices/2: index out of range [0, 3)"});
  expect_error(scene_with(R"("shapes": [{"type": "box", "transform": {"scale": 0}}])"), {": /shapes/0/transform/scale: scale must be non-zero"});
}

TEST_CASE("kd + ks > 1 is refused unless the material asks to renormalize", "[badinput][sanitize]") {
  const std::string mat = R"("materials": {"m": {"type": "TYPE", "kd": [0.8, 0.5, 0.2], "ks": 0.5EXTRA}})";
  for (std::string type : {"phong", "blinn_phong"}) {
    INFO(type);
    auto with = [&](const std::string& extra) {
      std::string m = mat;
      m.replace(m.find("TYPE"), 4, type);
      m.replace(m.find("EXTRA"), 5, extra);
      return scene_with(m);
    };
    expect_error(with(""), {": /materials/m: " + type + ": kd + ks > 1", "renormalize"});
    expect_error(with(R"(, "renormalize": false)"), {"kd + ks > 1"});
    LoadOptions lo;
    lo.commit = false;
    auto s = load_scene_from_string(with(R"(, "renormalize": true)"), "case.json", lo);
    // Scaled by 1/max(kd + ks) = 1/1.3: kd = (0.615, 0.385, 0.154), ks = 0.385; the sum is <= 1.
    const Bsdf& b = s->materials.back().bsdf;
    std::visit([&](const auto& x) {
      if constexpr (requires { x.ks; }) {
        CHECK(x.kd.x == Approx(0.8 / 1.3).epsilon(1e-6));
        CHECK(x.kd.z == Approx(0.2 / 1.3).epsilon(1e-6));
        CHECK(x.ks.y == Approx(0.5 / 1.3).epsilon(1e-6));
        CHECK(max_component(x.kd + x.ks) <= 1.f);
      } else {
        FAIL("not a kd/ks material");
      }
    }, b);
  }
  // A malformed colour is reported as such, renormalize or not (it is never read out of bounds).
  expect_error(scene_with(R"("materials": {"m": {"type": "phong", "kd": [0.5, 0.5], "renormalize": true}})"),
               {": /materials/m: phong: parameter 'kd' (diffuse reflectance) takes an RGB triple or one number"});
  // Lambert has no kd/ks, so no renormalize either.
  expect_error(scene_with(R"("materials": {"m": {"type": "lambert", "renormalize": true}})"),
               {": /materials/m/renormalize: unknown key 'renormalize' for a lambert material"});
}

TEST_CASE("missing and broken mesh files", "[badinput][sanitize]") {
  expect_error(mesh_scene("no-such-file.obj"), {": /shapes/0/file: mesh file '", "no-such-file.obj' does not exist"});
  expect_mesh_error("bad_index.obj", {"bad_index.obj:5: vertex index 7 out of range (the file has 3)"});
  expect_mesh_error("bad_relative_index.obj", {"bad_relative_index.obj:5: vertex index -4 out of range (only 3 defined so far)"});
  expect_mesh_error("bad_quad_index.obj", {"bad_quad_index.obj:5: vertex index 9 out of range"});
  expect_mesh_error("bad_zero_index.obj", {"bad_zero_index.obj:4: vertex index 0 (OBJ indices start at 1)"});
  expect_mesh_error("bad_nan.obj", {"bad_nan.obj:2: vertex component 'nan' is not a finite number"});
  expect_mesh_error("bad_word.obj", {"bad_word.obj:2: vertex component 'abc' is not a finite number"});
  expect_mesh_error("bad_huge.obj", {"bad_huge.obj:3: vertex component '1e999' is not a finite number"});
  expect_mesh_error("uses_bad_mtl.obj", {"bad_nan.mtl:2: 'Kd' value 'nan' is not a finite number"});
  expect_mesh_error("missing_mtl.obj", {"missing_mtl.obj: mtllib: material file '", "missing.mtl' does not exist"});
  expect_mesh_error("unknown_usemtl.obj", {"unknown_usemtl.obj:5: usemtl 'nosuch': no such material in ", "bright.mtl"});
  // An MTL with Kd + Ks > 1: refused, or renormalized when the mesh shape asks.
  expect_mesh_error("uses_bright_mtl.obj", {"uses_bright_mtl.obj: material 'bright': phong: kd + ks > 1", "renormalize"});
  CHECK(load_error(mesh_scene("uses_bright_mtl.obj", R"(, "renormalize": true)")) == "");
}

TEST_CASE("degenerate OBJ geometry loads and NaN or zero normals fall back to the face normal", "[hard][badinput][sanitize]") {
  LoadOptions lo;
  lo.commit = false;
  auto s = load_scene_from_string(mesh_scene("degenerate.obj"), kDataDir + "/case.json", lo);
  REQUIRE(s->meshes.size() == 1);
  const Mesh& m = s->meshes[0];
  CHECK(m.idx.size() == 15);
  int degenerate = 0;
  for (const Vec3& n : m.ng) degenerate += n == Vec3(0.f);
  CHECK(degenerate == 3);
  REQUIRE(m.n.size() == m.p.size());
  for (const Vec3& n : m.n) {
    CHECK(is_finite(n));
    CHECK((n == Vec3(0.f) || std::fabs(glm::length(n) - 1.f) < 1e-6f));
  }
  // The vertex with the NaN normal got a zero normal (the face normal is used there).
  int zero = 0;
  for (const Vec3& n : m.n) zero += n == Vec3(0.f);
  CHECK(zero >= 2);
}
