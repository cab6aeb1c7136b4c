// Helpers shared by the subcommands.
#include <spawn.h>
#include <sys/wait.h>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include "cli/commands.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/input/input.hpp"

extern char** environ;  // unistd(3p): the process's environment, for posix_spawn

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

std::filesystem::path data_dir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);  // proc(5): the running executable
  if (!ec && fs::equivalent(exe.parent_path(), RENDEQ_BUILD_DIR, ec)) return RENDEQ_SOURCE_DIR;  // the build tree
  // Installed (or /proc unreadable): never the sources, which may be gone.
  return (exe.parent_path() / RENDEQ_DATA_FROM_BIN).lexically_normal();
}

bool run_plot_script(const std::string& name, const std::vector<std::string>& args) {
  const std::string python = "/usr/bin/python3", script = (data_dir() / "scripts" / name).string();
  std::vector<std::string> words{python, script};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  // An argument vector, no shell: any byte of a path (a quote, a space) reaches the script as it is.
  pid_t pid = 0;
  if (const int err = posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ); err != 0) {
    std::fprintf(stderr, "rendeq: the plot was not made: cannot run %s %s: %s\n", python.c_str(),
                 rendeq::printable(script).c_str(), std::strerror(err));
    return false;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      std::fprintf(stderr, "rendeq: the plot was not made: waiting for %s: %s\n", rendeq::printable(script).c_str(),
                   std::strerror(errno));
      return false;
    }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
  const std::string how = WIFEXITED(status) ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                            : "was killed by signal " + std::to_string(WTERMSIG(status));
  std::fprintf(stderr, "rendeq: the plot was not made: %s %s %s\n", python.c_str(), rendeq::printable(script).c_str(),
               how.c_str());
  return false;
}

}  // namespace rendeq::cli
