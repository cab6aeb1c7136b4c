#pragma once
// A rendeq process started with fork/exec, for the tests that signal or kill it (test_stop_resume.cpp,
// test_checkpoint_safety.cpp): stdout and stderr go to a file in the test's temporary directory, and
// the process runs in that directory.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>
#include "cli_support.hpp"

namespace rendeq::testing {

// A rendeq process with stderr in a file; SIGINT ignored if asked (as for a background job).
struct Proc {
  pid_t pid = -1;
  std::string err_file;
  Proc(const std::vector<std::string>& args, const std::string& err, bool ignore_int = false) : err_file(err) {
    const std::string bin = RENDEQ_BINARY;
    std::vector<std::string> all{bin};
    all.insert(all.end(), args.begin(), args.end());
    // The child runs in the directory of its stderr file (the test's own temporary directory), so what
    // a command writes beside it (converge's .cache/references) stays there. Made before fork: the
    // child only calls async-signal-safe functions.
    const std::string cwd = std::filesystem::path(err).parent_path().string();
    std::vector<char*> argv;
    for (auto& s : all) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      if (ignore_int) signal(SIGINT, SIG_IGN);
      int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 2);
      dup2(fd, 1);
      if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(126);
      execv(bin.c_str(), argv.data());
      _exit(127);
    }
  }
  // Exit code (128 + signal if killed by one); -1 if it was still running after `timeout` s (then killed).
  int wait(double timeout) {
    auto t0 = std::chrono::steady_clock::now();
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string err() const { return read_text(err_file); }
};

inline void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

// Waits (at most 60 s) until `path` exists: e.g. a checkpoint written after the first pass, so that a
// signal sent then does not fall into the first pass (which it would cut, writing nothing).
inline void wait_for(const std::string& path) {
  auto t0 = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(path) &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 60)
    sleep_s(0.02);
}

}  // namespace rendeq::testing
