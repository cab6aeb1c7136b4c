// Bad environment maps (docs/lights.md, "Environment maps"): each refused with the file, the JSON
// pointer and the problem; the CLI exits non-zero and writes nothing.
#include <catch2/catch.hpp>
#include <filesystem>
#include "cli_support.hpp"
#include "rendeq/io/exr_read.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/scene/loader.hpp"
#include "scene_error_support.hpp"

using namespace rendeq;
using rendeq::test::expect_scene_error;
using rendeq::test::scene_load_error;
using rendeq::testing::TempDir;

namespace {

std::string scene_with_env(const std::string& env) {
  return R"({"camera": {"position": [0,0,3], "look_at": [0,0,0], "resolution": [8,8]},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1}], "lights": [)" + env + "]}";
}

std::string load_error(const TempDir& d, const std::string& env) {
  return scene_load_error(scene_with_env(env), d.path("scene.json"));
}

void expect(const TempDir& d, const std::string& env, std::initializer_list<std::string> parts) {
  const std::string msg = expect_scene_error(scene_with_env(env), d.path("scene.json"), parts);
  CHECK(msg.rfind(d.path("scene.json"), 0) == 0);
}

std::string file_env(const std::string& f) { return R"({"type": "environment", "file": ")" + f + "\"}"; }

}  // namespace

TEST_CASE("environment map: bad files are refused naming the file, the JSON path and the texel", "[envmap][badinput]") {
  TempDir d("envmap-input");
  Image good(4, 2);
  for (Color& c : good.px) c = Color(1.f);
  write_exr(d.path("good.exr"), {{"", &good}});
  CHECK(load_error(d, file_env("good.exr")) == "");

  expect(d, file_env("sky.exr"), {"/lights/0/file", d.path("sky.exr"), "does not exist"});
  d.write("text.exr", "this is not an image");
  expect(d, file_env("text.exr"), {"/lights/0/file", "text.exr", "not an OpenEXR file"});
  std::filesystem::create_directory(d.dir / "dir.exr");
  expect(d, file_env("dir.exr"), {"/lights/0/file", "is a directory"});

  // Truncated: the pixel data cut off.
  Image big(64, 32);
  for (std::size_t k = 0; k < big.px.size(); ++k) big.px[k] = Color(float(k % 7));
  write_exr(d.path("whole.exr"), {{"", &big}});
  const std::string whole = rendeq::testing::read_text(d.path("whole.exr"));
  REQUIRE(whole.size() > 400);
  d.write("cut.exr", whole.substr(0, whole.size() / 2));
  expect(d, file_env("cut.exr"), {"/lights/0/file", "cut.exr"});
  d.write("header.exr", whole.substr(0, 40));
  expect(d, file_env("header.exr"), {"/lights/0/file", "header.exr", "cannot be read as OpenEXR"});

  Image nan(4, 3);
  nan.at(3, 2) = Color(0.f, std::nanf(""), 0.f);
  write_exr(d.path("nan.exr"), {{"", &nan}});
  expect(d, file_env("nan.exr"), {"nan.exr", "texel (3, 2)", "NaN in G"});
  Image neg(4, 3);
  neg.at(1, 0) = Color(0.f, 0.f, -2.f);
  write_exr(d.path("neg.exr"), {{"", &neg}});
  expect(d, file_env("neg.exr"), {"neg.exr", "texel (1, 0)", "negative value in B"});
  Image inf(2, 2);
  inf.at(0, 1) = Color(INFINITY);
  write_exr(d.path("inf.exr"), {{"", &inf}});
  expect(d, file_env("inf.exr"), {"texel (0, 1)", "infinity in R"});

  // 0x0 cannot be written by OpenEXR (its header check refuses an empty data window), so a 1x1
  // file's data window is patched to max < min in its bytes: "dataWindow" box2i = 4 int32.
  Image one(1, 1);
  write_exr(d.path("one.exr"), {{"", &one}});
  std::string bytes = rendeq::testing::read_text(d.path("one.exr"));
  const std::size_t at = bytes.find(std::string("dataWindow\0box2i\0", 17));
  REQUIRE(at != std::string::npos);
  const std::size_t box = at + 17 + 4;  // after the name, the type and the size
  const std::int32_t empty[4] = {0, 0, -1, -1};
  bytes.replace(box, 16, reinterpret_cast<const char*>(empty), 16);
  d.write("empty.exr", bytes);
  const std::string msg = load_error(d, file_env("empty.exr"));
  INFO(msg);
  CHECK(msg.find("empty.exr") != std::string::npos);
  CHECK(msg.find("/lights/0/file") != std::string::npos);
  CHECK(msg.find("data window") != std::string::npos);  // OpenEXR's "Invalid data window in image header"

  // The keys.
  expect(d, R"({"type": "environment", "file": "good.exr", "radiance": 1})", {"/lights/0/radiance", "not both"});
  expect(d, R"({"type": "environment", "radiance": 1, "scale": 2})", {"/lights/0/scale", "'file'"});
  expect(d, R"({"type": "environment", "file": "good.exr", "scale": -1})", {"/lights/0/scale"});
  expect(d, R"({"type": "environment", "file": "good.exr", "rotate": {"axis": [0,0,0], "angle": 3}})",
         {"/lights/0/rotate/axis", "non-zero"});
  expect(d, R"({"type": "environment", "file": "good.exr", "rotation": {}})", {"/lights/0/rotation", "did you mean 'rotate'"});
  Image bright(2, 1);
  bright.at(1, 0) = Color(1e3f);
  write_exr(d.path("bright.exr"), {{"", &bright}});
  expect(d, R"({"type": "environment", "file": "bright.exr", "scale": 1e29})", {"/lights/0/file", "above the limit"});
}

TEST_CASE("environment map: the CLI exits non-zero on a missing map and writes nothing", "[envmap][badinput][cli]") {
  TempDir d("envmap-cli");
  const std::string scene = d.write("s.json", scene_with_env(file_env("nowhere/sky.exr")));
  std::string out;
  const int rc = rendeq::testing::run_command(std::string(RENDEQ_BINARY) + " render " + scene + " --spp 1 -o " +
                                              d.path("out.exr") + " --quiet", &out);
  INFO(out);
  CHECK(rc != 0);
  CHECK(out.find("nowhere/sky.exr") != std::string::npos);
  CHECK(out.find("/lights/0/file") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(d.path("out.exr")));
}
