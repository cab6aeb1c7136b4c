#include "cli/signals.hpp"
#include <signal.h>
#include <time.h>
#include <unistd.h>
#include "rendeq/io/output.hpp"

namespace rendeq::cli {

namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
std::atomic<long long> g_first_ns{0};  // when the first signal came (CLOCK_MONOTONIC)
std::atomic<bool> g_told{false};       // the "already stopping" message was printed
static_assert(std::atomic<long long>::is_always_lock_free);
struct sigaction g_old_int, g_old_term;
bool g_int_installed = false, g_term_installed = false;

// Signals within this time of the first are the same request: timeout(1) signals the child, then
// its whole process group; a key held down repeats Ctrl-C.
constexpr long long kSameRequestNs = 1000000000;

long long now_ns() {
  struct timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (long long)t.tv_sec * 1000000000 + t.tv_nsec;
}

// Only async-signal-safe calls here [POSIX.1-2017, sec. 2.4.3]: atomics, clock_gettime, write, _exit.
// The first signal asks for a stop after the current pass and the render so far to be written; a
// later one never cancels that (it only says so, once): SIGKILL is the only way to lose the work.
extern "C" void on_stop_signal(int sig) {
  int expected = 0;
  if (g_signal.compare_exchange_strong(expected, sig)) {
    g_first_ns.store(now_ns());
    g_stop.store(true);
    return;
  }
  if (now_ns() - g_first_ns.load() < kSameRequestNs || g_told.exchange(true)) return;
  static const char msg[] =
      "\nrendeq: already stopping: writing the render so far, then exiting (SIGKILL stops without writing it)\n";
  ssize_t ignored = write(2, msg, sizeof msg - 1);
  (void)ignored;
}

extern "C" void on_exit_signal(int sig) {
  remove_pending_temporaries();
  _exit(128 + sig);
}

bool install(int sig, struct sigaction& old, void (*handler)(int) = on_stop_signal) {
  struct sigaction now{};
  sigaction(sig, nullptr, &old);
  if (old.sa_handler == SIG_IGN) return false;  // inherited as ignored: stays ignored
  now.sa_handler = handler;
  sigemptyset(&now.sa_mask);
  now.sa_flags = SA_RESTART;
  sigaction(sig, &now, nullptr);
  return true;
}
}  // namespace

void exit_cleanly_on_signals() {
  struct sigaction old{};
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) install(sig, old, on_exit_signal);
}

StopSignals::StopSignals() {
  g_stop = false;
  g_signal = 0;
  g_told = false;
  g_int_installed = install(SIGINT, g_old_int);
  g_term_installed = install(SIGTERM, g_old_term);
}

StopSignals::~StopSignals() {
  if (g_int_installed) sigaction(SIGINT, &g_old_int, nullptr);
  if (g_term_installed) sigaction(SIGTERM, &g_old_term, nullptr);
}

const std::atomic<bool>& StopSignals::flag() const { return g_stop; }
int StopSignals::signal() const { return g_signal.load(); }
int StopSignals::exit_code() const { return g_signal.load() ? 128 + g_signal.load() : 0; }

}  // namespace rendeq::cli
