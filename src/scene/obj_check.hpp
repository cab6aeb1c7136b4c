#pragma once
// The checks of an OBJ file's lines (internal to src/scene/; docs/robustness.md, "Errors and exit codes"):
// what tinyobjloader would read wrongly or skip with only a warning is an error "FILE:LINE: problem".
// Fed line by line (text_lines.hpp's scanner) while the file streams to tinyobjloader.
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>
#include "text_lines.hpp"

namespace rendeq::detail {

struct ObjCheck {
  std::vector<std::filesystem::path> mtls;  // the MTL files the OBJ names (mtllib), resolved against its directory
  std::set<long> nan_normals;               // 0-based indices of normals with a "nan" component
  std::vector<std::pair<int, std::string>> usemtl;  // (line, material name) of each usemtl
};

// The lines in order: what each statement takes, finite numbers, indices in range (negative ones
// against the counts so far, positive ones against the final counts, in finish()). Positions and
// texture coordinates must be finite numbers. A normal may have a "nan" component: it is treated like
// a zero normal (the face normal is used), the rule for degenerate normals. Throws SceneError.
class ObjChecker {
 public:
  explicit ObjChecker(const std::string& file) : file_(file) {}
  void line(int ln, const Tokens& t);
  // The positive indices against the final counts; then the result.
  ObjCheck finish();
  const ObjCheck& so_far() const { return out_; }

 private:
  // A positive index beyond the count at its line. Only those above every earlier one of their kind are
  // kept: the first index beyond the final count is always one of them (all before it are within the
  // count, hence below it), so finish() finds the same first error as with every index kept.
  struct Ref {
    int line;
    long index;
    char kind;
  };
  [[noreturn]] void err(int line, const std::string& what) const;
  void numbers(int ln, const Tokens& t, std::size_t lo, std::size_t hi, const char* what, bool allow_nan = false);
  void element(int ln, const Tokens& t);
  void element_vertex(int ln, std::string_view tok);

  std::string file_;
  ObjCheck out_;
  long nv_ = 0, nvt_ = 0, nvn_ = 0;
  long top_[3] = {0, 0, 0};  // the largest forward index kept, per kind (v, vt, vn)
  std::vector<Ref> forward_;
};

}  // namespace rendeq::detail
