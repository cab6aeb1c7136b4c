// Inputs that other libraries open by name never block on a FIFO (issue 29, item 10; docs/robustness.md,
// "Errors and exit codes"): --resume, merge parts and compared images are checked with stat() first.
// The FIFO is made in the test's temporary directory; a timeout turns a hang into a failure.
#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <filesystem>

#include "cli_support.hpp"

namespace fs = std::filesystem;

namespace {
struct Run {
  int rc;
  std::string err;
};
Run rendeq_cli(const std::string& args) {
  std::string out;
  int rc = rendeq::testing::run_command("timeout 20 " + std::string(RENDEQ_BINARY) + " " + args + " 2>&1", &out);
  return {rc, out};
}
}  // namespace

TEST_CASE("inputs CLI: a FIFO as --resume, merge part or compared image exits 2 at once", "[input-fifo][inputs]") {
  rendeq::testing::TempDir t("input-fifo");
  REQUIRE(::mkfifo(t.path("f.exr").c_str(), 0600) == 0);
  const std::string f = t.path("f.exr");
  const std::string scene = std::string(RENDEQ_SOURCE_DIR) + "/scenes/cornell-box.json";
  Run r = rendeq_cli("render " + scene + " -q --spp 2 --resolution 4x4 --resume " + f + " -o " + t.path("o.exr"));
  INFO(r.err);
  CHECK(r.rc == 2);
  CHECK(r.err == "rendeq: " + f + ": cannot open the partial render: it is not a regular file (a FIFO)\n");
  Run m = rendeq_cli("merge " + f + " -o " + t.path("m.exr"));
  INFO(m.err);
  CHECK(m.rc == 2);
  CHECK(m.err == "rendeq: " + f + ": cannot open the partial render: it is not a regular file (a FIFO)\n");
  Run c = rendeq_cli("compare " + f + " " + f);
  INFO(c.err);
  CHECK(c.rc == 2);
  CHECK(c.err.find(f + ": cannot open the image: it is not a regular file (a FIFO)") != std::string::npos);
  CHECK(!fs::exists(t.path("o.exr")));
  CHECK(!fs::exists(t.path("m.exr")));
}
