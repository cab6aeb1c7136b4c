#pragma once
// PLY, STL and glTF 2.0 meshes through Assimp (internal to src/scene/; docs/meshes.md, "PLY, STL and glTF").
#include <filesystem>
#include <string>
#include <vector>
#include "json_node.hpp"
#include "rendeq/input/input.hpp"
#include "rendeq/scene/scene.hpp"

namespace rendeq::detail {

namespace fs = std::filesystem;

// True for the extensions Assimp reads for rendeq: .ply, .stl, .gltf, .glb (any case).
bool assimp_extension(const fs::path& p);

// Why a mesh file of this type read without texture coordinates has none, for the error of a textured
// material on it (Loader::check_shape_uvs).
std::string missing_uv_reason(const fs::path& p);

// The file's triangles under `tr` (and glTF node transforms), in file order, every one with `material`;
// vertex normals and texture coordinates (the first set) when every mesh has them. Bad input throws
// SceneError naming the file and element.
// Assimp opens files only through CheckedIOSystem (assimp_io.hpp): under `roots`, regular, added to `inputs`.
Mesh read_assimp_mesh(const fs::path& p, const Transform& tr, std::uint32_t material, const InputRoots& roots,
                      std::vector<std::string>& inputs, std::vector<std::string>& warnings);

// Throws SceneError if the body of PLY file `file` is shorter than its header declares (ply_check.cpp).
void check_ply_body(const std::string& file);

}  // namespace rendeq::detail
