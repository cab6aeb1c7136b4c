// Files outside what the user named (issue 29, items 4, 5, 10): a scene reads only files under its own
// directory and the allowed paths (docs/scene-format.md, "Files a scene reads"), everywhere it names
// one (mesh files, textures, environment maps, alpha masks, mtllib, MTL maps, glTF buffers); every
// file it reads enters the render key; no input that is a FIFO blocks. Everything happens in a
// private temporary directory: the "outside" files are made there, beside the scene's subdirectory.
#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <algorithm>
#include <filesystem>
#include "rendeq/scene/loader.hpp"

#include "cli_support.hpp"

using namespace rendeq;
namespace fs = std::filesystem;

namespace {

const std::string kCamera = R"("camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]})";
const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";
const std::string kOutside = "is outside the scene's directory '";

// TMP/scene/ holds the scenes, TMP/outside/ the files they must not read.
struct Dirs : rendeq::testing::TempDir {
  Dirs() : rendeq::testing::TempDir("input-paths") {
    fs::create_directories(dir / "scene");
    fs::create_directories(dir / "outside");
  }
  std::string scene(const std::string& name) const { return path("scene/" + name); }
};

std::string load_error(const std::string& text, const std::string& name, const std::vector<std::string>& allow = {}) {
  LoadOptions lo;
  lo.commit = false;
  lo.allow_paths = allow;
  try {
    load_scene_from_string(text, name, lo);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

std::string mesh_scene(const std::string& file, const std::string& material = "") {
  return "{" + kCamera + R"(, "shapes": [{"type": "mesh", "file": ")" + file + "\"" + material + "}]}";
}

// A glTF triangle whose positions (36 bytes: three vec3 floats) are in the buffer `uri`.
std::string gltf(const std::string& uri) {
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "buffers": [{"uri": ")" + uri + R"(", "byteLength": 36}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}]})";
}
std::string triangle_bin(float x) {
  const float v[9] = {0, 0, 0, x, 0, 0, 0, 1, 0};
  return std::string(reinterpret_cast<const char*>(v), sizeof v);
}

void expect_parts(const std::string& msg, std::initializer_list<std::string> parts) {
  INFO("message: " << msg);
  REQUIRE(!msg.empty());
  CHECK(msg.find('\n') == std::string::npos);
  for (const auto& p : parts) CHECK(msg.find(p) != std::string::npos);
}

}  // namespace

TEST_CASE("input paths: scene files outside the scene's directory are refused", "[input-paths][sanitize]") {
  Dirs t;
  t.write("outside/m.obj", kTriangle);
  t.write("outside/m.mtl", "newmtl a\nKd 0.5 0.5 0.5\n");
  t.write("outside/t.png", "not read");
  const std::string s = t.scene("s.json");
  // A mesh by "..", by an absolute path, and through a symlink inside the scene's directory.
  expect_parts(load_error(mesh_scene("../outside/m.obj"), s), {"s.json: /shapes/0/file: mesh file '", "m.obj' " + kOutside});
  expect_parts(load_error(mesh_scene(t.path("outside/m.obj")), s), {"/shapes/0/file: mesh file", kOutside});
  fs::create_directory_symlink(t.dir / "outside", t.dir / "scene" / "link");
  expect_parts(load_error(mesh_scene("link/m.obj"), s), {"/shapes/0/file: mesh file", kOutside});
  // Textures, alpha masks, environment maps.
  const std::string tex = "{" + kCamera + R"(, "materials": {"m": {"type": "lambert", "albedo": {"texture": "../outside/t.png"}}}})";
  expect_parts(load_error(tex, s), {"/materials/m/albedo/texture: image '", kOutside});
  const std::string alpha =
      "{" + kCamera + R"(, "materials": {"m": {"type": "lambert", "alpha": {"texture": "../outside/t.png"}}}})";
  expect_parts(load_error(alpha, s), {"/materials/m/alpha/texture: image '", kOutside});
  const std::string env = "{" + kCamera + R"(, "lights": [{"type": "environment", "file": "../outside/sky.exr"}]})";
  expect_parts(load_error(env, s), {"/lights/0/file: environment map '", kOutside});
  // An OBJ inside naming an MTL outside; an MTL inside naming maps outside (absolute and "..").
  t.write("scene/a.obj", "mtllib ../outside/m.mtl\nusemtl a\n" + kTriangle);
  expect_parts(load_error(mesh_scene("a.obj"), s), {"a.obj: mtllib: material file '", kOutside});
  t.write("scene/b.obj", "mtllib b.mtl\nusemtl a\n" + kTriangle);
  t.write("scene/b.mtl", "newmtl a\nKd 0.5 0.5 0.5\nmap_Kd " + t.path("outside/t.png") + "\n");
  expect_parts(load_error(mesh_scene("b.obj"), s), {"b.mtl:3: 'map_Kd' image '", kOutside});
  t.write("scene/b.mtl", "newmtl a\nKd 0.5 0.5 0.5\nmap_d ../outside/t.png\n");
  expect_parts(load_error(mesh_scene("b.obj"), s), {"b.mtl:3: 'map_d' image '", kOutside});
  // Allowed with allow_paths (--allow-path): the mesh loads, through the symlink as well.
  CHECK(load_error(mesh_scene("../outside/m.obj"), s, {t.path("outside")}) == "");
  CHECK(load_error(mesh_scene("link/m.obj"), s, {t.path("outside")}) == "");
  CHECK(load_error(mesh_scene("a.obj"), s, {t.path("outside")}) == "");
  const std::string other = load_error(mesh_scene("../outside/m.obj"), s, {t.path("scene")});
  expect_parts(other, {kOutside, "and the allowed paths '"});
  expect_parts(load_error(mesh_scene("m.obj"), s, {t.path("nowhere")}), {"allowed path '", "nowhere' cannot be resolved"});
  // Inside: a subdirectory, and ".." that stays inside.
  fs::create_directories(t.dir / "scene" / "sub");
  t.write("scene/sub/m.obj", kTriangle);
  CHECK(load_error(mesh_scene("sub/../sub/m.obj"), s) == "");
}

TEST_CASE("input paths: glTF buffers outside the scene's directory are refused before Assimp reads them", "[input-paths][sanitize]") {
  Dirs t;
  const std::string s = t.scene("s.json");
  t.write("outside/tri.bin", triangle_bin(1));
  t.write("scene/out.gltf", gltf("../outside/tri.bin"));
  expect_parts(load_error(mesh_scene("out.gltf"), s), {"out.gltf: cannot read '", "tri.bin': it " + kOutside});
  // A long way up: refused by the path alone (nothing there is opened).
  t.write("scene/up.gltf", gltf("../../../../../../../../../../outside/tri.bin"));
  expect_parts(load_error(mesh_scene("up.gltf"), s), {"up.gltf: cannot read '", kOutside});
  CHECK(load_error(mesh_scene("out.gltf"), s, {t.path("outside")}) == "");
  // Inside: loads, and the buffer is one of the scene's inputs (the render key hashes them).
  t.write("scene/tri.bin", triangle_bin(1));
  t.write("scene/in.gltf", gltf("tri.bin"));
  LoadOptions lo;
  lo.commit = false;
  auto scene = load_scene_from_string(mesh_scene("in.gltf"), s, lo);
  const auto& in = scene->inputs;
  CHECK(std::count_if(in.begin(), in.end(), [](const std::string& f) { return f.find("tri.bin") != std::string::npos; }) == 1);
  CHECK(std::count_if(in.begin(), in.end(), [](const std::string& f) { return f.find("in.gltf") != std::string::npos; }) == 1);
}

TEST_CASE("input paths: every shipped scene reads only files under its directory", "[input-paths]") {
  const fs::path src = RENDEQ_SOURCE_DIR;
  int n = 0;
  for (const char* d : {"scenes", "tests/data", "reference"}) {
    if (!fs::exists(src / d)) continue;
    for (const auto& e : fs::recursive_directory_iterator(src / d)) {
      if (e.path().extension() != ".json") continue;
      LoadOptions lo;
      lo.commit = false;
      std::string err;
      try {
        load_scene(e.path().string(), lo);
      } catch (const SceneError& x) {
        err = x.what();  // some fixtures are bad on purpose: only the rule matters here
      }
      INFO(e.path() << ": " << err);
      CHECK(err.find(kOutside) == std::string::npos);
      ++n;
    }
  }
  CHECK(n > 20);
}

namespace {
using rendeq::testing::rendeq_cli_timed;
}  // namespace

TEST_CASE("input paths CLI: --allow-path, and a FIFO as glTF buffer", "[input-paths]") {
  Dirs t;
  t.write("outside/tri.bin", triangle_bin(1));
  const std::string s = t.write("scene/s.json", "{" + kCamera + R"(, "shapes": [{"type": "mesh", "file": "m.gltf"}],
    "lights": [{"type": "point", "position": [0, 0, 2], "intensity": 1}]})");
  t.write("scene/m.gltf", gltf("../outside/tri.bin"));
  const std::string out = " -o " + t.path("o.exr") + " -q --spp 1";
  rendeq::testing::CliRun r = rendeq_cli_timed("render " + s + out);
  INFO(r.out);
  CHECK(r.rc == 2);
  CHECK(r.out.find("m.gltf: cannot read '") != std::string::npos);
  CHECK(r.out.find(kOutside) != std::string::npos);
  CHECK(!fs::exists(t.path("o.exr")));
  rendeq::testing::CliRun ok = rendeq_cli_timed("render " + s + out + " --allow-path " + t.path("outside"));
  INFO(ok.out);
  CHECK(ok.rc == 0);
  REQUIRE(::mkfifo(t.path("scene/fifo.bin").c_str(), 0600) == 0);
  t.write("scene/m.gltf", gltf("fifo.bin"));
  rendeq::testing::CliRun f = rendeq_cli_timed("render " + s + " -o " + t.path("f.exr") + " -q --spp 1");
  INFO(f.out);
  CHECK(f.rc == 2);
  CHECK(f.out.find("fifo.bin': it is not a regular file (a FIFO)") != std::string::npos);
}

TEST_CASE("input paths CLI: a glTF buffer changed between two parts is another scene", "[input-paths]") {
  Dirs t;
  const std::string s = t.write("scene/s.json", "{" + kCamera + R"(, "shapes": [{"type": "mesh", "file": "m.gltf"}],
    "lights": [{"type": "point", "position": [0, 0, 2], "intensity": 1}]})");
  t.write("scene/m.gltf", gltf("tri.bin"));
  t.write("scene/tri.bin", triangle_bin(1));
  const std::string base = "render " + s + " -q --spp 4 ";
  REQUIRE(rendeq_cli_timed(base + "--samples 0:2 -o " + t.path("a.exr")).rc == 0);
  REQUIRE(rendeq_cli_timed(base + "--checkpoint " + t.path("ck.exr") + " -o " + t.path("c.exr")).rc == 0);
  t.write("scene/tri.bin", triangle_bin(0.5f));  // the same glTF, other geometry
  REQUIRE(rendeq_cli_timed(base + "--samples 2:4 -o " + t.path("b.exr")).rc == 0);
  rendeq::testing::CliRun m = rendeq_cli_timed("merge " + t.path("a.exr") + " " + t.path("b.exr") + " -o " + t.path("m.exr"));
  INFO(m.out);
  CHECK(m.rc == 2);
  CHECK(m.out.find("was rendered from a different scene or with different settings") != std::string::npos);
  rendeq::testing::CliRun r = rendeq_cli_timed("render " + s + " -q --spp 8 --resume " + t.path("ck.exr") + " -o " + t.path("r.exr"));
  INFO(r.out);
  CHECK(r.rc == 2);
  CHECK(r.out.find("a checkpoint of another render") != std::string::npos);
}
