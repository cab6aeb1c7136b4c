// The directories a scene may read files from (include/rendeq/input/input.hpp, InputRoots;
// docs/scene-format.md, "Files a scene reads").
#include <cstring>
#include "rendeq/input/input.hpp"

namespace rendeq {

namespace fs = std::filesystem;

namespace {

// True if `root`'s components are a prefix of `p`'s (both canonical, absolute).
bool under(const fs::path& p, const fs::path& root) {
  auto pi = p.begin();
  for (auto ri = root.begin(); ri != root.end(); ++ri) {
    if (ri->empty()) continue;  // a trailing separator
    if (pi == p.end() || *pi != *ri) return false;
    ++pi;
  }
  return true;
}

}  // namespace

InputRoots::InputRoots(const std::string& scene, const std::vector<std::string>& allowed) {
  std::error_code ec;
  fs::path dir = fs::path(scene).parent_path();
  if (dir.empty()) dir = ".";
  fs::path c = fs::weakly_canonical(fs::absolute(dir, ec), ec);  // a name that is no file (load_scene_from_string)
  roots_.push_back(ec ? fs::absolute(dir).lexically_normal() : c);
  for (const std::string& a : allowed) {
    fs::path r = fs::canonical(a, ec);
    if (ec) throw InputFileError("allowed path '" + a + "' cannot be resolved (" + ec.message() + ")");
    roots_.push_back(r);
  }
}

std::string InputRoots::problem(const fs::path& p) const {
  std::error_code ec;
  // weakly_canonical: every symlink of the existing part resolved, "." and ".." removed.
  const fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (!ec)
    for (const fs::path& r : roots_)
      if (under(c, r)) return "";
  std::string msg = "is outside the scene's directory '" + roots_[0].string() + "'";
  if (roots_.size() > 1) {
    msg += " and the allowed paths";
    for (std::size_t i = 1; i < roots_.size(); ++i) msg += (i > 1 ? ", '" : " '") + roots_[i].string() + "'";
  }
  return msg + " (a scene reads only files under its own directory; allow others with --allow-path)";
}

}  // namespace rendeq
