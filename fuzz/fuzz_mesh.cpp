// libFuzzer target: the PLY, STL and glTF loader (rendeq's size and PLY checks, Assimp through the
// checked IOSystem, the mesh conversion: src/scene/mesh_assimp.cpp, ply_check.cpp, assimp_io.cpp). The
// first byte chooses the format (its low two bits: 0 PLY, 1 STL, 2 .gltf, 3 .glb); the rest is the
// file, written to a private directory and loaded through a scene's mesh shape, as `rendeq render`
// would. Any input must load or throw SceneError; anything else is a bug.
#include <stdlib.h>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include "rendeq/scene/loader.hpp"

namespace {
const std::filesystem::path& dir() {
  static const std::filesystem::path d = [] {
    char tmpl[] = "/tmp/rendeq-fuzz-mesh-XXXXXX";
    if (!mkdtemp(tmpl)) std::perror("mkdtemp"), std::abort();
    static const std::string made = tmpl;  // removed at exit
    std::atexit([] { std::error_code ec; std::filesystem::remove_all(made, ec); });
    return std::filesystem::path(tmpl);
  }();
  return d;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kNames[] = {"f.ply", "f.stl", "f.gltf", "f.glb"};
  const char* name = kNames[data[0] & 3];
  std::ofstream(dir() / name, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  const std::string scene = std::string(R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]},
    "shapes": [{"type": "mesh", "file": ")") + name + R"("}]})";
  rendeq::LoadOptions lo;
  lo.commit = false;  // the loader, not Embree's BVH build
  try {
    rendeq::load_scene_from_string(scene, (dir() / "scene.json").string(), lo);
  } catch (const rendeq::SceneError&) {
  }
  return 0;
}
