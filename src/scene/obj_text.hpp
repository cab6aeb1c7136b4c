#pragma once
// Reading an OBJ mesh and its MTL files for the scene loader (internal to src/scene/). What
// tinyobjloader lets through is checked on the text (docs/robustness.md, "Errors and exit codes"), in the
// same pass: every file is read once, the OBJ in pieces that are checked before tinyobjloader parses them.
#include <tiny_obj_loader.h>
#include <filesystem>
#include <set>
#include <string>
#include <vector>
#include "mtl_text.hpp"
#include "rendeq/input/input.hpp"

namespace rendeq::detail {

struct ObjData {
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::set<long> nan_normals;  // 0-based indices of normals with a "nan" component
  std::vector<std::string> mtl_warnings;  // "FILE:LINE: ..." for MTL lines that are not rendered as written
  std::vector<std::string> warnings;      // tinyobjloader's other warnings, "FILE: ..."
  std::vector<MtlTextureLine> mtl_textures;  // the map_Kd, map_Ks, map_Ns lines of its MTLs
};

// Reads, checks and parses the OBJ file `obj` in one streaming pass, and the MTL files it names (resolved
// against its directory; one outside `roots` is refused), appending `obj` and every MTL to `inputs`.
// Throws SceneError, or
// InputFileError when `obj` itself cannot be read.
ObjData parse_obj(const std::filesystem::path& obj, const InputRoots& roots, std::vector<std::string>& inputs);

}  // namespace rendeq::detail
