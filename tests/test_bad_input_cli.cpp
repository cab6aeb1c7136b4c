// Bad input through the CLI: a one-line error naming file, place and problem, exit code 2, checked
// before the render starts, and no output file left behind (an existing one is left untouched).
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "cli_support.hpp"

using namespace rendeq::testing;
namespace fs = std::filesystem;

namespace {

struct BadInputDir : rendeq::testing::TempDir {
  BadInputDir() : rendeq::testing::TempDir("badinput") {}
};

const std::string kBin = RENDEQ_BINARY;
const std::string kSrc = RENDEQ_SOURCE_DIR;

struct Run {
  int rc;
  std::string err;
  double seconds;
};
Run run_rendeq(const std::string& args) {
  auto t0 = std::chrono::steady_clock::now();
  std::string out;
  int rc = run_command(kBin + " " + args, &out);
  return {rc, out, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

void expect_usage_error(const Run& r, const std::string& part) {
  INFO("stderr: " << r.err);
  CHECK(r.rc == 2);
  CHECK(r.err.find(part) != std::string::npos);
  // One line (CLI11's own messages may add a "Run with --help" line; ours are exactly one).
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') <= 2);
}

}  // namespace

TEST_CASE("CLI: a bad scene exits 2 with one line and leaves no output behind", "[badinput][sanitize]") {
  BadInputDir t;
  std::string bad = t.write("bad.json", R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fvo": 30}})");
  std::string out = (t.dir / "out.exr").string();
  std::string old = t.write("old.exr", "OLD IMAGE");
  Run r = run_rendeq("render " + bad + " -o " + out + " --png " + (t.dir / "out.png").string() + " --stats " +
                 (t.dir / "out.json").string() + " -q");
  INFO("stderr: " << r.err);
  CHECK(r.rc == 2);
  CHECK(r.err == "rendeq: " + bad + ": /camera/fvo: unknown key 'fvo' (did you mean 'fov'?)\n");
  CHECK(t.files() == std::vector<std::string>{"bad.json", "old.exr"});
  // An existing image is never overwritten by a failed run.
  r = run_rendeq("render " + bad + " -o " + old + " -q");
  CHECK(r.rc == 2);
  CHECK(read_text(old) == "OLD IMAGE");
  CHECK(t.files() == std::vector<std::string>{"bad.json", "old.exr"});
}

TEST_CASE("CLI: a missing scene file or mesh exits 2", "[badinput]") {
  BadInputDir t;
  expect_usage_error(run_rendeq("render " + (t.dir / "none.json").string() + " -o " + (t.dir / "o.exr").string() + " -q"),
                     "none.json: cannot open the scene file");
  std::string s = t.write("m.json", R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]},
    "shapes": [{"type": "mesh", "file": "nothere.obj"}]})");
  expect_usage_error(run_rendeq("render " + s + " -o " + (t.dir / "o.exr").string() + " -q"), "m.json: /shapes/0/file: mesh file '");
  CHECK(!fs::exists(t.dir / "o.exr"));
}

TEST_CASE("CLI: an unwritable output is refused before the render starts", "[badinput]") {
  BadInputDir t;
  const std::string scene = kSrc + "/scenes/cornell-box.json";
  // 2^24 spp at 256x256 would take days: a quick exit proves the check comes first.
  for (std::string opt : {std::string("-o /nonexistent-dir/out.exr"), "-o " + t.dir.string(),
                          "-o " + (t.dir / "ok.exr").string() + " --png /nonexistent-dir/p.png",
                          "-o " + (t.dir / "ok.exr").string() + " --stats /proc/rendeq-stats.json"}) {
    INFO(opt);
    Run r = run_rendeq("render " + scene + " --spp 16777216 -q " + opt);
    expect_usage_error(r, "rendeq: ");
    CHECK(r.seconds < 10.0);
    CHECK(!fs::exists(t.dir / "ok.exr"));
  }
  CHECK(t.files().empty());
}

TEST_CASE("CLI: CLI11's own errors map to exit code 2", "[badinput]") {
  const std::string scene = kSrc + "/scenes/cornell-box.json";
  expect_usage_error(run_rendeq("render " + scene + " --no-such-option"), "no-such-option");
  expect_usage_error(run_rendeq("render " + scene + " --spp abc"), "spp");
  expect_usage_error(run_rendeq("render " + scene + " --spp 0"), "spp");
  expect_usage_error(run_rendeq("render " + scene + " --integrator bogus"), "integrator");
  expect_usage_error(run_rendeq("render"), "scene");
  expect_usage_error(run_rendeq(""), "subcommand is required");
  expect_usage_error(run_rendeq("paint " + scene), "unknown command 'paint'; the commands: render");
  CHECK(run_rendeq("--version").rc == 0);
}

TEST_CASE("CLI: a 100000x100000 image is refused before it allocates", "[badinput][hard]") {
  BadInputDir t;
  const std::string scene = kSrc + "/scenes/cornell-box.json";
  const std::string out = " -o " + (t.dir / "big.exr").string() + " -q";
  // Under a 2 GB address-space limit: 1e10 pixels would need 240 GB for image and variance.
  const std::string limit = "ulimit -v 2000000; ";
  auto run_limited = [&](const std::string& args) {
    std::string o;
    int rc = run_command(limit + kBin + " " + args, &o);
    return Run{rc, o, 0.0};
  };
  expect_usage_error(run_limited("render " + scene + " --resolution 100000x100000" + out), "--resolution");
  std::string big = t.write("big.json", R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [100000, 100000]}})");
  expect_usage_error(run_limited("render " + big + out), "big.json: /camera/resolution/0: width must lie in [1, 65536], got 100000");
  // Each side within range, the product not: refused by the pixel-count limit.
  std::string wide = t.write("wide.json", R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [65536, 65536]}})");
  expect_usage_error(run_limited("render " + wide + out), "more than the limit of 2^28 pixels");
  expect_usage_error(run_limited("render " + scene + " --resolution 65536x65536" + out), "2^28 pixels");
  CHECK(!fs::exists(t.dir / "big.exr"));
}
