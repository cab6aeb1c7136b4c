// Parse time and declared sizes (issue 29, items 11 and 12): a scene's JSON parses in linear time,
// and every input's declared size is checked before it is read or allocated. Small files that declare
// huge sizes (or sparse files), all in a private temporary directory; nothing large is allocated.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include "rendeq/film/image.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/io/partial.hpp"
#include "rendeq/scene/loader.hpp"
#include "cli_support.hpp"
#include "scene_error_support.hpp"

using namespace rendeq;
using namespace rendeq::test;
namespace fs = std::filesystem;

namespace {

const std::string kPlain = R"("camera": {"position": [0,1,4], "look_at": [0,0,0], "resolution": [4,4]},
  "lights": [{"type": "point", "position": [0,2,0], "intensity": 1}])";

std::string load_error_of(const std::string& path) { return scene_file_error(path); }

std::string le32(std::uint32_t v) {
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i) s[std::size_t(i)] = char((v >> (8 * i)) & 0xff);
  return s;
}

}  // namespace

// nlohmann-json's callback parser is quadratic in the object-valued keys of one object (215 s for
// 160,000, 2.2 MB); the parse with duplicate-key detection must stay linear.
TEST_CASE("an object of 160,000 object-valued keys parses in linear time", "[limits][json]") {
  std::string big = "{";
  for (int i = 0; i < 160000; ++i) big += (i ? ",\"k" : "\"k") + std::to_string(i) + "\": {\"a\": 1}";
  const auto t0 = std::chrono::steady_clock::now();
  CHECK(scene_load_error("{" + kPlain + ", \"comment\": " + big + "}}", "big.json").empty());
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO("parsed in " << secs << " s");
  CHECK(secs < 5.0);  // about 0.3 s; the quadratic parse took minutes
  // The duplicate-key check still works, with its pointer, at the end of the big object.
  expect_scene_error("{" + kPlain + ", \"comment\": " + big + ", \"k5\": {\"a\": [1, {\"b\": 2, \"b\": 3}]}}}", "big.json",
                     {"big.json: /comment/k5: duplicate key 'k5'"});
  expect_scene_error("{" + kPlain + ", \"comment\": {\"x\": [0, {\"b\": 2, \"b\": 3}]}}", "d.json",
                     {"d.json: /comment/x/1/b: duplicate key 'b'"});
  // A syntax error after a duplicate is reported as the syntax error, with its line and column.
  expect_scene_error("{\"a\": 1, \"a\": 2,\n  ]", "s.json", {"s.json:2:3: syntax error"});
}

TEST_CASE("mesh files' declared sizes are checked before they are read", "[limits][mesh][badinput]") {
  rendeq::testing::TempDir t("declared-sizes");
  auto scene = [&](const std::string& mesh) {
    return t.write("s.json", "{" + kPlain + R"(, "shapes": [{"type": "mesh", "file": ")" + mesh + "\"}]}");
  };
  // A 28-byte .glb whose JSON chunk claims 0xfffffff0 bytes (ran 32 s at 4.2 GB).
  t.write("huge.glb", "glTF" + le32(2) + le32(28) + le32(0xfffffff0u) + "JSON" + std::string(8, ' '));
  std::string msg = load_error_of(scene("huge.glb"));
  INFO(msg);
  CHECK(msg.find(t.path("huge.glb") + ": the chunk at byte 12 declares 4294967280 bytes, more than the file's "
                 "remaining 8") != std::string::npos);
  t.write("len.glb", "glTF" + le32(2) + le32(4000000) + le32(4) + "JSON" + "{}  ");
  msg = load_error_of(scene("len.glb"));
  CHECK(msg.find("its header declares 4000000 bytes, the file has 24") != std::string::npos);
  // A sparse 3 GiB PLY is refused by its size, not read.
  t.write("big.ply", "ply\nformat ascii 1.0\n");
  fs::resize_file(t.path("big.ply"), 3ull << 30);
  msg = load_error_of(scene("big.ply"));
  CHECK(msg.find("it is 3221225472 bytes, more than the limit of 2 GiB") != std::string::npos);
  // An OBJ whose first line never ends (a 7 GB file of NUL bytes reached 14.7 GB): 17 MiB here.
  t.write("nul.obj", std::string(17u << 20, '\0'));
  msg = load_error_of(scene("nul.obj"));
  CHECK(msg.find(t.path("nul.obj") + ":1: the line is longer than the limit of 16 MiB") != std::string::npos);
  t.write("long.mtl", "newmtl a\n" + std::string(17u << 20, 'x') + "\n");
  t.write("m.obj", "mtllib long.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
  msg = load_error_of(scene("m.obj"));
  CAPTURE(msg);
  CHECK(msg.find("long.mtl:2: the line is longer than the limit of 16 MiB") != std::string::npos);
}

TEST_CASE("an image's declared size is checked before it is decoded", "[limits][texture][badinput]") {
  rendeq::testing::TempDir t("declared-images");
  // A PNG header declaring 100000 x 100000 (was "unknown image type"): signature, IHDR length, type,
  // width, height, depth, colour type, ... (the CRC is not needed to be refused).
  auto be32 = [](std::uint32_t v) {
    std::string s(4, '\0');
    for (int i = 0; i < 4; ++i) s[std::size_t(i)] = char((v >> (24 - 8 * i)) & 0xff);
    return s;
  };
  t.write("big.png", std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + "IHDR" + be32(100000) + be32(100000) +
                         std::string("\x08\x02\x00\x00\x00", 5) + be32(0));
  const std::string path = t.write("s.json", "{" + kPlain + R"(, "materials": {"m": {"type": "lambert", "albedo": {"texture": "big.png"}}},
      "shapes": [{"type": "quad", "material": "m", "vertices": [[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]]}]})");
  const std::string msg = load_error_of(path);
  INFO(msg);
  CHECK(msg.find("big.png") != std::string::npos);
  CHECK(msg.find("has 100000x100000 texels, more than the limit of 134217728") != std::string::npos);
}

// compare and report read whole EXRs: a small file may declare 12000 x 12000 pixels (3.4 GB). The data
// window is patched into a 4x4 EXR's header; it is refused before the pixels are read.
TEST_CASE("compare and report refuse an EXR whose data window is too big", "[limits][compare][badinput]") {
  rendeq::testing::TempDir t("declared-exr");
  Image small(4, 4);
  write_exr(t.path("small.exr"), {{"", &small}});
  std::string bytes = rendeq::testing::read_text(t.path("small.exr"));
  const std::string tag = std::string("dataWindow\0box2i\0", 17);
  const std::size_t at = bytes.find(tag);
  REQUIRE(at != std::string::npos);
  bytes.replace(at + tag.size() + 4 + 8, 8, le32(11999) + le32(11999));  // after the size: xMin yMin xMax yMax
  t.write("big.exr", bytes + std::string(8192, '\0'));  // room for the 750 line offsets OpenEXR reads first
  CHECK_NOTHROW(read_exr(t.path("small.exr")));
  try {
    read_exr(t.path("big.exr"));
    FAIL("read");
  } catch (const IoError& e) {
    INFO(e.what());
    CHECK(std::string(e.what()) == t.path("big.exr") + ": its data window is 12000x12000 pixels, more than the limit "
                                                        "of 134217728 (2^27) pixels");
  }
}

// Issue 29, item 9: stb_image does not check a paletted PNG's indices against its palette (it read
// its uninitialised palette: nondeterministic texels). A 2x1 PNG with one palette entry, its IDAT a
// stored (uncompressed) deflate block [RFC 1950, RFC 1951 sec. 3.2.4]; stb_image skips the CRCs.
TEST_CASE("a PNG palette index beyond the palette is refused", "[limits][texture][badinput]") {
  rendeq::testing::TempDir t("palette");
  auto be32 = [](std::uint32_t v) {
    std::string s(4, '\0');
    for (int i = 0; i < 4; ++i) s[std::size_t(i)] = char((v >> (24 - 8 * i)) & 0xff);
    return s;
  };
  auto chunk = [&](const std::string& type, const std::string& data) { return be32(std::uint32_t(data.size())) + type + data + be32(0); };
  auto png = [&](unsigned char second) {
    const std::string row = std::string("\0\0", 2) + char(second);  // filter 0, indices 0 and `second`
    const std::string idat = std::string("\x78\x01\x01\x03\x00\xfc\xff", 7) + row + be32(0);
    return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", be32(2) + be32(1) + std::string("\x08\x03\x00\x00\x00", 5)) +
           chunk("PLTE", std::string("\x80\x40\x20", 3)) + chunk("IDAT", idat) + chunk("IEND", "");
  };
  auto scene = [&](const std::string& png_name) {
    return t.write("s.json", "{" + kPlain + R"(, "materials": {"m": {"type": "lambert", "albedo": {"texture": ")" + png_name +
                                 R"("}}}, "shapes": [{"type": "quad", "material": "m", "vertices": [[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]]}]})");
  };
  t.write("good.png", png(0));
  CHECK(load_error_of(scene("good.png")).empty());
  t.write("bad.png", png(5));
  const std::string msg = load_error_of(scene("bad.png"));
  INFO(msg);
  CHECK(msg.find("bad.png") != std::string::npos);
  CHECK(msg.find("texel (1, 0) has a palette index beyond the PNG's palette of 1 entries") != std::string::npos);
}

TEST_CASE("an allocation that fails ends with one clear line and exit 1 at once", "[limits][badinput]") {
  // The film of 4096 x 4096 pixels (2.4 GB of sums) under a 1.5 GB address-space limit (ulimit -v, this
  // process alone): std::bad_alloc, caught in main. Without the catch: std::terminate, exit 134.
  rendeq::testing::TempDir t("bad-alloc");
  const std::string box = std::string(RENDEQ_SOURCE_DIR) + "/scenes/cornell-box.json";
  const std::string cmd = std::string(RENDEQ_BINARY) + " render " + box + " -q --spp 1 -o " + t.path("o.exr");
  std::string out;
  REQUIRE(rendeq::testing::run_command("ulimit -v 1500000; " + cmd + " --resolution 16x16 2>&1", &out) == 0);
  fs::remove(t.path("o.exr"));
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = rendeq::testing::run_command("ulimit -v 1500000; " + cmd + " --resolution 4096x4096 2>&1", &out);
  INFO(out);
  CHECK(rc == 1);
  CHECK(out == "rendeq: out of memory: an allocation failed (the input or the render needs more memory than is "
               "available)\n");
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 20.0);
  CHECK_FALSE(fs::exists(t.path("o.exr")));
}
