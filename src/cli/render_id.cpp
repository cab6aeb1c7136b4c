#include "cli/render_id.hpp"
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <sstream>
#include "rendeq/io/output.hpp"

namespace rendeq::cli {

std::uint64_t fnv1a(const char* data, std::size_t n, std::uint64_t h) {
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 0x100000001b3ull;
  return h;
}

namespace {
std::string hex(std::uint64_t v) {
  std::ostringstream o;
  o << std::hex << v;
  return o.str();
}
// Hashes a regular file's bytes into h, streaming; false if it cannot be read or is not a regular
// file (opened without blocking, checked with fstat: a name replaced by a FIFO does not hang).
bool hash_file(const std::string& path, std::uint64_t& h) {
  const int fd = open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return false;
  struct stat st{};
  bool ok = fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  static thread_local char buf[1 << 16];
  while (ok) {
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = n == 0;
      break;
    }
    h = fnv1a(buf, std::size_t(n), h);
  }
  close(fd);
  return ok;
}
}  // namespace

std::string render_key(const Scene& scene, const std::string& settings) {
  std::uint64_t h = fnv1a(settings.data(), settings.size());
  for (const std::string& f : scene.inputs) {
    if (!hash_file(f, h)) throw IoError(f + ": cannot read it again to key the render");
    h = fnv1a("|", 1, h);
  }
  return hex(h);
}

const std::string& build_id() {
  static const std::string id = [] {
    std::uint64_t h = 0xcbf29ce484222325ull;
    return hash_file("/proc/self/exe", h) ? hex(h) : std::string("unknown");
  }();
  return id;
}

}  // namespace rendeq::cli
