// Nothing read that should not be (issue 29): a partial render or checkpoint carries a checksum of its
// header and sums, so an edited sample count or a flipped bit anywhere is refused (exit 2), as are a
// data window that is not the image's, parts of another build (every part records its build) and
// sums that no samples can give, by resume and by merge alike.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include "rendeq/io/output.hpp"
#include "rendeq/io/partial.hpp"
#include "cli_support.hpp"

using namespace rendeq;
using namespace rendeq::testing;
namespace fs = std::filesystem;

namespace {

const std::string kBin = RENDEQ_BINARY;
const std::string kBox = std::string(RENDEQ_SOURCE_DIR) + "/scenes/cornell-box.json";


void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// The offset of the value of header attribute `name` of type `type` in an EXR's bytes
// (name \0 type \0 int32 size, then the value [OpenEXR file layout, "Header"]).
std::size_t attribute_value(const std::string& exr, const std::string& name, const std::string& type) {
  const std::string tag = name + std::string(1, '\0') + type + std::string(1, '\0');
  const std::size_t at = exr.find(tag);
  REQUIRE(at != std::string::npos);
  return at + tag.size() + 4;
}

void expect_refused(const std::string& args, const std::string& part) {
  std::string err;
  const int rc = rendeq_cmd(args, &err);
  INFO(args << " -> " << err);
  CHECK(rc == 2);
  CHECK(err.find(part) != std::string::npos);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
}

}  // namespace

TEST_CASE("a checkpoint whose header or sums were changed is refused, by resume and merge", "[checkpoint][merge][cli][issue29]") {
  TempDir d("partial-checksum");
  const std::string base = "render " + kBox + " --resolution 16x16 --threads 1 -q --seed 5 ";
  REQUIRE(rendeq_cmd(base + "--spp 16 --checkpoint " + d.path("ck.exr") + " -o " + d.path("a.exr")) == 0);
  const std::string good = read_text(d.path("ck.exr"));
  // samples_end "16" made "36": resumed to 64 spp it gave an image 31 % darker labelled 64 spp.
  std::string bad = good;
  const std::size_t end = attribute_value(bad, "rendeq:samples_end", "string");
  REQUIRE(bad.substr(end, 2) == "16");
  bad[end] = '3';
  write_bytes(d.path("edited.exr"), bad);
  expect_refused(base + "--spp 64 --resume " + d.path("edited.exr") + " -o " + d.path("b.exr"),
                 "edited.exr: its checksum does not match its header and sums");
  expect_refused("merge " + d.path("edited.exr") + " -o " + d.path("m.exr"), "its checksum does not match");
  // A flipped bit in the data window: exit 2, not 1.
  bad = good;
  bad[attribute_value(bad, "dataWindow", "box2i") + 8] ^= 0x04;  // max.x
  write_bytes(d.path("window.exr"), bad);
  expect_refused(base + "--spp 64 --resume " + d.path("window.exr") + " -o " + d.path("b.exr"), "window.exr: ");
  expect_refused("merge " + d.path("window.exr") + " -o " + d.path("m.exr"), "window.exr: ");
  bad = good;
  bad[attribute_value(bad, "dataWindow", "box2i")] ^= 0x01;  // min.x 0 -> 1
  write_bytes(d.path("window.exr"), bad);
  expect_refused("merge " + d.path("window.exr") + " -o " + d.path("m.exr"), "window.exr: ");
  CHECK(!fs::exists(d.path("b.exr")));
  CHECK(!fs::exists(d.path("m.exr")));
  // The untouched checkpoint resumes.
  REQUIRE(rendeq_cmd(base + "--spp 64 --resume " + d.path("ck.exr") + " -o " + d.path("b.exr")) == 0);
}

TEST_CASE("merge checks the build of every part, as resume does", "[merge][cli][issue29]") {
  TempDir d("partial-build");
  const std::string base = "render " + kBox + " --resolution 8x8 --threads 1 -q --seed 5 ";
  REQUIRE(rendeq_cmd(base + "--samples 0:2 -o " + d.path("a.exr")) == 0);
  REQUIRE(rendeq_cmd(base + "--samples 2:4 -o " + d.path("b.exr")) == 0);
  PartialInfo info;
  Film film = read_partial(d.path("b.exr"), info);
  CHECK(!info.build.empty());  // --samples parts record their build
  REQUIRE(rendeq_cmd("merge " + d.path("a.exr") + " " + d.path("b.exr") + " -o " + d.path("m.exr")) == 0);
  info.build = "0123456789abcdef";
  write_partial(d.path("other.exr"), film, info);
  expect_refused("merge " + d.path("a.exr") + " " + d.path("other.exr") + " -o " + d.path("o.exr"),
                 "by build 0123456789abcdef");
  info.build.clear();
  write_partial(d.path("none.exr"), film, info);
  expect_refused("merge " + d.path("a.exr") + " " + d.path("none.exr") + " -o " + d.path("o.exr"), "records no build");
  CHECK(!fs::exists(d.path("o.exr")));
}

TEST_CASE("sums that no samples can give are refused", "[merge][checkpoint][cli][issue29]") {
  TempDir d("partial-sums");
  REQUIRE(rendeq_cmd("render " + kBox + " --resolution 8x8 --threads 1 -q --samples 0:4 -o " + d.path("a.exr")) == 0);
  PartialInfo info;
  const Film film = read_partial(d.path("a.exr"), info);
  std::size_t lit = 0;  // a pixel with light in it
  while (lit < film.size() && film.sums(lit).s[1] == 0) ++lit;
  REQUIRE(lit < film.size());
  auto refused = [&](const char* what, auto change) {
    Film f = film;
    change(f.sums(lit));
    write_partial(d.path("bad.exr"), f, info);  // a consistent checksum: only the sums are wrong
    INFO(what);
    expect_refused("merge " + d.path("bad.exr") + " -o " + d.path("m.exr"), "impossible sums for 4 samples");
    expect_refused("render " + kBox + " --resolution 8x8 --threads 1 -q --spp 8 --resume " + d.path("bad.exr") +
                       " -o " + d.path("r.exr"),
                   "impossible sums");
  };
  refused("odd above the sum", [](PixelSums& p) { p.odd[1] = p.s[1] + 1; });
  refused("no squares", [](PixelSums& p) { p.s2[1] = 0; });
  refused("above 2^35 per sample", [](PixelSums& p) { p.s[1] = p.odd[1] + (u128(3) << 99); });
  refused("squares above 2^70 per sample", [](PixelSums& p) { p.s2[1] = u128(5) << 102; });
  CHECK(!fs::exists(d.path("m.exr")));
  CHECK(!fs::exists(d.path("r.exr")));
}
