// The effect ladder, run through the CLI: every rung is written, and the last rung is the plain
// path-traced render with the same seed, bit for bit.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include "rendeq/io/output.hpp"
#include <map>
#include <nlohmann/json.hpp>
#include "cli_support.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;
namespace fs = std::filesystem;

TEST_CASE("ladder: seven rungs, the last equals the plain path-traced render", "[ladder][cli]") {
  fs::path dir = rendeq::test::test_temp_path("rendeq-test-ladder");
  fs::remove_all(dir);
  const std::string scene = source_path("scenes/cornell-box-spheres.json");
  std::string cmd = std::string(RENDEQ_BINARY) + " ladder " + scene + " -o " + dir.string() +
                    " --resolution 24x24 --spp 4 --ref-spp 16 --seed 9 > /dev/null 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(fs::exists(dir / "ladder.md"));
  CHECK(fs::exists(dir / "ladder.csv"));
  CHECK(fs::exists(dir / "ladder-strip.png"));
  // ladder.json (what `rendeq report` reads) holds ladder.md's text and table, cell for cell.
  const auto js = nlohmann::json::parse(rendeq::testing::read_text((dir / "ladder.json").string()));
  const std::string md = rendeq::testing::read_text((dir / "ladder.md").string());
  REQUIRE(js["blocks"].size() == 2);
  CHECK(md.rfind(js["blocks"][0]["text"].get<std::string>() + "\n\n| rung |", 0) == 0);
  CHECK(js["blocks"][1]["rows"].size() == 7);
  for (const auto& row : js["blocks"][1]["rows"]) {
    std::string line = "\n|";
    for (const auto& c : row) line += " " + c.get<std::string>() + " |";
    CHECK(md.find(line + "\n") != std::string::npos);
  }
  for (int i = 1; i <= 7; ++i) {
    bool found = false;
    for (auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().rfind(std::to_string(i) + "-", 0) == 0) found = true;
    CHECK(found);
  }
  std::string plain = (dir / "plain.exr").string();
  cmd = std::string(RENDEQ_BINARY) + " render " + scene + " -q --resolution 24x24 --spp 4 --seed 9 -o " + plain;
  REQUIRE(std::system(cmd.c_str()) == 0);
  Image a = read_exr((dir / "7-full.exr").string()), b = read_exr(plain);
  REQUIRE(a.px.size() == b.px.size());
  CHECK(std::memcmp(a.px.data(), b.px.data(), a.px.size() * sizeof(Color)) == 0);
  // The rendered reference is by the best estimator for the scene: bdpt for the box with spheres
  // (a small light seen through a mirror), recorded in its header and named in the table.
  std::map<std::string, std::string> attrs;
  read_exr((dir / "reference.exr").string(), "", &attrs);
  CHECK(attrs["rendeq:integrator"] == "bdpt");
  CHECK(rendeq::testing::read_text((dir / "ladder.md").string()).find("a bdpt reference at 16 spp (auto: ") != std::string::npos);
  // The unshadowed direct rung differs from the shadowed one (the switch really acts).
  Image u = read_exr((dir / "4-direct-unshadowed.exr").string()), s = read_exr((dir / "5-direct.exr").string());
  CHECK(std::memcmp(u.px.data(), s.px.data(), u.px.size() * sizeof(Color)) != 0);
}
