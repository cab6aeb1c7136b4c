// A mesh shape: an OBJ file with its MTL materials (docs/scene-format.md, "OBJ and MTL").
#include <algorithm>
#include <sstream>
#include <unordered_map>
#include "mesh_assimp.hpp"
#include "obj_text.hpp"
#include "scene_builder.hpp"

namespace rendeq::detail {

namespace fs = std::filesystem;

namespace {

// The values of an MTL material that BRDFs map from (MtlValues, bsdf/common.hpp).
MtlValues mtl_values(const tinyobj::material_t& m) {
  MtlValues v{Color(m.diffuse[0], m.diffuse[1], m.diffuse[2]), Color(m.specular[0], m.specular[1], m.specular[2]),
              m.shininess, m.roughness, m.metallic, m.ior};
  v.d = m.dissolve;  // d, else 1 - Tr
  v.illum = m.illum;
  return v;
}

// The BRDF of an MTL material: the `rendeq_brdf` line if there is one (checked by mtl_text against
// mtl_bsdf_names()), else the BRDF that claims its values the most strongly (mtl_bsdf_name: each BRDF's
// mtl_claim; docs/scene-format.md, "OBJ and MTL"). mtl_text.cpp's MtlMaterial::glass asks the same.
std::string mtl_brdf(const tinyobj::material_t& m) {
  auto it = m.unknown_parameter.find("rendeq_brdf");
  if (it != m.unknown_parameter.end()) {
    std::istringstream is(it->second);  // tinyobjloader keeps the rest of the line
    std::string name;
    is >> name;
    return name;
  }
  return mtl_bsdf_name(mtl_values(m));
}

// The parameters of an MTL material's BRDF `type`: the BRDF's own MTL mapping (its from_mtl, e.g.
// Kd->kd, Ks->ks, Ns->shininess; docs/scene-format.md, "OBJ and MTL"), renormalized on request.
Params mtl_params(const tinyobj::material_t& m, const std::string& type, bool renormalize) {
  std::optional<Params> prm = bsdf_params_from_mtl(type, mtl_values(m));
  if (!prm) throw ParamError("BRDF '" + type + "' has no MTL mapping");  // not reached: obj_text checks the name
  if (renormalize) renormalize_bsdf_params(type, *prm);
  return *prm;
}

// The MTL materials of an OBJ file as scene materials (ids) and their emission (Ke, one-sided).
struct MtlMaterials {
  std::vector<std::uint32_t> ids;
  std::vector<std::optional<Emission>> emission;
  std::vector<std::string> warnings;  // what of a material's PBR values is not rendered
};
// `textures`: the MTLs' map_Kd, map_Ks, map_Ns lines (null: the shape's material overrides the MTL's).
MtlMaterials add_mtl_materials(Loader& ld, const std::string& obj, const std::vector<tinyobj::material_t>& mtls,
                               bool renormalize, const std::vector<MtlTextureLine>* textures) {
  MtlMaterials out;
  for (const auto& m : mtls) {
    Color ke(m.emission[0], m.emission[1], m.emission[2]);
    const std::string type = mtl_brdf(m);
    if (m.roughness != 0.f && !mtl_reads_roughness(type)) {
      std::string rough;
      for (const std::string& n : mtl_rough_bsdf_names()) rough += (rough.empty() ? "" : ", ") + n;
      out.warnings.push_back(printable(obj + ": material '" + shown(m.name) + "': 'Pr' is ignored: only a metal " +
                                       "(Pm > 0) or glass maps to a rough BRDF (" + rough + "); this one is " + type));
    }
    try {
      const MtlValues v = mtl_values(m);
      const Params p = mtl_params(m, type, renormalize);
      out.ids.push_back(ld.add_material(m.name, textures ? ld.mtl_material(type, p, v, obj, m.name, *textures)
                                                         : Material{"", make_bsdf(type, p), nullptr, nullptr}));
    } catch (const ParamError& e) {
      std::string what = e.what();
      if (what.find("kd + ks > 1") != std::string::npos)
        what += "; add \"renormalize\": true to the mesh shape to scale both down";
      fail(obj, "material '" + shown(m.name) + "'", what);
    }
    out.emission.push_back(is_black(ke) ? std::nullopt : std::optional<Emission>(Emission{ke, false}));
  }
  return out;
}

// The mesh vertex of each (position, normal, texcoord) index triple, numbered in the order of first
// use: the first (normal, texcoord) of each position in a flat table, the rare others in a hash map.
class VertexIds {
 public:
  explicit VertexIds(std::size_t positions) : first_(positions, kNone), first_nt_(positions, 0) {}
  // The id of (v, n, t), or kNone with the id it would get reserved (the caller adds the vertex).
  std::uint32_t find_or_add(int v, int n, int t, std::uint32_t next) {
    const std::uint64_t nt = (std::uint64_t(std::uint32_t(n)) << 32) | std::uint32_t(t);
    if (first_[std::size_t(v)] == kNone) {
      first_[std::size_t(v)] = next, first_nt_[std::size_t(v)] = nt;
      return kNone;
    }
    if (first_nt_[std::size_t(v)] == nt) return first_[std::size_t(v)];
    auto [it, added] = more_.emplace(Key{std::uint32_t(v), nt}, next);
    return added ? kNone : it->second;
  }
  static constexpr std::uint32_t kNone = 0xffffffffu;

 private:
  struct Key {
    std::uint32_t v;
    std::uint64_t nt;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const { return std::hash<std::uint64_t>()(k.nt * 0x9E3779B97F4A7C15ull ^ k.v); }
  };
  std::vector<std::uint32_t> first_;
  std::vector<std::uint64_t> first_nt_;
  std::unordered_map<Key, std::uint32_t, KeyHash> more_;
};

// The vertex of (position, normal, texcoord) index triple `id` under `tr`; its texture coordinates in
// mesh.uv (0 without), its normal in *normals (0: the face's).
void add_vertex(const ObjData& data, const tinyobj::index_t& id, const Transform& tr, Mesh& mesh,
                std::vector<Vec3>& normals) {
  const float* v = &data.attrib.vertices[3 * std::size_t(id.vertex_index)];
  mesh.p.push_back(tr.point(Vec3(v[0], v[1], v[2])));
  const float* t = id.texcoord_index >= 0 ? &data.attrib.texcoords[2 * std::size_t(id.texcoord_index)] : nullptr;
  mesh.uv.push_back(t ? Vec2(t[0], t[1]) : Vec2(0.f));
  if (id.normal_index < 0) return normals.push_back(Vec3(0.f));
  const float* n = &data.attrib.normals[3 * std::size_t(id.normal_index)];
  Vec3 nw = data.nan_normals.count(id.normal_index) ? Vec3(0.f) : tr.normal(Vec3(n[0], n[1], n[2]));
  float len = glm::length(nw);
  normals.push_back(len > 0.f && std::isfinite(len) ? nw / len : Vec3(0.f));  // zero/NaN: face normal
}

// The faces of every shape of the OBJ file as one mesh: vertices shared by (position, normal, texcoord)
// index, per-vertex normals and texture coordinates (vt) only when every face has them, each face's material (the shape's override, its
// MTL material or `fallback`) and emission (the shape's, else its MTL material's) in *tri_em: one entry
// for the whole mesh when that is the same for every face.
Mesh obj_mesh(const std::string& obj, const ObjData& data, const Transform& tr, const MtlMaterials& mtl,
              const std::optional<std::uint32_t>& override_mat, std::uint32_t fallback,
              const std::optional<Emission>& em, std::vector<std::optional<Emission>>& tri_em) {
  const auto& attrib = data.attrib;
  Mesh mesh;
  const std::size_t nv = attrib.vertices.size() / 3, nn = attrib.normals.size() / 3, ntc = attrib.texcoords.size() / 2;
  std::size_t nt = 0;
  for (const auto& sh : data.shapes) nt += sh.mesh.num_face_vertices.size();
  mesh.idx.reserve(3 * nt);
  mesh.material.reserve(nt);
  const bool uniform_em = em || std::none_of(mtl.emission.begin(), mtl.emission.end(), [](auto& e) { return bool(e); });
  if (uniform_em) tri_em.assign(1, em);
  bool all_normals = true, all_uv = true;
  VertexIds ids(nv);
  std::vector<Vec3> normals;
  for (const auto& sh : data.shapes) {
    for (std::size_t f = 0; f < sh.mesh.num_face_vertices.size(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const auto& id = sh.mesh.indices[3 * f + k];
        if (id.vertex_index < 0 || std::size_t(id.vertex_index) >= nv)
          fail(obj, "shape '" + shown(sh.name) + "' face " + std::to_string(f + 1),
               "vertex index out of range (the file has " + std::to_string(nv) + " vertices)");
        if (id.normal_index >= 0 && std::size_t(id.normal_index) >= nn)
          fail(obj, "shape '" + shown(sh.name) + "' face " + std::to_string(f + 1), "normal index out of range");
        if (id.texcoord_index >= 0 && std::size_t(id.texcoord_index) >= ntc)
          fail(obj, "shape '" + shown(sh.name) + "' face " + std::to_string(f + 1), "texture coordinate index out of range");
        if (id.normal_index < 0) all_normals = false;
        if (id.texcoord_index < 0) all_uv = false;
        std::uint32_t v = ids.find_or_add(id.vertex_index, id.normal_index, id.texcoord_index, std::uint32_t(mesh.p.size()));
        if (v == VertexIds::kNone) v = std::uint32_t(mesh.p.size()), add_vertex(data, id, tr, mesh, normals);
        mesh.idx.push_back(v);
      }
      int mid = sh.mesh.material_ids.empty() ? -1 : sh.mesh.material_ids[f];
      bool from_mtl = !override_mat && mid >= 0 && std::size_t(mid) < mtl.ids.size();
      mesh.material.push_back(from_mtl ? mtl.ids[std::size_t(mid)] : fallback);
      if (!uniform_em)
        tri_em.push_back(mid >= 0 && std::size_t(mid) < mtl.emission.size() ? mtl.emission[std::size_t(mid)]
                                                                             : std::nullopt);
    }
  }
  if (all_normals) mesh.n = std::move(normals);
  if (!all_uv) mesh.uv = {};  // texture coordinates only when every face has them (as normals)
  return mesh;
}

}  // namespace

void Loader::shape_mesh(const Node& s, const Transform& tr, const std::optional<std::uint32_t>& override_mat,
                        const std::optional<Emission>& em) {
  std::string rel = s.require("file").string();
  fs::path p = input_path(s["file"], rel, "mesh file");
  if (assimp_extension(p)) {  // PLY, STL, glTF (src/scene/mesh_assimp.cpp)
    if (s.has("renormalize")) s["renormalize"].error("'renormalize' applies to an OBJ's MTL materials");
    Mesh mesh = read_assimp_mesh(p, tr, override_mat ? *override_mat : default_material(), roots, scene.inputs,
                                 scene.warnings);
    mesh.name = rel;
    if (mesh.idx.empty()) s["file"].error("mesh file '" + p.string() + "' has no faces");
    return add_mesh(std::move(mesh), {em}, s);
  }
  detail::ObjData data;
  try {
    data = detail::parse_obj(p, roots, scene.inputs);
  } catch (const InputFileError& e) {
    s["file"].error("mesh file '" + p.string() + "' " + e.what());
  }
  const bool renormalize = s.has("renormalize") && s["renormalize"].boolean();
  const std::string obj = p.string();

  // The MTL's warnings only when its materials are used (a "material" on the shape overrides them).
  if (!override_mat) scene.warnings.insert(scene.warnings.end(), data.mtl_warnings.begin(), data.mtl_warnings.end());
  scene.warnings.insert(scene.warnings.end(), data.warnings.begin(), data.warnings.end());
  const MtlMaterials mtl = add_mtl_materials(*this, obj, data.materials, renormalize,
                                             override_mat ? nullptr : &data.mtl_textures);
  if (!override_mat) scene.warnings.insert(scene.warnings.end(), mtl.warnings.begin(), mtl.warnings.end());
  const std::uint32_t fallback = override_mat ? *override_mat : default_material();

  std::vector<std::optional<Emission>> tri_em;
  Mesh mesh = obj_mesh(obj, data, tr, mtl, override_mat, fallback, em, tri_em);
  data = detail::ObjData();  // tinyobjloader's arrays are consumed: free them before the mesh's normals
  mesh.name = rel;
  if (mesh.idx.empty()) s["file"].error("mesh file '" + obj + "' has no faces");
  if (tri_em.empty()) tri_em.push_back(std::nullopt);
  add_mesh(std::move(mesh), tri_em, s);
}

}  // namespace rendeq::detail
