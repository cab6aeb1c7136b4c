#pragma once
// What Assimp may open while it reads a mesh (internal to src/scene/; docs/scene-format.md, "Files a
// scene reads"): every file it asks for (the mesh itself, a glTF's external buffers and images) must
// lie under the scene's roots and be a regular file (checked with stat(), so a FIFO never blocks),
// and is added to the scene's inputs (the render key hashes them: src/cli/render_id.cpp).
#include <assimp/DefaultIOSystem.h>
#include <set>
#include <string>
#include <vector>
#include "rendeq/input/input.hpp"

namespace rendeq::detail {

class CheckedIOSystem : public Assimp::DefaultIOSystem {
 public:
  // `mesh` is the mesh file (already in `inputs`).
  CheckedIOSystem(const std::string& mesh, const InputRoots& roots, std::vector<std::string>& inputs);
  bool Exists(const char* file) const override;
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override;
  // The first refused file, "'PATH': it is outside ..." or "'PATH': it is not a regular file (a FIFO)"; "" if none.
  const std::string& refused() const { return refused_; }

 private:
  std::string problem(const std::string& file) const;  // "" if `file` may be opened
  const InputRoots& roots_;
  std::vector<std::string>& inputs_;
  std::set<std::string> seen_;  // canonical paths of the inputs added
  mutable std::string refused_;
};

}  // namespace rendeq::detail
