// rendeq report reads only what it found under DIR (issue 29, item 3; docs/report.md): a compare JSON
// naming a heat map outside DIR, or a file that is no PNG, gets a warning, not its bytes in the page;
// a compare JSON with a value of the wrong type is skipped with a warning naming it; file names
// embedded in the page's data cannot end or comment out the script. The "outside" file is made in
// the test's temporary directory, beside DIR.
#include <catch2/catch.hpp>
#include <filesystem>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using rendeq::testing::read_text;

namespace {
rendeq::testing::CliRun rendeq_cli(const std::string& args) { return rendeq::testing::rendeq_cli_timed(args, 60); }
const std::string kSecret = "rendeq-secret-000000", kSecretBase64 = "cmVuZGVxLXNlY3JldC0wMDAwMDA=";
}  // namespace

TEST_CASE("report: reads only verified images under DIR, skips bad compare JSON, escapes script names", "[report]") {
  rendeq::testing::TempDir t("report-inputs");
  fs::create_directories(t.dir / "out");
  t.write("secret.txt", kSecret);
  t.write("out/fake.png", kSecret);
  const std::string scene = std::string(RENDEQ_SOURCE_DIR) + "/scenes/cornell-box.json";
  REQUIRE(rendeq_cli("render " + scene + " -q --spp 1 --resolution 4x4 -o " + t.path("out/a.exr")).rc == 0);
  fs::copy_file(t.dir / "out" / "a.exr", t.dir / "out" / "<!--<script>.exr");
  const std::string overall = R"("overall": {"rmse": 0.1, "rel_rmse": 0.1, "relmse": 0.01, "mae": 0.1, "psnr": 20})";
  const std::string pair = R"({"image": "a.exr", "reference": "<!--<script>.exr", )" + overall;
  t.write("out/outside.json", pair + R"(, "heatmap": {"file": "../secret.txt", "max": 1}})");
  t.write("out/absolute.json", pair + R"(, "heatmap": {"file": ")" + t.path("secret.txt") + R"(", "max": 1}})");
  t.write("out/fake.json", pair + R"(, "heatmap": {"file": "fake.png", "max": 1}})");
  t.write("out/typed.json", R"({"image": "a.exr", "reference": "a.exr", "overall": {"rmse": "small"}})");
  rendeq::testing::CliRun r = rendeq_cli("report " + t.path("out") + " -o " + t.path("r.html"));
  INFO(r.out);
  REQUIRE(r.rc == 0);
  const std::string html = read_text(t.path("r.html"));
  CHECK(html.find(kSecretBase64) == std::string::npos);
  CHECK(html.find(kSecret) == std::string::npos);
  CHECK(r.out.find("outside.json: its heat map '../secret.txt' is not a file under the report's directory") != std::string::npos);
  CHECK(r.out.find("absolute.json: its heat map '" + t.path("secret.txt") + "' is not a file under") != std::string::npos);
  CHECK(r.out.find("fake.json: its heat map ") != std::string::npos);
  CHECK(r.out.find("fake.png: is not a PNG file") != std::string::npos);
  CHECK(r.out.find("typed.json: not a compare JSON as rendeq writes it (type must be number, but is string): skipped") !=
        std::string::npos);
  CHECK(r.out.find("[json.exception") == std::string::npos);
  // The page's data holds the name as \u003c!--\u003cscript\u003e.exr; the page makes text nodes of it.
  const std::size_t script = html.find("const DATA = ");
  REQUIRE(script != std::string::npos);
  CHECK(html.find("<!--") == std::string::npos);
  CHECK(html.find("<script>.exr") == std::string::npos);
  CHECK(html.find(R"("name":"\u003c!--\u003cscript\u003e.exr")", script) != std::string::npos);
  CHECK(html.find(R"("title":"a.exr against \u003c!--\u003cscript\u003e.exr")", script) != std::string::npos);
}
