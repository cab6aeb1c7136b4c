// libFuzzer target: the inputs `rendeq report DIR` parses (src/cli/cmd_report.cpp, report_page.cpp):
// a compare JSON, the PNG heat map it names (only its signature is checked; the bytes are inlined) and
// a ladder.json's blocks. The input is the JSON, optionally followed by a line "#PNG" and the bytes of
// x-error.png, then optionally a line "#LADDER" and the text of ladder.json; they are written to a private
// directory beside two fixed 4x4 EXRs (a.exr, b.exr: what a compare JSON names; OpenEXR's decoder is
// not the target) and the report command runs on it as on the command line. Any input must give a
// page or throw IoError; anything else (a crash, a sanitizer report, another exception) is a bug.
#include <stdlib.h>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include "cli/commands.hpp"
#include "rendeq/io/output.hpp"

namespace {
namespace fs = std::filesystem;

const fs::path& dir() {
  static const fs::path d = [] {
    char tmpl[] = "/tmp/rendeq-fuzz-report-XXXXXX";
    if (!mkdtemp(tmpl)) std::perror("mkdtemp"), std::abort();
    static const std::string made = tmpl;  // removed at exit
    std::atexit([] { std::error_code ec; std::filesystem::remove_all(made, ec); });
    const fs::path p = fs::path(tmpl) / "in";
    fs::create_directories(p);
    rendeq::Image a(4, 4), b(4, 4);
    for (int i = 0; i < 16; ++i) a.px[std::size_t(i)] = rendeq::Color(0.1f * float(i % 5)), b.px[std::size_t(i)] = rendeq::Color(0.25f);
    rendeq::write_exr((p / "a.exr").string(), {{"", &a}}, {{"rendeq:spp", "4"}});
    rendeq::write_exr((p / "b.exr").string(), {{"", &b}});
    return p;
  }();
  return d;
}

void put(const fs::path& p, const std::string* text) {
  if (!text) return (void)fs::remove(p);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << *text;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  std::string json = in, png, ladder;
  bool has_png = false, has_ladder = false;
  if (auto m = json.find("\n#LADDER\n"); m != std::string::npos)
    ladder = json.substr(m + 9), json.resize(m), has_ladder = true;
  if (auto p = json.find("\n#PNG\n"); p != std::string::npos) png = json.substr(p + 6), json.resize(p), has_png = true;
  put(dir() / "c.json", &json);
  put(dir() / "x-error.png", has_png ? &png : nullptr);
  put(dir() / "ladder.json", has_ladder ? &ladder : nullptr);
  const std::string d = dir().string(), out = (dir().parent_path() / "report.html").string();
  CLI::App app;
  rendeq::cli::Command cmd = rendeq::cli::add_report_command(app);
  const char* argv[] = {"rendeq", "report", d.c_str(), "-o", out.c_str()};
  app.parse(5, argv);  // fixed arguments: a ParseError here is the harness's bug
  try {
    cmd.run();
  } catch (const rendeq::IoError&) {
  }
  return 0;
}
