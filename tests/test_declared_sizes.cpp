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

std::string load_error_of(const std::string& path) {
  LoadOptions lo;
  lo.commit = false;
  try {
    load_scene(path, lo);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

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
