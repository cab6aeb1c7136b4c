#pragma once
// SIGINT and SIGTERM during a command (docs/accuracy.md, "Stopping a render"). The first one sets the stop
// flag: the render stops after the current pass (the first pass is cut and undone) and the command
// writes what it has with its true sample count, then exits with 128 + the signal's number. Later
// signals never cancel that write: within 1 s of the first they are the same request (timeout(1)
// signals the child and then its process group), after it they print once that rendeq is already
// stopping. SIGKILL is the only way to lose the work. A signal ignored when rendeq started (SIGINT of
// a background job) stays ignored.
#include <atomic>

namespace rendeq::cli {

// For every command: SIGINT, SIGTERM and SIGHUP remove the temporaries being written and exit with
// 128 + the signal (signals ignored when rendeq started stay ignored). `render` replaces this with
// StopSignals while it renders.
void exit_cleanly_on_signals();

class StopSignals {
 public:
  StopSignals();   // installs the handlers
  ~StopSignals();  // restores the previous ones
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  const std::atomic<bool>& flag() const;
  int signal() const;      // the first signal received, or 0
  int exit_code() const;   // 128 + signal(), or 0
};

}  // namespace rendeq::cli
