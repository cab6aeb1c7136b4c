#pragma once
// Helpers of the CLI tests: a temporary directory per test (removed with everything in it at the end:
// tests never touch files outside it; the name holds a tag and the process id, so parallel ctest runs
// do not collide), and running a command (defined in test_hard_support.cpp).
#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace rendeq::testing {

// Runs `cmd` with sh, its stdout and stderr in *output; returns its exit code (-1 if killed).
int run_command(const std::string& cmd, std::string* output);
// The whole content of a file ("" if it cannot be read).
std::string read_text(const std::string& path);

struct TempDir {
  std::filesystem::path dir;
  explicit TempDir(const std::string& tag) {
    dir = std::filesystem::temp_directory_path() / ("rendeq-" + tag + "-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~TempDir() { std::filesystem::remove_all(dir); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string path(const std::string& name) const { return (dir / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name, std::ios::binary) << text;
    return path(name);
  }
  // The names in the directory, sorted.
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

#ifdef RENDEQ_BINARY
// What `rendeq ARGS` did: its exit code and its standard output and error together.
struct CliRun {
  int rc;
  std::string out;
};
// Runs the rendeq binary under test with ARGS through sh, under `timeout` so that a hang (a FIFO read,
// say) fails the test instead of stalling the suite.
inline CliRun rendeq_cli_timed(const std::string& args, int timeout_seconds = 20) {
  std::string out;
  const int rc = run_command("timeout " + std::to_string(timeout_seconds) + " " + std::string(RENDEQ_BINARY) + " " +
                                 args + " 2>&1",
                             &out);
  return {rc, out};
}
// Runs `rendeq ARGS` (no timeout); its output in *out when asked for.
inline int rendeq_cmd(const std::string& args, std::string* out = nullptr) {
  std::string o;
  const int rc = run_command(std::string(RENDEQ_BINARY) + " " + args, &o);
  if (out) *out = o;
  return rc;
}
#endif

}  // namespace rendeq::testing
