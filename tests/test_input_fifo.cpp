// Inputs that other libraries open by name never block on a FIFO (issue 29, item 10; docs/robustness.md,
// "Errors and exit codes"): --resume, merge parts and compared images are checked with stat() first.
// The FIFO is made in the test's temporary directory; a timeout turns a hang into a failure.
#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <filesystem>

#include "cli_support.hpp"

namespace fs = std::filesystem;

namespace {
using rendeq::testing::rendeq_cli_timed;
}  // namespace

TEST_CASE("inputs CLI: a FIFO as --resume, merge part or compared image exits 2 at once", "[input-fifo][inputs]") {
  rendeq::testing::TempDir t("input-fifo");
  REQUIRE(::mkfifo(t.path("f.exr").c_str(), 0600) == 0);
  const std::string f = t.path("f.exr");
  const std::string scene = std::string(RENDEQ_SOURCE_DIR) + "/scenes/cornell-box.json";
  rendeq::testing::CliRun r = rendeq_cli_timed("render " + scene + " -q --spp 2 --resolution 4x4 --resume " + f + " -o " + t.path("o.exr"));
  INFO(r.out);
  CHECK(r.rc == 2);
  CHECK(r.out == "rendeq: " + f + ": cannot open the partial render: it is not a regular file (a FIFO)\n");
  rendeq::testing::CliRun m = rendeq_cli_timed("merge " + f + " -o " + t.path("m.exr"));
  INFO(m.out);
  CHECK(m.rc == 2);
  CHECK(m.out == "rendeq: " + f + ": cannot open the partial render: it is not a regular file (a FIFO)\n");
  rendeq::testing::CliRun c = rendeq_cli_timed("compare " + f + " " + f);
  INFO(c.out);
  CHECK(c.rc == 2);
  CHECK(c.out.find(f + ": cannot open the image: it is not a regular file (a FIFO)") != std::string::npos);
  CHECK(!fs::exists(t.path("o.exr")));
  CHECK(!fs::exists(t.path("m.exr")));
}
