// Alpha masks in scene files and MTLs (docs/scene-format.md, "Alpha masks"; docs/textures.md, "Alpha
// masks"): the mask images (alpha channel, else grey, read linear), MTL map_d, and the bad inputs,
// refused naming the file, the place (JSON pointer or MTL line) and the problem.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include "cli_support.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/scene/alpha.hpp"
#include "rendeq/scene/loader.hpp"
#include "scene_error_support.hpp"

using namespace rendeq;
using rendeq::test::expect_scene_error;
using rendeq::test::scene_load_error;
using rendeq::testing::TempDir;

namespace {

// A 2 x 1 uncompressed 32-bit TGA, top-left origin [Truevision TGA 2.0 specification, image type 2]:
// texel 0 white and transparent, texel 1 black and opaque.
void write_tga(const std::string& path) {
  const unsigned char header[18] = {0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 1, 0, 32, 0x28};
  const unsigned char px[8] = {255, 255, 255, 0, 0, 0, 0, 255};  // B G R A
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(header), 18);
  f.write(reinterpret_cast<const char*>(px), 8);
}

std::string scene_with(const std::string& alpha, const std::string& shape = "") {
  const std::string quad = R"({"type": "quad", "vertices": [[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]], "material": "m"})";
  return R"({"camera": {"position": [0,0,4], "look_at": [0,0,0], "resolution": [8,8]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5, "alpha": )" + alpha + R"(}},
    "shapes": [)" + (shape.empty() ? quad : shape) + R"(],
    "lights": [{"type": "point", "position": [0,0,2], "intensity": 5}]})";
}

std::string load_error(const TempDir& d, const std::string& json) { return scene_load_error(json, d.path("scene.json")); }

void expect_error(const TempDir& d, const std::string& json, std::initializer_list<std::string> parts) {
  expect_scene_error(json, d.path("scene.json"), parts);
}

}  // namespace

TEST_CASE("alpha mask images: the alpha channel if there is one, else the grey level, read linear", "[alpha][texture]") {
  TempDir d("alpha-images");
  write_tga(d.path("a.tga"));
  auto a = read_alpha_image(d.path("a.tga"));
  REQUIRE(a->width == 2);
  CHECK(a->at(0, 0) == Color(0.f));  // transparent, though white
  CHECK(a->at(1, 0) == Color(1.f));  // opaque, though black
  write_png_rgb8(d.path("g.png"), 2, 1, {128, 128, 128, 255, 255, 255});
  auto g = read_alpha_image(d.path("g.png"));
  CHECK(g->at(0, 0).x == 128.f / 255.f);  // linear, not sRGB-decoded (0.2158)
  // The JSON mask and the stochastic test's extremes.
  auto s = load_scene_from_string(scene_with(R"({"texture": "a.tga", "wrap": "clamp"})"), d.path("scene.json"));
  const AlphaMask& m = *s->materials[0].alpha;
  CHECK(m.at(Vec2(0.1f, 0.5f)) == 0.f);
  CHECK(m.at(Vec2(0.9f, 0.5f)) == 1.f);
  const float o[3] = {0, 0, 1}, dir[3] = {0, 0, -1};
  CHECK(alpha_keeps(1.f, o, dir, 0, 0));
  CHECK(!alpha_keeps(0.f, o, dir, 0, 0));
  // A fraction alpha of rays (distinct directions) are kept: 10000 draws, 4 standard deviations.
  int kept = 0;
  for (int i = 0; i < 10000; ++i) {
    const float di[3] = {1e-4f * float(i), 0.f, -1.f};
    kept += alpha_keeps(0.3f, o, di, 0, 7);
  }
  CHECK(std::abs(kept - 3000) < 4 * std::sqrt(10000 * 0.3 * 0.7));
  CHECK(s->inputs.back() == d.path("a.tga"));
}

TEST_CASE("MTL map_d is the material's alpha mask, a missing map_d image names the MTL line", "[alpha][texture]") {
  TempDir d("alpha-mtl");
  write_tga(d.path("mask.tga"));
  d.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nusemtl m\nf 1/1 2/2 3/3\n");
  const std::string json = R"({"camera": {"position": [0.5,0.5,3], "look_at": [0.5,0.5,0], "resolution": [8,8]},
    "shapes": [{"type": "mesh", "file": "m.obj"}], "lights": [{"type": "point", "position": [0,0,2], "intensity": 5}]})";
  d.write("m.mtl", "newmtl m\nKd 0.5 0.5 0.5\nmap_d -s 2 2 mask.tga\n");
  auto s = load_scene_from_string(json, d.path("scene.json"));
  const auto it = std::find_if(s->materials.begin(), s->materials.end(), [](const Material& m) { return m.name == "m"; });
  REQUIRE(it != s->materials.end());
  REQUIRE(it->alpha);
  CHECK(it->alpha->tex->scale == Vec2(2.f));
  CHECK(it->alpha->at(Vec2(0.125f, 0.25f)) == 0.f);  // s scaled by 2: 0.25, the centre of texel 0 (transparent)
  for (const std::string& w : s->warnings) CHECK(w.find("map_d") == std::string::npos);
  d.write("m.mtl", "newmtl m\nKd 0.5 0.5 0.5\n\nmap_d holes.png\n");
  const std::string e = load_error(d, json);
  INFO(e);
  CHECK(e.find(d.path("m.mtl") + ":4: 'map_d' image '" + d.path("holes.png") + "' does not exist") != std::string::npos);
  // An OBJ without vt and a map_d: refused naming the shape.
  d.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
  d.write("m.mtl", "newmtl m\nKd 0.5 0.5 0.5\nmap_d mask.tga\n");
  const std::string e2 = load_error(d, json);
  INFO(e2);
  CHECK(e2.find("/shapes/0: material 'm' has an alpha texture but this shape has no texture coordinates") != std::string::npos);
}

TEST_CASE("bad alpha masks are refused naming the file, the JSON path and the problem", "[alpha][badinput]") {
  TempDir d("alpha-bad");
  expect_error(d, scene_with(R"({"texture": "holes.png"})"),
               {d.path("scene.json"), "/materials/m/alpha/texture", d.path("holes.png"), "does not exist"});
  d.write("text.png", "not an image");
  expect_error(d, scene_with(R"({"texture": "text.png"})"), {"/materials/m/alpha/texture", "text.png", "not an image"});
  expect_error(d, scene_with("1.5"), {d.path("scene.json"), "/materials/m/alpha"});
  expect_error(d, scene_with(R"({"texture": "a.png", "encoding": "srgb"})"), {"/materials/m/alpha", "encoding"});
  // A mask on a shape without texture coordinates; a constant alpha needs none.
  const std::string tri = R"({"type": "triangles", "vertices": [[0,0,0],[1,0,0],[0,1,0]], "indices": [0,1,2], "material": "m"})";
  expect_error(d, scene_with(R"({"checker": {"a": 0, "b": 1}})", tri),
               {d.path("scene.json"), "/shapes/0", "'m' has an alpha texture but this shape has no texture coordinates"});
  CHECK(load_error(d, scene_with("0.5", tri)).empty());
  // An emitter with a mask is refused (light sampling would choose points the mask removes).
  const std::string lit = R"({"type": "quad", "vertices": [[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]], "material": "m",
                             "emission": {"radiance": [1,1,1]}})";
  expect_error(d, scene_with("0.5", lit), {d.path("scene.json"), "/shapes/0", "alpha mask and this shape emits light"});
  expect_error(d, scene_with("0.5", R"({"type": "sphere", "material": "m", "emission": {"radiance": [1,1,1]}})"),
               {"/shapes/0", "emits light"});
}
