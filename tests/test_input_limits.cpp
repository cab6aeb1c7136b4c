// Input safety (issue 12, items 6, 7, 9, 10): input files that are not regular files or are too big,
// the bounded "did you mean", escaped echoes, integers, emission that would make every sample
// non-finite, and --resolution overflow. Everything happens in a private temporary directory; FIFOs
// and device nodes are made there (mkfifo, mknod), never taken from the system's /dev.
#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include "rendeq/bsdf/common.hpp"
#include "rendeq/input/input.hpp"
#include "rendeq/scene/loader.hpp"

#include "cli_support.hpp"
#include "scene_error_support.hpp"

using namespace rendeq;
namespace fs = std::filesystem;

namespace {

// The temporary directory with FIFOs and device nodes made in it.
struct InputDir : rendeq::testing::TempDir {
  InputDir() : rendeq::testing::TempDir("inputs") {}
  std::string fifo(const std::string& name) const {
    REQUIRE(::mkfifo(path(name).c_str(), 0600) == 0);
    return path(name);
  }
  // A character device like /dev/zero (1, 5), or "" (with a warning) where mknod is not allowed.
  std::string zero_device(const std::string& name) const {
    if (::mknod(path(name).c_str(), S_IFCHR | 0600, makedev(1, 5)) != 0) {
      WARN("mknod not permitted (not root?): the device cases are skipped");
      return "";
    }
    return path(name);
  }
};

const std::string kCamera = R"("camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]})";

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The message of the SceneError that loading `path` (or the text, named `name`) raises; "" if none.
std::string load_file_error(const std::string& path) { return rendeq::test::scene_file_error(path); }
std::string load_text_error(const std::string& text, const std::string& name) {
  return rendeq::test::scene_load_error(text, name);
}

void expect_parts(const std::string& msg, std::initializer_list<std::string> parts) {
  INFO("message: " << msg);
  REQUIRE(!msg.empty());
  CHECK(msg.find('\n') == std::string::npos);
  for (const auto& p : parts) CHECK(msg.find(p) != std::string::npos);
}

std::string mesh_scene(const std::string& obj) {
  return "{" + kCamera + R"(, "shapes": [{"type": "mesh", "file": ")" + obj + "\"}]}";
}

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

}  // namespace

TEST_CASE("inputs: a FIFO as scene, OBJ or MTL is refused at once, never opened", "[inputs][sanitize]") {
  InputDir t;
  // Opening a FIFO for reading blocks until a writer comes: any hang here is the bug.
  auto t0 = std::chrono::steady_clock::now();
  expect_parts(load_file_error(t.fifo("scene.json")), {"scene.json: cannot open the scene file: it is not a regular file (a FIFO)"});
  t.fifo("mesh.obj");
  const std::string scene = t.path("s.json");
  expect_parts(load_text_error(mesh_scene("mesh.obj"), scene),
               {"s.json: /shapes/0/file: mesh file '", "mesh.obj' is not a regular file (a FIFO)"});
  t.fifo("m.mtl");
  t.write("uses.obj", "mtllib m.mtl\n" + kTriangle);
  expect_parts(load_text_error(mesh_scene("uses.obj"), scene),
               {"uses.obj: mtllib: material file '", "m.mtl' is not a regular file (a FIFO)"});
  CHECK(seconds_since(t0) < 2.0);
}

TEST_CASE("inputs: a device node as scene, OBJ or MTL is 'not a regular file', not 'does not exist'", "[inputs][sanitize]") {
  InputDir t;
  const std::string zero = t.zero_device("zero");
  if (zero.empty()) return;
  // Read to the end, /dev/zero grew to 780 MB and ended in bad_alloc.
  expect_parts(load_file_error(zero), {"zero: cannot open the scene file: it is not a regular file (a character device)"});
  const std::string scene = t.path("s.json");
  expect_parts(load_text_error(mesh_scene("zero"), scene), {"mesh file '", "zero' is not a regular file (a character device)"});
  t.write("uses.obj", "mtllib zero\n" + kTriangle);
  expect_parts(load_text_error(mesh_scene("uses.obj"), scene),
               {"uses.obj: mtllib: material file '", "zero' is not a regular file (a character device)"});
}

TEST_CASE("inputs: a directory or a missing file is named as such", "[inputs][sanitize]") {
  InputDir t;
  fs::create_directories(t.dir / "d.json");
  // Today's message was a JSON syntax error at 1:1.
  expect_parts(load_file_error(t.path("d.json")), {"d.json: cannot open the scene file: it is a directory"});
  expect_parts(load_file_error(t.path("none.json")), {"none.json: cannot open the scene file: it does not exist"});
  fs::create_directories(t.dir / "d.obj");
  expect_parts(load_text_error(mesh_scene("d.obj"), t.path("s.json")), {"mesh file '", "d.obj' is a directory"});
  fs::create_directories(t.dir / "d.mtl");
  t.write("uses.obj", "mtllib d.mtl\n" + kTriangle);
  expect_parts(load_text_error(mesh_scene("uses.obj"), t.path("s.json")), {"material file '", "d.mtl' is a directory"});
}

TEST_CASE("inputs: a scene or MTL over the size limit is refused before it is read", "[inputs][sanitize]") {
  InputDir t;
  // Sparse files (resize_file is ftruncate): no disk is used, and nothing is read.
  std::ofstream(t.dir / "big.json").close();
  fs::resize_file(t.dir / "big.json", kMaxSceneBytes + 1);
  auto t0 = std::chrono::steady_clock::now();
  expect_parts(load_file_error(t.path("big.json")),
               {"big.json: cannot open the scene file: it is 67108865 bytes, more than the limit of 64 MiB for a scene file"});
  std::ofstream(t.dir / "big.mtl").close();
  fs::resize_file(t.dir / "big.mtl", kMaxMtlBytes + 1);
  t.write("uses.obj", "mtllib big.mtl\n" + kTriangle);
  expect_parts(load_text_error(mesh_scene("uses.obj"), t.path("s.json")),
               {"material file '", "big.mtl' is 268435457 bytes, more than the limit of 256 MiB for an MTL file"});
  CHECK(seconds_since(t0) < 2.0);
  // Exactly at the limit is read (and then fails as JSON: 64 MiB of zero bytes).
  fs::resize_file(t.dir / "big.json", kMaxSceneBytes);
  expect_parts(load_file_error(t.path("big.json")), {"big.json:1:1: syntax error"});
}

TEST_CASE("inputs: every file read is recorded in Scene::inputs, each once", "[inputs][sanitize]") {
  InputDir t;
  t.write("a.mtl", "newmtl a\nKd 0.5 0.5 0.5\n");
  t.write("uses.obj", "mtllib a.mtl\nusemtl a\n" + kTriangle);
  const std::string scene = t.write("s.json", mesh_scene("uses.obj"));
  LoadOptions lo;
  lo.commit = false;
  auto s = load_scene(scene, lo);
  CHECK(s->inputs == std::vector<std::string>{scene, t.path("uses.obj"), t.path("a.mtl")});
  // The MTL's material was read from the text already read.
  CHECK(std::any_of(s->materials.begin(), s->materials.end(), [](const Material& m) { return m.name == "a"; }));
}

namespace {
// The reference the bounded suggester must agree with: the full Levenshtein table [Wagner & Fischer
// 1974] for every candidate, the first closest within max(3, |name|/2).
std::string closest_name(std::string_view name, const std::vector<std::string>& candidates) {
  auto lev = [](std::string_view a, std::string_view b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
      for (std::size_t j = 1; j <= b.size(); ++j)
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    return d[a.size()][b.size()];
  };
  std::string best;
  std::size_t best_d = std::max<std::size_t>(3, name.size() / 2) + 1;
  for (auto& c : candidates)
    if (std::size_t d = lev(name, c); d < best_d) best_d = d, best = c;
  return best;
}
}  // namespace

TEST_CASE("inputs: the suggester agrees with a full Levenshtein table on short names and is bounded on long ones", "[inputs][sanitize]") {
  std::mt19937 rng(12);
  auto word = [&](int max_len) {
    std::string w(std::size_t(rng() % std::uint32_t(max_len + 1)), 'a');
    for (char& c : w) c = char('a' + rng() % 4);
    return w;
  };
  for (int k = 0; k < 2000; ++k) {
    std::vector<std::string> cands;
    for (int i = 0; i < 6; ++i) cands.push_back(word(12));
    std::string name = word(12);
    INFO(name);
    CHECK(suggest_name(name, cands) == closest_name(name, cands));
  }
  CHECK(suggest_name("albdo", {"albedo", "type"}) == "albedo");
  CHECK(suggest_name(std::string(65, 'a'), {std::string(64, 'a')}).empty());  // longer than 64: none
}

TEST_CASE("inputs: an unknown 40 KB name in a 240 KB scene is reported at once", "[inputs][sanitize]") {
  // Five materials and one reference, each name 40 KB: the old suggester computed five 40000^2
  // Levenshtein tables (25 s). The bound is generous (2 s, for a loaded CI machine or a sanitizer
  // build); the bounded suggester takes milliseconds.
  std::string text = "{" + kCamera + R"(, "materials": {)";
  for (int i = 0; i < 5; ++i) text += (i ? ", \"" : "\"") + std::string(40000, char('a' + i)) + R"(": {"type": "lambert"})";
  const std::string unknown = std::string(39999, 'a') + "z";
  text += R"(}, "shapes": [{"type": "sphere", "material": ")" + unknown + "\"}], \"" + std::string(40000, 'k') + "\": 1}";
  REQUIRE(text.size() > 240000);
  auto t0 = std::chrono::steady_clock::now();
  std::string msg = load_text_error(text, "long.json");
  CHECK(seconds_since(t0) < 2.0);
  // The unknown top-level key comes first; the echo is cut to 64 bytes.
  expect_parts(msg, {"long.json: /kkkk", "unknown key 'kkkk", "... (40000 bytes)"});
  CHECK(msg.size() < 400);
  text.replace(text.rfind(", \"kkkk"), 3 + 40000 + 4, "");  // the key: , "kkkk...": 1
  t0 = std::chrono::steady_clock::now();
  msg = load_text_error(text, "long.json");
  CHECK(seconds_since(t0) < 2.0);
  expect_parts(msg, {"long.json: /shapes/0/material: unknown material 'aaaa", "... (40000 bytes)"});
  CHECK(msg.find("did you mean") == std::string::npos);
}

TEST_CASE("inputs: control bytes and invalid UTF-8 are escaped in messages", "[inputs][sanitize]") {
  // ESC [ 2 J clears a terminal; BEL rings; a newline would split the one-line message.
  std::string msg = load_text_error("{" + kCamera + ", \"x\\u001b[2J\\u0007\\ny\": 1}", "ctl.json");
  expect_parts(msg, {"ctl.json: /x\\x1b[2J\\x07\\x0ay: unknown key 'x\\x1b[2J\\x07\\x0ay'"});
  CHECK(msg.find('\x1b') == std::string::npos);
  CHECK(msg.find('\x07') == std::string::npos);
  msg = load_text_error("{" + kCamera + ", \"shapes\": [{\"type\": \"sph\\u001bere\"}]}", "ctl.json");
  expect_parts(msg, {"unknown shape type 'sph\\x1bere' (did you mean 'sphere'?)"});
  CHECK(msg.find('\x1b') == std::string::npos);
  // In an OBJ: an invalid UTF-8 byte (0xff), DEL and ESC in a vertex component; valid UTF-8 stays.
  InputDir t;
  t.write("ctl.obj", "v 0 0 \xff\x7f\x1b\xc3\xa9\n" + kTriangle);
  msg = load_text_error(mesh_scene("ctl.obj"), t.path("s.json"));
  expect_parts(msg, {"ctl.obj:1: vertex component '\\xff\\x7f\\x1b\xc3\xa9' is not a finite number"});
  CHECK(msg.find('\x1b') == std::string::npos);
  CHECK(printable("a\tb\xe2\x82\xac\xe2\x82") == "a\\x09b\xe2\x82\xac\\xe2\\x82");  // a cut sequence is escaped
}

TEST_CASE("inputs: an integer given as 1.5 is 'must be an integer'", "[inputs][sanitize]") {
  std::string msg = load_text_error("{" + kCamera + R"(, "shapes": [{"type": "triangles",
      "vertices": [[0,0,0],[1,0,0],[0,1,0]], "indices": [0, 1.5, 2]}]})", "int.json");
  expect_parts(msg, {"int.json: /shapes/0/indices/1: index must be an integer, got 1.5"});
  msg = load_text_error(R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 2.25]}})", "int.json");
  expect_parts(msg, {"int.json: /camera/resolution/1: resolution must be a whole number of pixels (an integer), got 2.25"});
  InputDir t;
  t.write("i.mtl", "newmtl a\nillum 1.5\n");
  t.write("i.obj", "mtllib i.mtl\n" + kTriangle);
  expect_parts(load_text_error(mesh_scene("i.obj"), t.path("s.json")), {"i.mtl:2: 'illum' must be an integer, got 1.5"});
}

TEST_CASE("inputs: emission that makes every sample non-finite is refused", "[inputs][sanitize]") {
  // 3e38 passed the single-precision check; radiance x throughput / pdf overflowed to inf and NaN:
  // a black image with exit code 0.
  auto with = [](const std::string& extra) { return "{" + kCamera + ", " + extra + "}"; };
  expect_parts(load_text_error(with(R"("shapes": [{"type": "sphere", "emission": {"radiance": [1, 3e38, 1]}}])"), "e.json"),
               {"e.json: /shapes/0/emission/radiance: radiance 3e+38 is above the limit of 1e30"});
  expect_parts(load_text_error(with(R"("lights": [{"type": "point", "position": [0, 1, 0], "intensity": 2e30}])"), "e.json"),
               {"e.json: /lights/0/intensity: intensity 2e+30 is above the limit of 1e30"});
  expect_parts(load_text_error(with(R"("lights": [{"type": "directional", "direction": [0, -1, 0], "irradiance": 1e31}])"), "e.json"),
               {"e.json: /lights/0/irradiance: irradiance 1e+31 is above the limit of 1e30"});
  expect_parts(load_text_error(with(R"("lights": [{"type": "environment", "radiance": 1e38}])"), "e.json"),
               {"e.json: /lights/0/radiance: radiance 1e+38 is above the limit of 1e30"});
  CHECK(load_text_error(with(R"("shapes": [{"type": "sphere", "emission": {"radiance": 1e30}}])"), "e.json").empty());
  InputDir t;
  t.write("ke.mtl", "newmtl a\nKe 1 1e31 1\n");
  t.write("ke.obj", "mtllib ke.mtl\nusemtl a\n" + kTriangle);
  expect_parts(load_text_error(mesh_scene("ke.obj"), t.path("s.json")), {"ke.mtl:2: 'Ke' value 1e31 is above the limit of 1e30"});
}

namespace {
struct Run {
  int rc;
  std::string err;
  double seconds;
};
Run rendeq_cli(const std::string& args) {
  auto t0 = std::chrono::steady_clock::now();
  std::string out;
  // timeout: a hang (the FIFO bug) fails the test instead of stalling the suite.
  int rc = rendeq::testing::run_command("timeout 20 " + std::string(RENDEQ_BINARY) + " " + args, &out);
  return {rc, out, seconds_since(t0)};
}
}  // namespace

TEST_CASE("inputs CLI: a FIFO, a device or a directory as scene exits 2 at once", "[inputs]") {
  InputDir t;
  const std::string out = " -o " + t.path("o.exr") + " -q";
  std::vector<std::pair<std::string, std::string>> cases{{t.fifo("f.json"), "is not a regular file (a FIFO)"},
                                                         {t.path("d.json"), "is a directory"}};
  fs::create_directories(t.dir / "d.json");
  if (std::string z = t.zero_device("z.json"); !z.empty()) cases.push_back({z, "is not a regular file (a character device)"});
  for (const auto& [scene, part] : cases) {
    Run r = rendeq_cli("render " + scene + out);
    INFO("stderr: " << r.err);
    CHECK(r.rc == 2);
    CHECK(r.err == "rendeq: " + scene + ": cannot open the scene file: it " + part + "\n");
    CHECK(r.seconds < 10.0);
  }
  CHECK(!fs::exists(t.dir / "o.exr"));
}

TEST_CASE("inputs CLI: --resolution is parsed with overflow detection", "[inputs]") {
  InputDir t;
  const std::string scene = std::string(RENDEQ_SOURCE_DIR) + "/scenes/cornell-box.json";
  const std::string out = " -o " + t.path("o.exr") + " -q --spp 1";
  // sscanf's %d wrapped 4294967297 to 1: a 1x1 render with exit code 0.
  for (std::string bad : {"4294967297x1", "1x4294967297", "99999999999999999999x2", "+8x8", "' 8x8'", "'8x 8'",
                          "'8x8 '", "-8x8", "8x-8", "8x", "x8", "8", "8x8x8", "8y8", "0x8", "65537x1"}) {
    INFO(bad);
    Run r = rendeq_cli("render " + scene + " --resolution " + bad + out);
    CHECK(r.rc == 2);
    CHECK(r.err.find("--resolution") != std::string::npos);
  }
  CHECK(!fs::exists(t.dir / "o.exr"));
  Run r = rendeq_cli("render " + scene + " --resolution 4X3" + out);
  INFO("stderr: " << r.err);
  CHECK(r.rc == 0);
  CHECK(fs::exists(t.dir / "o.exr"));
}

TEST_CASE("inputs CLI: emission of 3e38 exits 2 instead of rendering black", "[inputs]") {
  InputDir t;
  const std::string scene = t.write("e.json", "{" + kCamera + R"(, "shapes": [{"type": "sphere", "emission": {"radiance": 3e38}}]})");
  Run r = rendeq_cli("render " + scene + " -o " + t.path("o.exr") + " -q --spp 1");
  INFO("stderr: " << r.err);
  CHECK(r.rc == 2);
  CHECK(r.err.find(scene + ": /shapes/0/emission/radiance: radiance 3e+38 is above the limit of 1e30") != std::string::npos);
  CHECK(!fs::exists(t.dir / "o.exr"));
}
