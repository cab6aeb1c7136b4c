// Atomic writes (docs/rendering.md, "Outputs are never lost"): an exclusive temporary file with a random name
// beside the target, written through its descriptor, fsync'ed, renamed into place; removed on every
// error path, and by remove_pending_temporaries() from a signal handler.
#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include "rendeq/io/output.hpp"

namespace rendeq {

namespace fs = std::filesystem;

namespace {

// The temporaries of the writes in progress, for remove_pending_temporaries(). A slot is taken with a
// compare-and-swap (0 free -> 1 filling), filled, then published (2); a signal handler reads only
// published slots. Lock-free atomics and unlink() are async-signal-safe (signal-safety(7)).
constexpr int kSlots = 16;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  std::atomic<int> state{0};
  char path[kPathMax];
};
static_assert(std::atomic<int>::is_always_lock_free);
Slot g_slots[kSlots];

int register_temp(const std::string& p) {
  if (p.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_slots[i].path, p.c_str(), p.size() + 1);
      g_slots[i].state.store(2, std::memory_order_release);
      return i;
    }
  }
  return -1;  // more than kSlots writes at once: this one is not cleaned up by a signal handler
}

void unregister_temp(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0, std::memory_order_release);
}

std::string random_hex(int digits) {
  unsigned char bytes[16];
  const std::size_t n = std::size_t(digits + 1) / 2;
  if (::getrandom(bytes, n, GRND_NONBLOCK) != ssize_t(n)) {
    std::random_device rd;
    for (std::size_t i = 0; i < n; ++i) bytes[i] = static_cast<unsigned char>(rd());
  }
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += hex[bytes[i] >> 4], s += hex[bytes[i] & 15];
  s.resize(std::size_t(digits));
  return s;
}

std::string errno_text(int e) { return std::strerror(e); }

// Directory entries written by rename() reach the disk with an fsync of the directory (fsync(2)).
void fsync_directory(const std::string& dir) {
  const int d = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d < 0) return;
  (void)::fsync(d);  // best effort: some file systems refuse fsync on directories
  ::close(d);
}

// Creates the exclusive temporary file of create_temp_beside; 0, or the errno of the failure.
int make_temp(const std::string& target, TempFile& out) {
  const fs::path p(target);
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  // NAME_MAX is 255 on Linux: keep ".NAME.<12>.tmp" within it.
  const std::string name = p.filename().string().substr(0, 200);
  struct stat st;
  const bool existed = ::stat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode);
  for (int attempt = 0; attempt < 100; ++attempt) {
    TempFile t{-1, (fs::path(dir) / ("." + name + "." + random_hex(12) + ".tmp")).string()};
    // 0666 & ~umask, as creat(2) would give; an existing target's bits are copied below.
    t.fd = open_exclusive(t.path, existed ? 0600 : 0666);
    if (t.fd < 0 && errno == EEXIST) continue;  // taken (or a planted name): draw another
    if (t.fd < 0) return errno;
    // Held until the process ends (remove_stale_temporaries leaves locked temporaries alone). One
    // removed between open and flock by another process's cleanup is no longer at its name: retry.
    // A file system without flock leaves it unlocked (and such temporaries are never removed).
    struct stat mine, named;
    const bool taken = ::flock(t.fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    if (taken || ::fstat(t.fd, &mine) != 0 || ::lstat(t.path.c_str(), &named) != 0 || mine.st_ino != named.st_ino ||
        mine.st_dev != named.st_dev) {
      ::close(t.fd);
      continue;
    }
    if (existed) {
      if (::geteuid() == 0) (void)::fchown(t.fd, st.st_uid, st.st_gid);  // root keeps the owner; best effort
      if (::fchmod(t.fd, st.st_mode & 0777) != 0) {
        const int e = errno;
        ::close(t.fd);
        ::unlink(t.path.c_str());
        return e;
      }
    }
    out = t;
    return 0;
  }
  return EEXIST;
}

// The body of both write_atomically forms: `body` writes the temporary file, then it is fsync'ed,
// closed and renamed onto the resolved target.
void run_atomically(const std::string& path, const std::function<void(const TempFile&)>& body) {
  // The outputs were checked before the work (check_outputs); what changed since is a failure of the
  // work (WriteError, exit code 1), not of the input.
  std::string target;
  try {
    target = resolve_output(path);
  } catch (const IoError& e) {
    throw WriteError(e.what());
  }
  struct stat st;
  const bool existed = ::lstat(target.c_str(), &st) == 0;
  if (existed && !S_ISREG(st.st_mode))
    throw WriteError(path + ": is not a regular file (rendeq writes regular files only)");
  TempFile t;
  if (const int e = make_temp(target, t))
    throw WriteError(path + ": cannot create a temporary file beside it (" + errno_text(e) + ")");
  const int slot = register_temp(t.path);
  const std::string kept = existed ? "; the previous " + path + " is unchanged" : "";
  auto fail = [&](const std::string& why) {
    if (t.fd >= 0) ::close(t.fd);
    ::unlink(t.path.c_str());
    unregister_temp(slot);
    throw WriteError(path + ": " + why + kept);
  };
  try {
    body(t);
  } catch (const std::exception& e) {
    fail(std::string("cannot write (") + e.what() + ")");
  } catch (...) {
    fail("cannot write (unknown error)");
  }
  if (::fsync(t.fd) != 0) fail("cannot write (fsync: " + errno_text(errno) + ")");
  const int fd = t.fd;
  t.fd = -1;
  if (::close(fd) != 0) fail("cannot write (close: " + errno_text(errno) + ")");
  if (::rename(t.path.c_str(), target.c_str()) != 0)
    fail("cannot rename the finished file into place (" + errno_text(errno) + ")");
  unregister_temp(slot);
  fsync_directory(fs::path(target).parent_path().string());
}

}  // namespace

int open_exclusive(const std::string& path, unsigned mode) {
  int fd;
  do fd = ::open(path.c_str(), O_CREAT | O_EXCL | O_NOFOLLOW | O_WRONLY | O_CLOEXEC, mode_t(mode));
  while (fd < 0 && errno == EINTR);
  return fd;
}

TempFile create_temp_beside(const std::string& target) {
  TempFile t;
  if (const int e = make_temp(target, t)) throw IoError(target + ": cannot create a temporary file beside it (" + errno_text(e) + ")");
  return t;
}

void check_writable(const std::string& path) {
  const std::string target = resolve_output(path);
  struct stat st;
  if (::lstat(target.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw IoError(path + ": is a directory");
  TempFile t;
  if (const int e = make_temp(target, t)) throw IoError(path + ": cannot write here (" + errno_text(e) + ")");
  ::close(t.fd);
  ::unlink(t.path.c_str());
}

void write_atomically_fd(const std::string& path, const std::function<void(int fd)>& write) {
  run_atomically(path, [&](const TempFile& t) { write(t.fd); });
}

void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& write) {
  run_atomically(path, [&](const TempFile& t) {
    write(t.path);
    // The writer reopened the name: it must still be the file created exclusively above.
    struct stat mine, named;
    if (::fstat(t.fd, &mine) != 0 || ::lstat(t.path.c_str(), &named) != 0 || mine.st_dev != named.st_dev ||
        mine.st_ino != named.st_ino)
      throw WriteError("the temporary file " + t.path + " was replaced during the write");
  });
}

namespace {
// ".NAME.<12 lowercase hex digits>.tmp" for this NAME (make_temp's names; NAME cut to 200 bytes there).
bool is_temp_name(const std::string& entry, const std::string& name) {
  const std::size_t n = name.size();
  if (entry.size() != 1 + n + 1 + 12 + 4 || entry[0] != '.' || entry.compare(1, n, name) != 0 || entry[1 + n] != '.' ||
      entry.compare(entry.size() - 4, 4, ".tmp") != 0)
    return false;
  for (std::size_t i = n + 2; i < n + 14; ++i)
    if (!std::isxdigit(static_cast<unsigned char>(entry[i])) || std::isupper(static_cast<unsigned char>(entry[i])))
      return false;
  return true;
}

// Removes dir/entry if it is a regular file of this user that no process holds locked.
bool remove_if_stale(const std::string& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return false;
  struct stat mine, named;
  bool stale = ::fstat(fd, &mine) == 0 && S_ISREG(mine.st_mode) && mine.st_uid == ::geteuid() &&
               ::flock(fd, LOCK_EX | LOCK_NB) == 0 && ::lstat(p.c_str(), &named) == 0 && named.st_ino == mine.st_ino &&
               named.st_dev == mine.st_dev;
  if (stale) stale = ::unlink(p.c_str()) == 0;
  ::close(fd);
  return stale;
}
}  // namespace

std::vector<std::string> remove_stale_temporaries(const std::string& path) noexcept {
  std::vector<std::string> removed;
  try {
    if (path.empty()) return removed;
    const fs::path target(resolve_output(path));
    const std::string name = target.filename().string();
    if (name.size() > 200) return removed;  // its temporaries' names are cut: not only its own
    const std::string dir = target.parent_path().string();
    DIR* d = ::opendir(dir.c_str());
    if (!d) return removed;
    while (const dirent* e = ::readdir(d))
      if (is_temp_name(e->d_name, name) && remove_if_stale((fs::path(dir) / e->d_name).string()))
        removed.push_back((fs::path(dir) / e->d_name).string());
    ::closedir(d);
  } catch (...) {
  }
  return removed;
}

void remove_pending_temporaries() noexcept {
  for (Slot& s : g_slots)
    if (s.state.load(std::memory_order_acquire) == 2) ::unlink(s.path);
}

}  // namespace rendeq
