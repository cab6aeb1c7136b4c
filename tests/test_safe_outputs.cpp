// Outputs are never lost (docs/rendering.md, "Outputs are never lost"; issue 12, items 1, 2, 3, 8,
// 10): an output never overwrites an input or another output, never replaces a device, FIFO or
// directory, is written through an exclusive temporary file that is never left behind, and a full
// disk (EFBIG under RLIMIT_FSIZE) exits 1 with the previous file intact. Everything happens inside a
// temporary directory (the device node is made there with mknod; the system's /dev is never touched).
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include "rendeq/io/output.hpp"
#include "rendeq/app/stats.hpp"

#include "cli_support.hpp"

using namespace rendeq;
using namespace rendeq::testing;
namespace fs = std::filesystem;

namespace {

const std::string kBin = RENDEQ_BINARY;
const char* kScene = R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]},
  "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}],
  "lights": [{"type": "point", "position": [2, 4, 2], "intensity": [20, 20, 20]}]})";


struct Run {
  int rc;
  std::string err;
};
// Runs rendeq in `cwd` (arguments are given to the shell as they are).
Run run_in(const TempDir& t, const std::string& args) {
  std::string out;
  int rc = run_command("cd '" + t.dir.string() + "' && " + kBin + " " + args, &out);
  return {rc, out};
}

void expect_refused(const Run& r, const std::string& part) {
  INFO("stderr: " << r.err);
  CHECK(r.rc == 2);
  CHECK(r.err.find(part) != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}

bool is_exr(const std::string& path) { return read_text(path).rfind("\x76\x2f\x31\x01", 0) == 0; }

mode_t mode_of(const std::string& p) {
  struct stat st;
  return ::lstat(p.c_str(), &st) == 0 ? st.st_mode : 0;
}

mode_t current_umask() {
  const mode_t m = ::umask(022);
  ::umask(m);
  return m;
}

}  // namespace

TEST_CASE("outputs: an output naming the scene file is refused and the scene is unchanged", "[outputs]") {
  TempDir t("outputs-scene");
  const std::string scene = t.write("s.json", kScene);
  fs::create_directories(t.dir / "sub");
  fs::create_symlink("s.json", t.dir / "link.json");
  fs::create_hard_link(t.dir / "s.json", t.dir / "hard.json");
  const std::string base = t.dir.filename().string();
  for (const std::string& out : std::vector<std::string>{"s.json", "./s.json", "sub/../s.json", "../" + base + "/s.json",
                                                         scene, "link.json", "hard.json"})
    for (std::string opt : {"-o ", "--png ", "--stats "}) {
      INFO(opt << out);
      const std::string args = opt == "-o " ? opt + out : "-o x.exr " + opt + out;
      expect_refused(run_in(t, "render s.json --spp 1 -q " + args),
                     "rendeq: " + out + ": this output would overwrite the input scene file s.json");
      CHECK(read_text(scene) == kScene);
      CHECK(fs::is_symlink(t.dir / "link.json"));
      CHECK(t.files() == std::vector<std::string>{"hard.json", "link.json", "s.json", "sub"});
    }
}

TEST_CASE("outputs: two outputs naming the same file are refused", "[outputs]") {
  TempDir t("outputs-same");
  t.write("s.json", kScene);
  const std::string old = t.write("x.exr", "OLD");
  fs::create_symlink("x.exr", t.dir / "y.exr");
  for (std::string opts : {"-o x.exr --png x.exr", "-o x.exr --stats ./x.exr", "-o x.exr --png y.exr",
                           "-o o.exr --png p.png --stats p.png", "-o x.exr --png x.exr --stats x.exr"}) {
    INFO(opts);
    expect_refused(run_in(t, "render s.json --spp 1 -q " + opts), ": this output names the same file as the output ");
    CHECK(read_text(old) == "OLD");
    CHECK(t.files() == std::vector<std::string>{"s.json", "x.exr", "y.exr"});
  }
}

TEST_CASE("outputs: a mesh or MTL file of the scene is never an output", "[outputs]") {
  TempDir t("outputs-mesh");
  const std::string obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";
  const std::string mtl = "newmtl red\nKd 0.5 0.1 0.1\n";
  t.write("m.obj", obj);
  t.write("m.mtl", mtl);
  t.write("s.json", R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [{"type": "mesh", "file": "m.obj"}],
    "lights": [{"type": "point", "position": [2, 4, 2], "intensity": [20, 20, 20]}]})");
  expect_refused(run_in(t, "render s.json --spp 1 -q -o m.obj"), "m.obj: this output would overwrite the input mesh ");
  expect_refused(run_in(t, "render s.json --spp 1 -q -o x.exr --stats ./m.mtl"),
                 "./m.mtl: this output would overwrite the input material library ");
  CHECK(read_text(t.path("m.obj")) == obj);
  CHECK(read_text(t.path("m.mtl")) == mtl);
  CHECK(t.files() == std::vector<std::string>{"m.mtl", "m.obj", "s.json"});
}

TEST_CASE("outputs: merge never overwrites one of its partial renders", "[outputs]") {
  TempDir t("outputs-merge");
  t.write("s.json", kScene);
  REQUIRE(run_in(t, "render s.json -q --samples 0:1 -o p0.exr").rc == 0);
  REQUIRE(run_in(t, "render s.json -q --samples 1:2 -o p1.exr").rc == 0);
  const std::string p0 = read_text(t.path("p0.exr")), p1 = read_text(t.path("p1.exr"));
  expect_refused(run_in(t, "merge p0.exr p1.exr -o p1.exr"), "p1.exr: this output would overwrite the input image p1.exr");
  expect_refused(run_in(t, "merge p0.exr p1.exr -o m.exr --png ./p0.exr"),
                 "./p0.exr: this output would overwrite the input image p0.exr");
  CHECK(read_text(t.path("p0.exr")) == p0);
  CHECK(read_text(t.path("p1.exr")) == p1);
  CHECK(t.files() == std::vector<std::string>{"p0.exr", "p1.exr", "s.json"});
}

TEST_CASE("outputs: a device, FIFO or directory is never replaced", "[outputs]") {
  TempDir t("outputs-special");
  t.write("s.json", kScene);
  REQUIRE(::mkfifo(t.path("fifo").c_str(), 0644) == 0);
  fs::create_directories(t.dir / "dir");
  std::vector<std::pair<std::string, std::string>> cases{{"fifo", "is a FIFO"}, {"dir", "is a directory"}};
  // Device 1,3 is what /dev/null is on Linux; made here (as root), never the system's.
  if (::mknod(t.path("null").c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0)
    cases.push_back({"null", "is a character device"});
  else
    WARN("mknod failed (" << std::strerror(errno) << "): the device case is skipped (not root?)");
  for (const auto& [name, what] : cases)
    for (std::string opt : {"-o ", "--png ", "--stats "}) {
      INFO(opt << name);
      const mode_t before = mode_of(t.path(name));
      const std::string args = opt == "-o " ? opt + name : "-o x.exr " + opt + name;
      expect_refused(run_in(t, "render s.json --spp 1 -q " + args),
                     name + ": " + what + ", not a regular file (rendeq writes regular files only)");
      CHECK(mode_of(t.path(name)) == before);
      CHECK(!fs::exists(t.dir / "x.exr"));
    }
  CHECK(t.files().size() == cases.size() + 1);
}

TEST_CASE("outputs: a symlink output replaces its target's content and stays a symlink", "[outputs]") {
  TempDir t("outputs-symlink");
  t.write("s.json", kScene);
  t.write("real.exr", "OLD");
  fs::create_symlink("real.exr", t.dir / "link.exr");
  fs::create_symlink("new.png", t.dir / "dangling.png");
  Run r = run_in(t, "render s.json --spp 1 -q -o link.exr --png dangling.png");
  INFO(r.err);
  REQUIRE(r.rc == 0);
  CHECK(fs::is_symlink(t.dir / "link.exr"));
  CHECK(fs::read_symlink(t.dir / "link.exr") == "real.exr");
  CHECK(is_exr(t.path("real.exr")));
  CHECK(fs::is_symlink(t.dir / "dangling.png"));
  CHECK(read_text(t.path("new.png")).rfind("\x89PNG", 0) == 0);
  CHECK(t.files() == std::vector<std::string>{"dangling.png", "link.exr", "new.png", "real.exr", "s.json"});
}

TEST_CASE("outputs: no temporary is left after a success, the old mode is kept, a new file gets 0666 & ~umask",
          "[outputs]") {
  TempDir t("outputs-success");
  t.write("s.json", kScene);
  t.write("o.exr", "OLD");
  ::chmod(t.path("o.exr").c_str(), 0640);
  Run r = run_in(t, "render s.json --spp 1 -q -o o.exr --png o.png --stats o.json");
  INFO(r.err);
  REQUIRE(r.rc == 0);
  CHECK(t.files() == std::vector<std::string>{"o.exr", "o.json", "o.png", "s.json"});
  CHECK(is_exr(t.path("o.exr")));
  CHECK((mode_of(t.path("o.exr")) & 0777) == 0640);
  CHECK((mode_of(t.path("o.png")) & 0777) == (0666 & ~current_umask()));
  CHECK(nlohmann::json::parse(read_text(t.path("o.json")))["spp"] == 1);
}

TEST_CASE("outputs: a file name that is not UTF-8 does not make --stats fail", "[outputs]") {
  TempDir t("outputs-utf8");
  t.write("sc\xff.json", kScene);
  Run r = run_in(t, "render 'sc\xff.json' --spp 1 -q -o 'o\xff.exr' --png 'p\xfe.png' --stats 'st\xff.json'");
  INFO(r.err);
  REQUIRE(r.rc == 0);
  const auto j = nlohmann::json::parse(read_text(t.path("st\xff.json")));
  CHECK(j["scene"] == "sc\\xFF.json");
  CHECK(is_exr(t.path("o\xff.exr")));
  CHECK(t.files().size() == 4);
}

namespace {
// Runs rendeq with RLIMIT_FSIZE = limit bytes and SIGXFSZ ignored, so writing past it fails with EFBIG
// (setrlimit(2)), the way a full disk fails with ENOSPC. stderr goes to err.txt in the directory.
Run rendeq_with_file_limit(const TempDir& t, std::vector<std::string> args, rlim_t limit) {
  args.insert(args.begin(), kBin);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string dir = t.dir.string(), err = t.path("err.txt");
  const pid_t pid = ::fork();
  if (pid == 0) {  // only async-signal-safe calls until exec
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || ::dup2(fd, 2) < 0 || ::chdir(dir.c_str()) != 0) ::_exit(120);
    const struct rlimit rl{limit, limit};
    if (::setrlimit(RLIMIT_FSIZE, &rl) != 0) ::_exit(121);
    ::signal(SIGXFSZ, SIG_IGN);
    ::execv(argv[0], argv.data());
    ::_exit(122);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  Run r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(err)};
  fs::remove(err);
  return r;
}
}  // namespace

TEST_CASE("outputs: a write that fails (file too large, as a full disk) exits 1, leaves the old file and no temporary",
          "[outputs]") {
  TempDir t("outputs-efbig");
  t.write("s.json", kScene);
  const std::string old = t.write("o.exr", "OLD IMAGE");
  Run r = rendeq_with_file_limit(t, {"render", "s.json", "--spp", "1", "-q", "--resolution", "128x128", "-o", "o.exr"}, 2048);
  INFO(r.err);
  CHECK(r.rc == 1);
  CHECK(r.err == "rendeq: error: o.exr: cannot write (File too large); the previous o.exr is unchanged\n");
  CHECK(read_text(old) == "OLD IMAGE");
  CHECK(t.files() == std::vector<std::string>{"o.exr", "s.json"});
  // The EXR (about 1 KB at 8x8) fits, the stats JSON (about 2 KB) does not.
  r = rendeq_with_file_limit(t, {"render", "s.json", "--spp", "1", "-q", "-o", "small.exr", "--stats", "st.json"}, 1200);
  CHECK(r.rc == 1);
  CHECK(r.err.find("st.json: cannot write (File too large)") != std::string::npos);
  CHECK(t.files() == std::vector<std::string>{"o.exr", "s.json", "small.exr"});
}

// ---- Unit tests of the temporary files and the writers ----

TEST_CASE("outputs: the temporary file is created exclusively and never through a planted symlink",
          "[outputs][sanitize]") {
  TempDir t("outputs-excl");
  const std::string victim = t.write("victim", "SECRET");
  fs::create_symlink("victim", t.dir / "planted");
  fs::create_symlink("nowhere", t.dir / "dangling");
  errno = 0;
  CHECK(open_exclusive(t.path("planted"), 0666) == -1);
  CHECK(errno == EEXIST);
  CHECK(open_exclusive(t.path("dangling"), 0666) == -1);
  CHECK(open_exclusive(victim, 0666) == -1);
  CHECK(read_text(victim) == "SECRET");
  CHECK(!fs::exists(t.dir / "nowhere"));

  // Random names beside the target, ".NAME.<12 hex>.tmp", the target's mode if it exists.
  ::chmod(victim.c_str(), 0640);
  TempFile a = create_temp_beside(victim), b = create_temp_beside(victim), c = create_temp_beside(t.path("new"));
  const std::string name = fs::path(a.path).filename().string();
  CHECK(fs::path(a.path).parent_path() == t.dir);
  CHECK(name.size() == std::string(".victim.").size() + 12 + 4);
  CHECK(name.rfind(".victim.", 0) == 0);
  CHECK(name.substr(name.size() - 4) == ".tmp");
  CHECK(a.path != b.path);
  CHECK((mode_of(a.path) & 0777) == 0640);
  CHECK(S_ISREG(mode_of(a.path)));
  CHECK((mode_of(c.path) & 0777) == (0666 & ~current_umask()));
  for (const TempFile* f : {&a, &b, &c}) ::close(f->fd), ::unlink(f->path.c_str());
  CHECK(t.files() == std::vector<std::string>{"dangling", "planted", "victim"});
}

TEST_CASE("outputs: writers replace the file atomically, keep its mode and leave no temporary", "[outputs][sanitize]") {
  TempDir t("outputs-writers");
  const std::string p = t.write("a.txt", "OLD");
  ::chmod(p.c_str(), 0640);
  write_text(p, "NEW");
  CHECK(read_text(p) == "NEW");
  CHECK((mode_of(p) & 0777) == 0640);
  // Through a symlink: the target's content changes, the symlink stays.
  fs::create_symlink("a.txt", t.dir / "l.txt");
  write_text(t.path("l.txt"), "VIA LINK");
  CHECK(read_text(p) == "VIA LINK");
  CHECK(fs::is_symlink(t.dir / "l.txt"));
  // A failing writer: WriteError naming the file, the old content and no temporary left.
  CHECK_THROWS_WITH(write_atomically_fd(p, [](int) { throw std::runtime_error("boom"); }),
                    p + ": cannot write (boom); the previous " + p + " is unchanged");
  CHECK_THROWS_AS(write_atomically_fd(p, [](int) { throw std::runtime_error("boom"); }), WriteError);
  // The name-based form (partial.cpp's): works, and refuses a temporary replaced under it.
  write_atomically(t.path("b.txt"), [](const std::string& tmp) { std::ofstream(tmp) << "BY NAME"; });
  CHECK(read_text(t.path("b.txt")) == "BY NAME");
  CHECK_THROWS_AS(write_atomically(p, [](const std::string& tmp) {
                    ::unlink(tmp.c_str());
                    std::ofstream(tmp) << "SWAPPED";
                  }), WriteError);
  CHECK(read_text(p) == "VIA LINK");
  CHECK(t.files() == std::vector<std::string>{"a.txt", "b.txt", "l.txt"});
  // Outputs that are not regular files are refused by the writers too (a failure of the work by then).
  CHECK_THROWS_WITH(write_text(t.dir.string(), "x"), t.dir.string() + ": is not a regular file (rendeq writes regular files only)");
  CHECK_THROWS_AS(write_text(t.dir.string(), "x"), WriteError);
}

TEST_CASE("outputs: remove_pending_temporaries removes the temporary of a write in progress", "[outputs][sanitize]") {
  TempDir t("outputs-signal");
  const std::string p = t.write("o.txt", "OLD");
  std::size_t during = 0, after = 0;
  CHECK_THROWS_AS(write_atomically_fd(p, [&](int fd) {
                    ::write(fd, "PART", 4);
                    during = t.files().size();
                    remove_pending_temporaries();  // what a signal handler calls before _exit
                    after = t.files().size();
                  }), WriteError);
  CHECK(during == 2);
  CHECK(after == 1);
  CHECK(read_text(p) == "OLD");
  remove_pending_temporaries();  // nothing pending: a no-op
  CHECK(t.files() == std::vector<std::string>{"o.txt"});
}

TEST_CASE("outputs: a PNG or text write past RLIMIT_FSIZE fails cleanly (in a child process)", "[outputs][sanitize]") {
  TempDir t("outputs-efbig-unit");
  const std::string png = t.write("o.png", "OLD PNG"), txt = t.write("o.txt", "OLD TEXT");
  std::vector<unsigned char> noise(3 * 256 * 256);
  std::uint32_t x = 2463534242u;  // xorshift32 [Marsaglia 2003]: incompressible bytes, a PNG of ~200 KB
  for (auto& b : noise) x ^= x << 13, x ^= x >> 17, x ^= x << 5, b = static_cast<unsigned char>(x >> 24);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const struct rlimit rl{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    ::signal(SIGXFSZ, SIG_IGN);
    int fails = 0;
    try {
      write_png_rgb8(png, 256, 256, noise);
    } catch (const WriteError& e) {
      fails += std::string(e.what()).find("o.png: cannot write (File too large)") != std::string::npos;
    }
    try {
      write_text(txt, std::string(10000, 'x'));
    } catch (const WriteError& e) {
      fails += std::string(e.what()).find("o.txt: cannot write (File too large)") != std::string::npos;
    }
    ::_exit(fails == 2 ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(read_text(png) == "OLD PNG");
  CHECK(read_text(txt) == "OLD TEXT");
  CHECK(t.files() == std::vector<std::string>{"o.png", "o.txt"});
}

TEST_CASE("outputs: strings that are not UTF-8 are escaped for JSON", "[outputs][sanitize]") {
  for (std::string ok : {"", "plain.json", "caf\xc3\xa9", "\xe2\x82\xac", "\xf0\x9f\x98\x80", "a\\b"}) CHECK(utf8_or_escaped(ok) == ok);
  CHECK(utf8_or_escaped("sc\xff.json") == "sc\\xFF.json");
  CHECK(utf8_or_escaped("\xc0\xaf") == "\\xC0\\xAF");            // overlong '/'
  CHECK(utf8_or_escaped("\xed\xa0\x80") == "\\xED\\xA0\\x80");  // a surrogate
  CHECK(utf8_or_escaped("\xe2\x82") == "\\xE2\\x82");           // truncated
  CHECK(utf8_or_escaped("\xf4\x90\x80\x80") == "\\xF4\\x90\\x80\\x80");  // above U+10FFFF
  nlohmann::json j{{"k\xfe", {"v\xff", 1}}, {"scene", "s\xff"}};
  CHECK_THROWS(j.dump());
  make_utf8(j);
  CHECK(j.dump() == R"({"k\\xFE":["v\\xFF",1],"scene":"s\\xFF"})");
}
