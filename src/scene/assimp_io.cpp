// What Assimp may open while it reads a mesh (src/scene/assimp_io.hpp).
#include "assimp_io.hpp"
#include <filesystem>

namespace rendeq::detail {

namespace fs = std::filesystem;

namespace {
std::string canonical_name(const std::string& file) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(file, ec), ec);
  return ec ? file : c.string();
}
}  // namespace

CheckedIOSystem::CheckedIOSystem(const std::string& mesh, const InputRoots& roots, std::vector<std::string>& inputs)
    : roots_(roots), inputs_(inputs) {
  seen_.insert(canonical_name(mesh));
}

std::string CheckedIOSystem::problem(const std::string& file) const {
  if (std::string pr = roots_.problem(file); !pr.empty()) return pr;
  try {
    check_input_file(file);  // DefaultIOSystem's Exists() and Open() fopen() a FIFO: that blocks
  } catch (const InputFileError& e) {
    return e.what();
  }
  return "";
}

bool CheckedIOSystem::Exists(const char* file) const {
  std::error_code ec;
  if (!fs::exists(file, ec)) return false;  // a probe for an optional file is no error
  const std::string pr = problem(file);
  if (!pr.empty() && refused_.empty()) refused_ = "'" + std::string(file) + "': it " + pr;
  return pr.empty();
}

Assimp::IOStream* CheckedIOSystem::Open(const char* file, const char* mode) {
  const std::string m = mode ? mode : "rb";
  std::string pr = m.find_first_of("wa+") != std::string::npos ? "may not be written" : problem(file);
  if (!pr.empty()) {
    if (refused_.empty()) refused_ = "'" + std::string(file) + "': it " + pr;
    return nullptr;
  }
  if (seen_.insert(canonical_name(file)).second) inputs_.push_back(file);
  return DefaultIOSystem::Open(file, mode);
}

}  // namespace rendeq::detail
