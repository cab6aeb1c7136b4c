// Partial renders and merge: three uneven sample ranges merge into the single-run image, bit for
// bit (exact fixed-point sums); gaps, overlaps and parts of other scenes or seeds are refused.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include "rendeq/io/output.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;
namespace fs = std::filesystem;

namespace {
int sh(const std::string& args) {
  std::string cmd = std::string(RENDEQ_BINARY) + " " + args + " > /dev/null 2>&1";
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST_CASE("merge of three uneven sample ranges equals the single run, bit for bit", "[merge][cli]") {
  fs::path d = rendeq::test::test_temp_path("rendeq-test-merge");
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string scene = source_path("scenes/cornell-box-spheres.json");
  const std::string common = " -q --resolution 20x20 --seed 17 ";
  auto p = [&](const std::string& f) { return (d / f).string(); };
  REQUIRE(sh("render " + scene + common + "--spp 11 --variance -o " + p("full.exr")) == 0);
  REQUIRE(sh("render " + scene + common + "--samples 0:2 -o " + p("a.exr")) == 0);
  REQUIRE(sh("render " + scene + common + "--samples 2:9 -o " + p("b.exr")) == 0);
  REQUIRE(sh("render " + scene + common + "--samples 9:11 -o " + p("c.exr")) == 0);
  REQUIRE(sh("merge " + p("c.exr") + " " + p("a.exr") + " " + p("b.exr") + " --variance -o " + p("merged.exr")) == 0);
  Image full = read_exr(p("full.exr")), merged = read_exr(p("merged.exr"));
  REQUIRE(full.px.size() == merged.px.size());
  CHECK(std::memcmp(full.px.data(), merged.px.data(), full.px.size() * sizeof(Color)) == 0);
  // The error estimate (the two sobol replicas' sums travel in the parts) is the same too.
  Image vfull = read_exr(p("full.exr"), "variance."), vmerged = read_exr(p("merged.exr"), "variance.");
  CHECK(std::memcmp(vfull.px.data(), vmerged.px.data(), vfull.px.size() * sizeof(Color)) == 0);
  // A part made with the other sampler is refused.
  REQUIRE(sh("render " + scene + common + "--sampler independent --samples 9:11 -o " + p("indep.exr")) == 0);
  CHECK(sh("merge " + p("a.exr") + " " + p("b.exr") + " " + p("indep.exr") + " -o " + p("i.exr")) == 2);
  CHECK_FALSE(fs::exists(d / "i.exr"));

  // Refused: a gap, an overlap, another seed, another scene; nothing is written.
  CHECK(sh("merge " + p("a.exr") + " " + p("c.exr") + " -o " + p("gap.exr")) == 2);
  CHECK(sh("merge " + p("a.exr") + " " + p("b.exr") + " " + p("b.exr") + " " + p("c.exr") + " -o " + p("ov.exr")) == 2);
  REQUIRE(sh("render " + scene + " -q --resolution 20x20 --seed 18 --samples 9:11 -o " + p("seed.exr")) == 0);
  CHECK(sh("merge " + p("a.exr") + " " + p("b.exr") + " " + p("seed.exr") + " -o " + p("s.exr")) == 2);
  REQUIRE(sh("render " + source_path("scenes/cornell-box.json") + common + "--samples 9:11 -o " + p("other.exr")) == 0);
  CHECK(sh("merge " + p("a.exr") + " " + p("b.exr") + " " + p("other.exr") + " -o " + p("o.exr")) == 2);
  CHECK(sh("merge " + p("full.exr") + " -o " + p("notpartial.exr")) == 2);
  for (const char* f : {"gap.exr", "ov.exr", "s.exr", "o.exr", "notpartial.exr"}) CHECK_FALSE(fs::exists(d / f));
}
