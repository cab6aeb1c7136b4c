// Helpers shared by the subcommands.
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include "cli/commands.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/input/input.hpp"

namespace rendeq::cli {

std::pair<int, int> parse_resolution(const std::string& s) {
  // Two runs of decimal digits around one 'x' or 'X', nothing else (no sign, no spaces); from_chars
  // reports overflow, where sscanf's %d wrapped 4294967297 to 1.
  const std::string shown = rendeq::printable(s);
  auto side = [&](const char*& p, const char* end) {
    long long v = 0;
    if (p == end || *p < '0' || *p > '9')
      throw CLI::ValidationError("--resolution", "expected WxH, e.g. 256x256, got '" + shown + "'");
    auto r = std::from_chars(p, end, v);
    if (r.ec == std::errc::result_out_of_range || v > 65536 || v < 1)
      throw CLI::ValidationError("--resolution", "each side must lie in [1, 65536], got '" + shown + "'");
    p = r.ptr;
    return int(v);
  };
  const char *p = s.data(), *end = s.data() + s.size();
  const int w = side(p, end);
  if (p == end || (*p != 'x' && *p != 'X'))
    throw CLI::ValidationError("--resolution", "expected WxH, e.g. 256x256, got '" + shown + "'");
  ++p;
  const int h = side(p, end);
  if (p != end) throw CLI::ValidationError("--resolution", "expected WxH, e.g. 256x256, got '" + shown + "'");
  return {w, h};
}

void add_allow_path_option(CLI::App* c, std::vector<std::string>& dirs) {
  c->add_option("--allow-path", dirs, "a directory (besides the scene's) whose files the scene may read; repeatable")
      ->check(CLI::ExistingDirectory);
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::fprintf(stderr, "rendeq: warning: %s\n", rendeq::printable(w).c_str());
}

void remove_stale_temporaries_of(const std::string& output) {
  for (const std::string& t : remove_stale_temporaries(output))
    std::fprintf(stderr, "rendeq: removed %s, left by an interrupted write of %s\n", rendeq::printable(t).c_str(),
                 rendeq::printable(output).c_str());
}

bool is_black_image(const Image& img) {
  for (const Color& c : img.px)
    if (c.x != 0.f || c.y != 0.f || c.z != 0.f) return false;
  return !img.px.empty();
}

bool run_plot_script(const std::string& name, const std::vector<std::string>& args) {
  std::string cmd = "/usr/bin/python3 '" + (std::filesystem::path(RENDEQ_SOURCE_DIR) / "scripts" / name).string() + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  if (std::system(cmd.c_str()) == 0) return true;
  std::cerr << "rendeq: the plot was not made (" << cmd << ")\n";
  return false;
}

}  // namespace rendeq::cli
