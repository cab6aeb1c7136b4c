// Nothing lost (issue 29): a second signal never cancels the write the first asked for; a checkpoint
// that cannot be written is a warning and the render still writes its output; --checkpoint names an
// .exr that is no input and no foreign file; a file-size limit is a failed write (exit 1), not a
// SIGXFSZ death; temporaries a killed run left are removed by the next run, and only those. Every
// process runs in the test's temporary directory.
#include <catch2/catch.hpp>
#include <sys/file.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include "rendeq/io/output.hpp"
#include "rendeq/io/partial.hpp"
#include "cli_process.hpp"
#include "cli_support.hpp"

using namespace rendeq;
using namespace rendeq::testing;
namespace fs = std::filesystem;

namespace {

const std::string kBin = RENDEQ_BINARY;
const std::string kBox = std::string(RENDEQ_SOURCE_DIR) + "/scenes/cornell-box.json";


std::string attr(const std::string& exr, const std::string& key) {
  std::map<std::string, std::string> attrs;
  read_exr(exr, "", &attrs);
  return attrs[key];
}

bool any_temporary(const TempDir& d) {
  for (auto& e : fs::recursive_directory_iterator(d.dir))
    if (e.path().extension() == ".tmp") return true;
  return false;
}

}  // namespace

TEST_CASE("two SIGTERMs at once (timeout's, to the child then its group) still write the render",
          "[stop][cli][issue29]") {
  for (int gap_ms : {0, 20, 150}) {  // within the pass that ends after the first: the old rendeq exited there
    TempDir d("twice-" + std::to_string(gap_ms));
    Proc p({"render", kBox, "--resolution", "64x64", "--spp", "100000", "--threads", "2", "-q", "--checkpoint",
            d.path("ck.exr"), "--checkpoint-every", "0", "-o", d.path("out.exr")},
           d.path("err.txt"));
    wait_for(d.path("ck.exr"));  // past the first pass
    sleep_s(0.3);
    kill(p.pid, SIGTERM);
    if (gap_ms) sleep_s(gap_ms / 1000.0);
    kill(p.pid, SIGTERM);
    const int rc = p.wait(20);
    INFO("gap " << gap_ms << " ms; stderr: " << p.err());
    CHECK(rc == 143);
    REQUIRE(fs::exists(d.path("out.exr")));
    CHECK(attr(d.path("out.exr"), "rendeq:stop_reason") == "interrupted");
    PartialInfo ck;
    read_partial(d.path("ck.exr"), ck);
    CHECK(std::to_string(ck.end) == attr(d.path("out.exr"), "rendeq:spp"));
    CHECK(!any_temporary(d));
  }
}

TEST_CASE("a checkpoint that cannot be written is a warning, the render goes on and writes its output",
          "[checkpoint][cli][issue29]") {
  TempDir d("ck-vanished");
  fs::create_directories(d.dir / "ckdir");
  Proc p({"render", kBox, "--resolution", "64x64", "--spp", "3000", "--threads", "2", "-q", "--checkpoint",
          d.path("ckdir/ck.exr"), "--checkpoint-every", "0", "--stats", d.path("st.json"), "-o", d.path("out.exr")},
         d.path("err.txt"));
  wait_for(d.path("ckdir/ck.exr"));
  // The checkpoint's directory vanishes (as a disk that fills up). rendeq may be writing the next
  // checkpoint's temporary into it meanwhile ("Directory not empty"): retry until it is gone.
  std::error_code ec;
  for (int i = 0; i < 1000 && fs::exists(d.dir / "ckdir"); ++i) fs::remove_all(d.dir / "ckdir", ec);
  REQUIRE_FALSE(fs::exists(d.dir / "ckdir"));
  const int rc = p.wait(120);
  const std::string err = p.err();
  INFO("stderr: " << err);
  CHECK(rc == 0);
  REQUIRE(fs::exists(d.path("out.exr")));
  CHECK(attr(d.path("out.exr"), "rendeq:spp") == "3000");
  CHECK(err.find("rendeq: warning: " + d.path("ckdir/ck.exr") + ": cannot") != std::string::npos);
  CHECK(err.find("the render goes on") != std::string::npos);
  const auto js = nlohmann::json::parse(read_text(d.path("st.json")));
  bool listed = false;
  for (const auto& w : js["warnings"]) listed |= w.get<std::string>().find("ck.exr: cannot") != std::string::npos;
  CHECK(listed);
  CHECK(!any_temporary(d));
}

TEST_CASE("the checkpoint is an .exr that is no input of the run and no foreign file", "[checkpoint][cli][issue29]") {
  TempDir d("ck-names");
  fs::copy_file(kBox, d.dir / "box.json");
  const std::string scene_text = read_text(d.path("box.json"));
  const std::string base = "render " + d.path("box.json") + " --resolution 8x8 --spp 2 -q -o " + d.path("o.exr");
  auto refused = [&](const std::string& ck, const std::string& part) {
    std::string err;
    const int rc = rendeq_cmd(base + " --checkpoint " + ck, &err);
    INFO(ck << " -> " << err);
    CHECK(rc == 2);
    CHECK(err.find(part) != std::string::npos);
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  };
  refused(d.path("ck.png"), "--checkpoint writes an OpenEXR");
  CHECK(!fs::exists(d.path("ck.png")));
  refused(d.path("box.json"), "input scene file");
  CHECK(read_text(d.path("box.json")) == scene_text);
  // An existing EXR that is not a checkpoint (an image, a partial render) is never replaced.
  REQUIRE(rendeq_cmd(base) == 0);
  fs::copy_file(d.path("o.exr"), d.path("image.exr"));
  const std::string image = read_text(d.path("image.exr"));
  refused(d.path("image.exr"), "not a rendeq checkpoint; rendeq does not overwrite it");
  CHECK(read_text(d.path("image.exr")) == image);
  REQUIRE(rendeq_cmd("render " + d.path("box.json") + " --resolution 8x8 --samples 0:2 -q -o " + d.path("part.exr")) == 0);
  refused(d.path("part.exr"), "not a rendeq checkpoint (a partial render)");
  // A real checkpoint is still offered to --resume.
  REQUIRE(rendeq_cmd(base + " --checkpoint " + d.path("ck.exr")) == 0);
  refused(d.path("ck.exr"), "continue it with --resume");
}

TEST_CASE("a file-size limit (ulimit -f) is a failed write, exit 1, no temporary left", "[outputs][cli][issue29]") {
  TempDir d("xfsz");
  const std::string old = d.write("o.exr", "OLD");
  std::string err;
  const int rc = run_command("cd '" + d.dir.string() + "' && ulimit -f 2 && exec " + kBin + " render " + kBox +
                                 " --resolution 64x64 --spp 1 -q -o o.exr",
                             &err);
  INFO(err);
  CHECK(rc == 1);
  CHECK(err.find("o.exr: cannot write (File too large); the previous o.exr is unchanged") != std::string::npos);
  CHECK(read_text(old) == "OLD");
  CHECK(d.files() == std::vector<std::string>{"o.exr"});
}

TEST_CASE("the temporaries a killed run left are removed by the next run, only its own", "[outputs][cli][issue29]") {
  TempDir d("stale");
  // Left by kill -9: rendeq's names for o.exr and ck.exr. Not its own: other names, another output's.
  for (const char* f : {".o.exr.0123456789ab.tmp", ".ck.exr.fedcba987654.tmp", ".o.exr.0123456789AB.tmp",
                        ".o.exr.0123.tmp", ".o.exr.0123456789ab.tmp.keep", ".p.exr.0123456789ab.tmp", "o.exr.tmp"})
    d.write(f, "x");
  // A temporary another running rendeq is writing holds its lock: it stays.
  const std::string live = d.write(".o.exr.aaaaaaaaaaaa.tmp", "being written");
  const int fd = ::open(live.c_str(), O_RDONLY | O_CLOEXEC);
  REQUIRE(::flock(fd, LOCK_EX) == 0);
  std::string err;
  const int rc = rendeq_cmd("render " + kBox + " --resolution 8x8 --spp 2 -q -o " + d.path("o.exr") + " --checkpoint " +
                                d.path("ck.exr"),
                            &err);
  ::close(fd);
  INFO(err);
  CHECK(rc == 0);
  CHECK(err.find("removed " + d.path(".o.exr.0123456789ab.tmp") + ", left by an interrupted write of " + d.path("o.exr")) !=
        std::string::npos);
  CHECK(d.files() == std::vector<std::string>{".o.exr.0123.tmp", ".o.exr.0123456789AB.tmp", ".o.exr.0123456789ab.tmp.keep",
                                              ".o.exr.aaaaaaaaaaaa.tmp", ".p.exr.0123456789ab.tmp", "ck.exr", "o.exr",
                                              "o.exr.tmp"});
  // Killed while writing the checkpoint it resumes from (--resume ck.exr --checkpoint ck.exr).
  d.write(".ck.exr.00000000beef.tmp", "x");
  REQUIRE(rendeq_cmd("render " + kBox + " --resolution 8x8 --spp 4 -q -o " + d.path("o.exr") + " --checkpoint " +
                         d.path("ck.exr") + " --resume " + d.path("ck.exr"),
                     &err) == 0);
  CHECK(!fs::exists(d.dir / ".ck.exr.00000000beef.tmp"));
}
