// Stopping and resuming (issue 12, docs/accuracy.md, "Stopping a render", "Checkpoints and resume"):
// SIGINT and SIGTERM write what is done with its true sample count; a partial records the range it really
// holds; a checkpoint resumed after kill -9 gives the image of one uninterrupted run, bit for bit; a
// checkpoint of another render is refused. Every process runs in a temporary directory.
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <thread>
#include "rendeq/io/output.hpp"
#include "rendeq/io/partial.hpp"
#include "cli_process.hpp"
#include "cli_support.hpp"

using namespace rendeq;
using namespace rendeq::testing;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kBin = RENDEQ_BINARY;
const std::string kBox = std::string(RENDEQ_SOURCE_DIR) + "/scenes/cornell-box.json";

// A temporary directory; d / "name" is the path of a file in it.
struct Dir : TempDir {
  explicit Dir(const std::string& tag) : TempDir("stop-" + tag) {}
  std::string operator/(const std::string& n) const { return path(n); }
};

std::map<std::string, std::string> exr_attrs(const std::string& path, Image* img = nullptr) {
  std::map<std::string, std::string> attrs;
  Image i = read_exr(path, "", &attrs);
  if (img) *img = i;
  return attrs;
}

bool same_pixels(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height) return false;
  return std::memcmp(a.px.data(), b.px.data(), a.px.size() * sizeof(a.px[0])) == 0;
}

// A render of the Cornell box that takes seconds: 64x64 and many samples.
// With a checkpoint after every pass beside `out` (NAME.ck.exr), to know when the first pass is done.
std::vector<std::string> long_render(const std::string& out, int spp = 100000) {
  return {"render", kBox, "--resolution", "64x64", "--spp", std::to_string(spp), "--threads", "2", "-q",
          "--checkpoint", out + ".ck.exr", "--checkpoint-every", "0", "-o", out};
}

}  // namespace

TEST_CASE("SIGTERM and SIGINT write the render done so far with its true spp, exit 128 + signal", "[stop][cli]") {
  for (int sig : {SIGTERM, SIGINT}) {
    Dir d("sig" + std::to_string(sig));
    auto args = long_render(d / "out.exr");
    if (sig == SIGINT) *(std::find(args.begin(), args.end(), "--spp")) = "--time", args[5] = "60";  // progressive
    Proc p(args, d / "err.txt");
    wait_for(d / "out.exr.ck.exr");
    sleep_s(0.5);
    kill(p.pid, sig);
    const int rc = p.wait(20);
    INFO("signal " << sig << ", stderr: " << p.err());
    CHECK(rc == 128 + sig);
    REQUIRE(fs::exists(d / "out.exr"));
    auto attrs = exr_attrs(d / "out.exr");
    const int spp = std::stoi(attrs["rendeq:spp"]);
    CHECK(spp > 0);
    CHECK(spp < 100000);
    CHECK(attrs["rendeq:stop_reason"] == "interrupted");
    // No temporary left behind; the checkpoint holds the same samples.
    CHECK(d.files() == std::vector<std::string>{"err.txt", "out.exr", "out.exr.ck.exr"});
    PartialInfo ck;
    read_partial(d / "out.exr.ck.exr", ck);
    CHECK(ck.end == std::uint64_t(spp));
  }
}

TEST_CASE("an interrupted partial render records the range it holds, merge refuses the gap", "[stop][cli][merge]") {
  Dir d("partial");
  auto args = long_render(d / "a.exr");
  args.insert(args.end(), {"--samples", "0:100000"});
  args.erase(std::find(args.begin(), args.end(), "--spp"), std::find(args.begin(), args.end(), "--spp") + 2);
  Proc p(args, d / "err.txt");
  wait_for(d / "a.exr.ck.exr");
  sleep_s(0.5);
  kill(p.pid, SIGINT);
  const int rc = p.wait(20);
  INFO("stderr: " << p.err());
  CHECK(rc == 130);
  PartialInfo info;
  Film f = read_partial(d / "a.exr", info);
  CHECK(info.begin == 0);
  CHECK(info.end > 0);
  CHECK(info.end < 100000);
  // The rest of the range [100000, 100001) would leave a gap: refused, naming the missing samples.
  std::string err;
  REQUIRE(rendeq_cmd("render " + kBox + " --resolution 64x64 --threads 2 -q --samples 100000:100001 -o " + (d / "b.exr")) == 0);
  CHECK(rendeq_cmd("merge " + (d / "a.exr") + " " + (d / "b.exr") + " -o " + (d / "m.exr") + " 2>&1", &err) == 2);
  CHECK(err.find("are missing") != std::string::npos);
  CHECK(!fs::exists(d / "m.exr"));
  // On its own it merges into an image of exactly the samples it holds.
  REQUIRE(rendeq_cmd("merge " + (d / "a.exr") + " -o " + (d / "m.exr") + " 2>&1", &err) == 0);
  CHECK(exr_attrs(d / "m.exr")["rendeq:spp"] == std::to_string(info.end));
}

TEST_CASE("a SIGINT inherited as ignored stays ignored", "[stop][cli]") {
  Dir d("ignored");
  Proc p(long_render(d / "out.exr", 600), d / "err.txt", /*ignore_int=*/true);
  wait_for(d / "out.exr.ck.exr");
  kill(p.pid, SIGINT);
  const int rc = p.wait(120);
  INFO("stderr: " << p.err());
  CHECK(rc == 0);
  CHECK(exr_attrs(d / "out.exr")["rendeq:spp"] == "600");
}

TEST_CASE("the first pass of a big image is cut promptly, by one signal or two, nothing is written, the old output stays",
          "[stop][cli]") {
  for (int signals : {1, 2}) {
    Dir d("firstpass" + std::to_string(signals));
    {
      std::ofstream(d / "out.exr") << "previous output";
    }
    // One sample of 2048x2048 takes seconds; one signal cuts the pass at the next tile, a second exits at once.
    Proc p({"render", kBox, "--resolution", "2048x2048", "--spp", "4", "--threads", "2", "-q", "-o", d / "out.exr"},
           d / "err.txt");
    sleep_s(1.0);
    for (int i = 0; i < signals; ++i) kill(p.pid, SIGINT);
    auto t0 = Clock::now();
    const int rc = p.wait(30);
    const double after = std::chrono::duration<double>(Clock::now() - t0).count();
    INFO(signals << " signal(s); stderr: " << p.err());
    CHECK(rc == 130);
    CHECK(after < 3.0);  // the pass itself takes several seconds on 2 cores
    CHECK(read_text(d / "out.exr") == "previous output");
    CHECK(d.files() == std::vector<std::string>{"err.txt", "out.exr"});  // no temporary left
  }
}

TEST_CASE("a signal to any other command leaves no temporary behind", "[stop][cli]") {
  // converge writes files all along (cached renders, tables): SIGTERM at a few times, none left over.
  // The Cornell box with a reference of 2048 spp (about 1 s) and series that run for seconds after it
  // (the furnace converged within 1.3 s once its reference was cached).
  for (double when : {0.7, 1.3, 2.1}) {
    Dir d("converge" + std::to_string(int(when * 10)));
    Proc p({"converge", kBox, "--resolution", "32x32", "--ref-spp", "2048", "--ref-error", "0.001",
            "--max-time", "30", "--max-spp", "65536", "--threads", "2", "-o", d / "out"},
           d / "err.txt");
    sleep_s(when);
    kill(p.pid, SIGTERM);
    const int rc = p.wait(20);
    INFO("SIGTERM at " << when << " s; stderr: " << p.err());
    CHECK(rc == 143);
    for (auto& e : fs::recursive_directory_iterator(d.dir)) CHECK(e.path().extension() != ".tmp");
  }
}

TEST_CASE("kill -9 at a random time, resume: bit-identical to one uninterrupted render", "[stop][cli][checkpoint]") {
  Dir d("resume");
  const std::string common = "render " + kBox + " --resolution 64x64 --spp 1500 --seed 11 --threads 2 -q --variance";
  REQUIRE(rendeq_cmd(common + " -o " + (d / "one.exr")) == 0);
  std::mt19937 rng(20261216);  // fixed seed: the kill times are reproducible
  for (int trial = 0; trial < 2; ++trial) {
    fs::remove(d / "ck.exr");
    const double when = std::uniform_real_distribution<double>(0.4, 1.6)(rng);
    Proc p({"render", kBox, "--resolution", "64x64", "--spp", "1500", "--seed", "11", "--threads", "2", "-q",
            "--checkpoint", d / "ck.exr", "--checkpoint-every", "0", "-o", d / "two.exr"},
           d / "err.txt");
    sleep_s(when);
    kill(p.pid, SIGKILL);
    p.wait(10);
    if (!fs::exists(d / "ck.exr")) {
      WARN("killed at " << when << " s before the first checkpoint; trial skipped");
      continue;
    }
    PartialInfo ck;
    read_partial(d / "ck.exr", ck);
    INFO("killed at " << when << " s, checkpoint holds " << ck.end << " spp");
    if (ck.end >= 1500) WARN("the render finished before the kill");
    std::string err;
    REQUIRE(rendeq_cmd(common + " --resume " + (d / "ck.exr") + " --checkpoint " + (d / "ck.exr") + " -o " +
                           (d / "two.exr") + " 2>&1",
                       &err) == 0);
    Image a, b;
    exr_attrs(d / "one.exr", &a);
    auto attrs = exr_attrs(d / "two.exr", &b);
    CHECK(attrs["rendeq:spp"] == "1500");
    CHECK(same_pixels(a, b));
    CHECK(same_pixels(read_exr(d / "one.exr", "variance."), read_exr(d / "two.exr", "variance.")));
    PartialInfo after;
    read_partial(d / "ck.exr", after);
    CHECK(after.end == 1500);  // the final checkpoint holds the whole render
  }
}

TEST_CASE("a checkpoint of another render is refused", "[stop][cli][checkpoint]") {
  Dir d("refuse");
  fs::copy_file(kBox, d / "box.json");
  const std::string base = "render " + (d / "box.json") + " --resolution 16x16 --threads 1 -q -o " + (d / "o.exr");
  REQUIRE(rendeq_cmd(base + " --spp 8 --seed 3 --checkpoint " + (d / "ck.exr")) == 0);
  auto refused = [&](const std::string& args, const std::string& part) {
    std::string err;
    const int rc = rendeq_cmd(base + " " + args + " 2>&1", &err);
    INFO(args << " -> " << err);
    CHECK(rc == 2);
    CHECK(err.find(part) != std::string::npos);
  };
  refused("--spp 16 --seed 4 --resume " + (d / "ck.exr"), "seed");
  refused("--spp 16 --seed 3 --sampler independent --resume " + (d / "ck.exr"), "sampler");
  refused("--spp 16 --seed 3 --max-depth 2 --resume " + (d / "ck.exr"), "another render");
  refused("--spp 4 --seed 3 --resume " + (d / "ck.exr"), "more than");
  refused("--spp 16 --seed 3 --resume " + (d / "nothing.exr"), "no such checkpoint");
  refused("--spp 16 --seed 3 --checkpoint " + (d / "ck.exr"), "--resume");  // would replace it
  // Another build: the same sums, another executable's hash.
  PartialInfo info;
  Film film = read_partial(d / "ck.exr", info);
  info.build = "0123456789abcdef";
  write_partial(d / "other.exr", film, info);
  refused("--spp 16 --seed 3 --resume " + (d / "other.exr"), "another build");
  // A changed scene file (one byte) is another render.
  { std::ofstream(d / "box.json", std::ios::app) << " "; }
  refused("--spp 16 --seed 3 --resume " + (d / "ck.exr"), "another render");
}

TEST_CASE("option values are parsed strictly: no wrap, no saturation, no NaN", "[stop][cli]") {
  Dir d("values");
  const std::string base = "render " + kBox + " --resolution 8x8 --spp 1 -q -o " + (d / "o.exr");
  for (const std::string& bad : {"--seed -1", "--seed 18446744073709551616", "--seed 1.5", "--time nan",
                                 "--target-error nan", "--exposure nan", "--time inf", "--samples 0:99999999999999999999",
                                 "--samples -1:4", "--checkpoint-every nan"}) {
    std::string err;
    const int rc = rendeq_cmd(base + " " + bad + " 2>&1", &err);
    INFO(bad << " -> " << err);
    CHECK(rc == 2);
    CHECK(!fs::exists(d / "o.exr"));
  }
  // The other commands take the same strict values.
  const std::string furnace = std::string(RENDEQ_SOURCE_DIR) + "/scenes/furnace.json";
  for (const std::string& bad : {"converge " + furnace + " --seed -1 -o " + (d / "c"),
                                 "converge " + furnace + " --max-time nan -o " + (d / "c"),
                                 "ladder " + furnace + " --seed 18446744073709551616 -o " + (d / "l"),
                                 "ladder " + furnace + " --exposure inf -o " + (d / "l"),
                                 "merge " + (d / "p.exr") + " -o " + (d / "m.exr") + " --exposure nan",
                                 std::string("brdf-test --seed -3"), std::string("brdf-test --theta nan")}) {
    std::string err;
    const int rc = rendeq_cmd(bad + " 2>&1", &err);
    INFO(bad << " -> " << err);
    CHECK(rc == 2);
    CHECK((err.find("must be") != std::string::npos || err.find("not a number") != std::string::npos));
  }
  REQUIRE(rendeq_cmd(base + " --seed 18446744073709551615") == 0);
  CHECK(exr_attrs(d / "o.exr")["rendeq:seed"] == "18446744073709551615");
}

TEST_CASE("a film that does not fit in memory is refused up front, with the size it needs", "[stop][cli]") {
  const double have = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE));
  if (have > 40e9) {
    WARN("this machine has " << have / 1e9 << " GB: a 2^28-pixel film fits; not tested here");
    return;
  }
  Dir d("memory");
  std::string err;
  auto t0 = Clock::now();
  const int rc = rendeq_cmd("render " + kBox + " --resolution 16384x16384 --spp 1 -q -o " + (d / "o.exr") + " 2>&1", &err);
  INFO(err);
  CHECK(rc == 2);
  CHECK(err.find("GiB") != std::string::npos);
  CHECK(std::chrono::duration<double>(Clock::now() - t0).count() < 10);
}
