// PLY, STL and glTF 2.0 meshes through Assimp (docs/meshes.md, "PLY, STL and glTF"): read with no
// post-processing at all (no vertex joining, triangulation, normal generation or reordering), so the
// triangles are the file's, in its order, with their normals and first texture-coordinate set;
// rendeq's own checks then name the file and the element.
#include "mesh_assimp.hpp"
#include <assimp/BaseImporter.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>
#include <assimp/scene.h>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include "assimp_io.hpp"
#include "fail.hpp"

namespace rendeq::detail {

namespace {

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

// The per-vertex attributes of the meshes read so far: normals and texture coordinates (kept only
// if every mesh has them, as an OBJ's).
struct Attributes {
  std::vector<Vec3> normals;
  std::vector<Vec2> uv;
  bool all_normals = true, all_uv = true;
};

// Vertices of one Assimp mesh, joined only where position, normal and texture coordinates are
// bit-identical (Assimp's PLY reader gives every face its own corners; the triangles are unchanged by
// the join).
class Joiner {
 public:
  std::uint32_t id(const Vec3& p, const Vec3& n, const Vec2& uv, Mesh& out, Attributes& at) {
    Key k;
    std::memcpy(k.b, &p, 12), std::memcpy(k.b + 3, &n, 12), std::memcpy(k.b + 6, &uv, 8);
    auto [it, added] = ids_.try_emplace(k, std::uint32_t(out.p.size()));
    if (added) out.p.push_back(p), at.normals.push_back(n), at.uv.push_back(uv);
    return it->second;
  }

 private:
  struct Key {
    std::uint32_t b[8];
    bool operator==(const Key& o) const { return std::memcmp(b, o.b, sizeof b) == 0; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;
      for (std::uint32_t v : k.b) h = (h ^ v) * 1099511628211ull;
      return std::size_t(h);
    }
  };
  std::unordered_map<Key, std::uint32_t, Hash> ids_;
};

// The mesh's first texture-coordinate set (u, v), or none: PLY's s, t (or u, v) vertex properties,
// glTF's TEXCOORD_0 (which Assimp turns from glTF's top-left origin to OBJ's bottom-left one, v' = 1 - v).
std::vector<Vec2> ai_uv(const std::string& file, const std::string& where, const aiMesh& m) {
  if (!m.HasTextureCoords(0) || m.mNumUVComponents[0] < 2) return {};
  std::vector<Vec2> uv(m.mNumVertices);
  for (unsigned v = 0; v < m.mNumVertices; ++v) {
    const aiVector3D& t = m.mTextureCoords[0][v];
    if (!std::isfinite(t.x) || !std::isfinite(t.y))
      fail_plain(file, where + " vertex " + std::to_string(v) + ": non-finite texture coordinates");
    uv[v] = Vec2(t.x, t.y);
  }
  return uv;
}

// One Assimp mesh (under its node's transform `node`, then the shape's `tr`) appended to `out`.
void add_ai_mesh(const std::string& file, const aiMesh& m, unsigned mi, const glm::dmat4& node, const Transform& tr,
                 std::uint32_t material, Mesh& out, Attributes& at) {
  const std::string where = "mesh " + std::to_string(mi) + (m.mName.length ? " ('" + shown(m.mName.C_Str()) + "')" : "");
  const glm::dmat4 full = tr.m * node;
  const glm::dmat3 nm = glm::transpose(glm::inverse(glm::dmat3(full)));  // normals: inverse transpose [pbrt-v4, sec. 3.10.1]
  if (!m.mNormals) at.all_normals = false;
  const std::vector<Vec2> uv = ai_uv(file, where, m);
  if (uv.empty()) at.all_uv = false;
  std::vector<Vec3> p(m.mNumVertices), n(m.mNumVertices, Vec3(0.f));
  for (unsigned v = 0; v < m.mNumVertices; ++v) {
    const aiVector3D& a = m.mVertices[v];
    if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(a.z))
      fail_plain(file, where + " vertex " + std::to_string(v) + ": non-finite position");
    p[v] = Vec3(full * glm::dvec4(a.x, a.y, a.z, 1.0));
    if (m.mNormals) {
      const aiVector3D& b = m.mNormals[v];
      const Vec3 w(nm * DVec3(b.x, b.y, b.z));  // rounded, then normalized, as an OBJ's (mesh_shape.cpp)
      const float len = glm::length(w);
      n[v] = len > 0.f && std::isfinite(len) ? w / len : Vec3(0.f);  // zero/NaN: the face normal
    }
  }
  Joiner join;
  std::vector<std::uint32_t> ids(m.mNumVertices, 0xffffffffu);
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    const aiFace& face = m.mFaces[f];
    if (face.mNumIndices < 3) continue;  // points and lines: counted by the caller
    std::uint32_t c[3];
    for (unsigned k = 0; k < face.mNumIndices; ++k) {
      const unsigned i = face.mIndices[k];
      if (i >= m.mNumVertices)
        fail_plain(file, where + " face " + std::to_string(f) + ": vertex index " +  // a signed index read as unsigned
                             (i >= 0x80000000u ? std::to_string(std::int32_t(i)) : std::to_string(i)) +
                             " out of range (the mesh has " + std::to_string(m.mNumVertices) + " vertices)");
      if (ids[i] == 0xffffffffu) ids[i] = join.id(p[i], n[i], uv.empty() ? Vec2(0.f) : uv[i], out, at);
      // A polygon as the fan (v0, v_k-1, v_k), as quad shapes split (docs/scene-format.md, "shapes").
      if (k < 2) c[k] = ids[i];
      else {
        c[2] = ids[i];
        out.idx.insert(out.idx.end(), {c[0], c[1], c[2]});
        out.material.push_back(material);
        c[1] = c[2];
      }
    }
  }
}

void add_node(const std::string& file, const aiScene& sc, const aiNode& node, const glm::dmat4& parent,
              const Transform& tr, std::uint32_t material, Mesh& out, Attributes& at) {
  const aiMatrix4x4& a = node.mTransformation;  // row-major: a[r][c]
  glm::dmat4 local;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) local[c][r] = a[r][c];
  const double det = glm::determinant(glm::dmat3(local));  // a singular node matrix flattens its meshes
  if (!(std::fabs(det) > 0.0) || !std::isfinite(det))
    fail_plain(file, "node '" + shown(node.mName.C_Str()) + "': its transform matrix is singular (determinant " +
                         std::to_string(det) + ")");
  const glm::dmat4 m = parent * local;
  for (unsigned i = 0; i < node.mNumMeshes; ++i)
    add_ai_mesh(file, *sc.mMeshes[node.mMeshes[i]], node.mMeshes[i], m, tr, material, out, at);
  for (unsigned i = 0; i < node.mNumChildren; ++i) add_node(file, sc, *node.mChildren[i], m, tr, material, out, at);
}

// Assimp's warnings and errors while one file loads (its global logger, attached for that load):
// what it drops or ignores is said (docs/robustness.md, "Warnings").
class AssimpLog : public Assimp::LogStream {
 public:
  AssimpLog() {
    Assimp::DefaultLogger::create(nullptr, Assimp::Logger::NORMAL, 0);
    Assimp::DefaultLogger::get()->attachStream(this, Assimp::Logger::Warn | Assimp::Logger::Err);
  }
  ~AssimpLog() override {
    Assimp::DefaultLogger::get()->detachStream(this, Assimp::Logger::Warn | Assimp::Logger::Err);
    Assimp::DefaultLogger::kill();
  }
  void write(const char* m) override {
    std::string s(m);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    for (const char* prefix : {"Warn,  T0: ", "Error, T0: "})
      if (s.rfind(prefix, 0) == 0) s = s.substr(std::strlen(prefix));
    messages.push_back(s);
  }
  std::vector<std::string> messages;
};

// The declared sizes of a mesh file before Assimp reads it (docs/robustness.md, "Size limits"): the
// file size against kMaxAssimpBytes; a .glb's header length and chunk lengths [glTF 2.0, sec. 4.4
// "Binary glTF Layout": a 12-byte header magic, version, length; chunks of length, type, data]
// against the file's size (a 588-byte .glb claiming a 4 GB JSON chunk ran 32 s at 4.2 GB).
void check_declared_size(const std::string& file, const fs::path& p) {
  std::error_code ec;
  const std::uint64_t size = fs::file_size(p, ec);
  if (ec) return;  // Assimp says why it cannot read it
  if (size > kMaxAssimpBytes)
    fail_plain(file, "it is " + std::to_string(size) + " bytes, more than the limit of 2 GiB for a PLY, STL or glTF file");
  if (lower_ext(p) != ".glb") return;
  std::ifstream in(file, std::ios::binary);
  auto u32 = [&](std::uint64_t at) -> std::uint64_t {
    unsigned char b[4] = {0, 0, 0, 0};
    in.seekg(std::streamoff(at));
    if (!in.read(reinterpret_cast<char*>(b), 4)) fail_plain(file, "truncated: the .glb header or a chunk header is cut off");
    return std::uint64_t(b[0]) | std::uint64_t(b[1]) << 8 | std::uint64_t(b[2]) << 16 | std::uint64_t(b[3]) << 24;
  };
  if (u32(0) != 0x46546C67u) fail_plain(file, "not a binary glTF file (no 'glTF' magic)");
  if (const std::uint64_t len = u32(8); len != size)
    fail_plain(file, "its header declares " + std::to_string(len) + " bytes, the file has " + std::to_string(size));
  for (std::uint64_t at = 12; at < size;) {
    const std::uint64_t len = u32(at);
    if (len > size - at - 8 || at + 8 > size)
      fail_plain(file, "the chunk at byte " + std::to_string(at) + " declares " + std::to_string(len) +
                           " bytes, more than the file's remaining " + std::to_string(size - std::min(size, at + 8)));
    at += 8 + len;
  }
}

// Leaves `imp` only the readers of the file's extension (PLY, STL, glTF): a file Assimp's own reader of
// its extension refuses is otherwise handed to whichever reader recognizes its content, e.g. a ".gltf"
// that holds a PLY header, which bypasses check_ply_body (and Assimp 5.2's PLY reader reads past the
// end of such a file: found by fuzz/fuzz_mesh.cpp, kept in fuzz/regressions/mesh/).
void keep_readers_of(Assimp::Importer& imp, const std::string& ext) {
  std::vector<Assimp::BaseImporter*> other;
  for (std::size_t i = 0; i < imp.GetImporterCount(); ++i) {
    std::istringstream exts(imp.GetImporterInfo(i)->mFileExtensions);
    bool mine = false;
    for (std::string e; exts >> e;) mine |= "." + e == ext;
    if (!mine) other.push_back(imp.GetImporter(i));
  }
  for (Assimp::BaseImporter* r : other)
    if (imp.UnregisterLoader(r) == AI_SUCCESS) delete r;  // unregistered, the reader is ours to delete
}

}  // namespace

bool assimp_extension(const fs::path& p) {
  const std::string e = lower_ext(p);
  return e == ".ply" || e == ".stl" || e == ".gltf" || e == ".glb";
}

std::string missing_uv_reason(const fs::path& p) {
  const std::string e = lower_ext(p);
  if (e == ".ply") return "the PLY file has no vertex properties s, t (or u, v)";
  if (e == ".gltf" || e == ".glb") return "a glTF primitive of it has no TEXCOORD_0 attribute";
  if (e == ".stl") return "an STL file has none: use an OBJ with vt, a PLY with s, t or a glTF with TEXCOORD_0";
  return "rendeq reads texture coordinates from OBJ (vt), PLY (s, t) and glTF (TEXCOORD_0) meshes";
}

Mesh read_assimp_mesh(const fs::path& p, const Transform& tr, std::uint32_t material, const InputRoots& roots,
                      std::vector<std::string>& inputs, std::vector<std::string>& warnings) {
  const std::string file = p.string();
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) fail_plain(file, "cannot open the mesh file: it is missing or not a regular file");
  inputs.push_back(file);
  check_declared_size(file, p);
  if (lower_ext(p) == ".ply") check_ply_body(file);  // src/scene/ply_check.cpp
  Assimp::Importer imp;
  auto* io = new CheckedIOSystem(file, roots, inputs);  // the importer owns and deletes it
  imp.SetIOHandler(io);
  keep_readers_of(imp, lower_ext(p));
  AssimpLog log;
  // No post-processing flags: Assimp's steps join, split, reorder or triangulate (docs/meshes.md).
  const aiScene* sc = imp.ReadFile(file, 0);
  if (!io->refused().empty()) fail_plain(file, "cannot read " + io->refused());
  for (const std::string& m : log.messages) {
    if (m.find("out-of-range indices") != std::string::npos)  // Assimp dropped those faces
      fail_plain(file, "faces with out-of-range vertex indices (Assimp: " + m + ")");
    warnings.push_back(printable(file + ": Assimp: " + m));
  }
  if (!sc || (sc->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !sc->mRootNode)
    fail_plain(file, std::string("cannot read the mesh: ") + (sc ? "the file is incomplete" : imp.GetErrorString()));
  Mesh out;
  Attributes at;
  at.all_normals = at.all_uv = sc->mNumMeshes > 0;
  add_node(file, *sc, *sc->mRootNode, glm::dmat4(1.0), tr, material, out, at);
  if (at.all_normals) out.n = std::move(at.normals);
  if (at.all_uv) out.uv = std::move(at.uv);  // the first texture-coordinate set, when every mesh has one
  std::size_t skipped = 0;
  for (unsigned i = 0; i < sc->mNumMeshes; ++i)
    for (unsigned f = 0; f < sc->mMeshes[i]->mNumFaces; ++f) skipped += sc->mMeshes[i]->mFaces[f].mNumIndices < 3;
  if (skipped)
    warnings.push_back(printable(file + ": " + std::to_string(skipped) + " point or line primitives are not rendered"));
  unsigned named = 0;  // Assimp adds a "DefaultMaterial" of its own where the file has none (PLY, STL: unnamed)
  const bool has_materials = lower_ext(p) == ".gltf" || lower_ext(p) == ".glb";
  for (unsigned i = 0; has_materials && i < sc->mNumMaterials; ++i) {
    aiString name;
    sc->mMaterials[i]->Get(AI_MATKEY_NAME, name);
    named += name.length > 0 && std::strcmp(name.C_Str(), AI_DEFAULT_MATERIAL_NAME) != 0;
  }
  if (named)
    warnings.push_back(printable(file + ": its materials are not read (the shape's 'material', else the default, is used)"));
  return out;
}

}  // namespace rendeq::detail
