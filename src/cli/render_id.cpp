#include "cli/render_id.hpp"
#include <fstream>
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
// Hashes a file's bytes into h; false if it cannot be read.
bool hash_file(const std::string& path, std::uint64_t& h) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) h = fnv1a(buf, std::size_t(in.gcount()), h);
  return in.eof();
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
