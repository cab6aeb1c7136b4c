// Input safety for the scene loader: safe reading of input files, printable echoes, bounded
// suggestions (include/rendeq/input/input.hpp).
#include "rendeq/input/input.hpp"
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cstring>

namespace rendeq {

namespace {

// "a FIFO" etc. for what is not a regular file; "" for a regular file.
std::string type_problem(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "is a directory";
  const char* what = S_ISFIFO(mode) ? "a FIFO" : S_ISCHR(mode) ? "a character device" : S_ISBLK(mode) ? "a block device"
                     : S_ISSOCK(mode) ? "a socket" : "neither a file nor a directory";
  return std::string("is not a regular file (") + what + ")";
}

std::string errno_problem(int e) {
  if (e == ENOENT || e == ENOTDIR) return std::string("does not exist (") + std::strerror(e) + ")";
  return std::string("cannot be read (") + std::strerror(e) + ")";
}

std::string bytes_text(std::uint64_t n) {
  if (n >= (1ull << 30) && n % (1ull << 30) == 0) return std::to_string(n >> 30) + " GiB";
  if (n >= (1ull << 20) && n % (1ull << 20) == 0) return std::to_string(n >> 20) + " MiB";
  return std::to_string(n) + " bytes";
}

[[noreturn]] void too_big(std::uint64_t size, bool at_least, std::uint64_t max_bytes, const char* kind) {
  throw InputFileError("is " + std::string(at_least ? "more than " : "") + std::to_string(size) +
                       " bytes, more than the limit of " + bytes_text(max_bytes) + " for " + kind);
}

struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

void check_input_file(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw InputFileError(errno_problem(errno));
  if (std::string p = type_problem(st.st_mode); !p.empty()) throw InputFileError(p);
}

InputFile::InputFile(const std::string& path, std::uint64_t max_bytes, const char* kind) : max_(max_bytes), kind_(kind) {
  // stat() first: a FIFO or a device is never opened (opening a FIFO blocks until a writer comes).
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw InputFileError(errno_problem(errno));
  if (std::string p = type_problem(st.st_mode); !p.empty()) throw InputFileError(p);
  if (std::uint64_t(st.st_size) > max_bytes) too_big(std::uint64_t(st.st_size), false, max_bytes, kind);
  // O_NONBLOCK: should the name have become a FIFO since the stat(), open() still returns at once,
  // and fstat() below refuses it.
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd_ < 0) throw InputFileError(errno_problem(errno));
  Fd guard{fd_};
  if (::fstat(fd_, &st) != 0) throw InputFileError(errno_problem(errno));
  if (std::string p = type_problem(st.st_mode); !p.empty()) throw InputFileError(p);
  if (std::uint64_t(st.st_size) > max_bytes) too_big(std::uint64_t(st.st_size), false, max_bytes, kind);
  size_ = std::uint64_t(st.st_size);
  guard.fd = -1;  // kept open
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t InputFile::read(char* buf, std::size_t n) {
  // The file may have grown since the fstat(): read on, but not more than one byte past the limit.
  n = std::size_t(std::min<std::uint64_t>(n, max_ + 1 - got_));
  for (;;) {
    ssize_t r = ::read(fd_, buf, n);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw InputFileError(errno_problem(errno));
    got_ += std::uint64_t(r);
    if (got_ > max_) too_big(got_, true, max_, kind_);
    return std::size_t(r);
  }
}

std::string read_input_file(const std::string& path, std::uint64_t max_bytes, const char* kind) {
  InputFile f(path, max_bytes, kind);
  std::string text;
  text.resize(std::size_t(f.size_at_open()));
  std::size_t got = 0;
  for (;;) {
    if (got == text.size()) text.resize(got + (1 << 20));  // grown since the fstat()
    std::size_t n = f.read(text.data() + got, text.size() - got);
    if (n == 0) break;
    got += n;
  }
  text.resize(got);
  return text;
}

// Well-formed UTF-8 [The Unicode Standard 15.0, sec. 3.9, table 3-7]: the length of the valid
// sequence starting at s[i], or 0.
static std::size_t utf8_length(std::string_view s, std::size_t i) {
  auto b = [&](std::size_t k) { return i + k < s.size() ? (unsigned char)s[i + k] : 0u; };
  auto cont = [&](std::size_t k, unsigned lo = 0x80, unsigned hi = 0xBF) { return b(k) >= lo && b(k) <= hi; };
  unsigned c = b(0);
  if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
  if (c == 0xE0) return cont(1, 0xA0) && cont(2) ? 3 : 0;
  if ((c >= 0xE1 && c <= 0xEC) || c == 0xEE || c == 0xEF) return cont(1) && cont(2) ? 3 : 0;
  if (c == 0xED) return cont(1, 0x80, 0x9F) && cont(2) ? 3 : 0;
  if (c == 0xF0) return cont(1, 0x90) && cont(2) && cont(3) ? 4 : 0;
  if (c >= 0xF1 && c <= 0xF3) return cont(1) && cont(2) && cont(3) ? 4 : 0;
  if (c == 0xF4) return cont(1, 0x80, 0x8F) && cont(2) && cont(3) ? 4 : 0;
  return 0;
}

std::string printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    unsigned char c = (unsigned char)s[i];
    if (c >= 0x20 && c < 0x7f) {
      out += char(c), ++i;
      continue;
    }
    std::size_t n = c >= 0x80 ? utf8_length(s, i) : 0;
    if (n) {
      out.append(s.substr(i, n)), i += n;
      continue;
    }
    static const char* hex = "0123456789abcdef";
    out += "\\x", out += hex[c >> 4], out += hex[c & 15], ++i;
  }
  return out;
}

std::string shown(std::string_view s, std::size_t max) {
  if (s.size() <= max) return printable(s);
  std::size_t cut = max;
  while (cut > 0 && ((unsigned char)s[cut] & 0xC0) == 0x80) --cut;  // not inside a UTF-8 sequence
  return printable(s.substr(0, cut)) + "... (" + std::to_string(s.size()) + " bytes)";
}

std::string suggest_name(std::string_view name, const std::vector<std::string>& candidates) {
  if (name.size() > kMaxSuggestLength) return "";
  // Accept a distance up to max(3, |name|/2).
  std::size_t best_d = std::max<std::size_t>(3, name.size() / 2) + 1;
  std::string best;
  std::size_t row[kMaxSuggestLength + 1];
  const std::size_t n = std::min(candidates.size(), kMaxSuggestCandidates);
  for (std::size_t k = 0; k < n; ++k) {
    const std::string& c = candidates[k];
    // The length difference is a lower bound on the distance.
    if (c.size() > kMaxSuggestLength || (c.size() > name.size() ? c.size() - name.size() : name.size() - c.size()) >= best_d)
      continue;
    // Levenshtein distance by the Wagner-Fischer recurrence [Wagner & Fischer, "The string-to-string
    // correction problem", JACM 21(1), 1974], one row at a time. Row minima never decrease along
    // the rows, so a row whose minimum reaches best_d cannot give a better candidate [Ukkonen,
    // "Algorithms for approximate string matching", Inf. Control 64, 1985]: stop there.
    for (std::size_t j = 0; j <= c.size(); ++j) row[j] = j;
    bool cut = false;
    for (std::size_t i = 1; i <= name.size() && !cut; ++i) {
      std::size_t prev = row[0], lo = i;
      row[0] = i;
      for (std::size_t j = 1; j <= c.size(); ++j) {
        std::size_t cur = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, prev + (name[i - 1] == c[j - 1] ? 0 : 1)});
        prev = cur;
        lo = std::min(lo, row[j]);
      }
      cut = lo >= best_d;
    }
    if (!cut && row[c.size()] < best_d) best_d = row[c.size()], best = c;
  }
  return best;
}

}  // namespace rendeq
