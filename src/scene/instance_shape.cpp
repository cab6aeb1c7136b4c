// The "instance" shape and a triangle shape's "visible" (docs/meshes.md, "Instances"): an instance
// copies a named triangle shape (mesh, triangles, quad or box) under its own transform, optionally
// with another material, through an Embree instance of that shape's BVH.
#include "rendeq/scene/instance.hpp"
#include <algorithm>
#include <map>
#include <set>
#include "rendeq/scene/alpha.hpp"
#include "scene_builder.hpp"

namespace rendeq::detail {

namespace {

bool emits(const Mesh& m) {
  return std::any_of(m.light.begin(), m.light.end(), [](std::int32_t l) { return l >= 0; });
}

}  // namespace

void Loader::set_visible(const Node& s) {
  Mesh& m = scene.meshes.back();
  m.visible = s["visible"].boolean();
  if (!m.visible && emits(m))
    s["visible"].error("a hidden shape cannot emit light (its lights would shine from nowhere); drop 'emission' "
                       "or 'visible'");
  if (!m.visible && !s.has("name"))
    scene.warnings.push_back(file + ": " + shown_pointer(s.ptr) +
                             ": a shape with \"visible\": false and no 'name' cannot be instanced: it is not rendered");
}

namespace {

// The mesh that instance `s` copies: the shape named by its "of", which must be one triangle shape.
std::uint32_t instanced_mesh(const Loader& ld, const Node& s) {
  Node of = s.require("of");
  const std::string name = of.string();
  auto [lo, hi] = ld.named.equal_range(name);
  if (lo == hi) {
    std::vector<std::string> names;
    for (auto it = ld.named.begin(); it != ld.named.end(); it = ld.named.upper_bound(it->first)) names.push_back(it->first);
    of.error(unknown("shape name", name, names) + (names.empty() ? "; no shape has a 'name'" : ""));
  }
  if (std::next(lo) != hi)
    of.error("the name '" + shown(name) + "' is ambiguous: shapes " + shown_pointer(lo->second.ptr) + " and " +
             shown_pointer(std::next(lo)->second.ptr) + " both have it");
  const Loader::NamedShape& n = lo->second;
  if (n.kind == Loader::NamedShape::kSphere)
    of.error("'" + shown(name) + "' (" + shown_pointer(n.ptr) +
             ") is a sphere: instances copy triangle shapes (mesh, triangles, quad, box); add another sphere instead");
  if (n.kind == Loader::NamedShape::kInstance)
    of.error("'" + shown(name) + "' (" + shown_pointer(n.ptr) + ") is an instance: name the shape it copies");
  const Mesh& m = ld.scene.meshes[n.index];
  if (emits(m))
    of.error("'" + shown(name) + "' (" + shown_pointer(n.ptr) +
             ") emits light (its 'emission' or an MTL Ke): instances of emitters are not supported; copy the shape "
             "instead");
  return n.index;
}

// The box of each instanced mesh's vertices, computed once per mesh.
using Boxes = std::map<std::uint32_t, std::pair<DVec3, DVec3>>;

Instance make_instance(Loader& ld, const Node& s, Boxes& boxes) {
  Instance in;
  in.mesh = instanced_mesh(ld, s);
  Transform tr = s.has("transform") ? parse_transform(s["transform"]) : Transform{};
  if (const std::string why = set_instance_transform(in, tr.m); !why.empty()) s["transform"].error(why);
  if (s.has("material")) {
    in.material = ld.material_ref(s);
    // As a shape's own material (Loader::check_shape_uvs): a texture needs the copied shape's texture
    // coordinates, else every hit would read the texel at (0, 0).
    const Material& mat = ld.scene.materials[*in.material];
    const bool textured = mat.textures && mat.textures->needs_uv;
    if ((textured || (mat.alpha && mat.alpha->needs_uv())) && ld.scene.meshes[in.mesh].uv.empty())
      s["material"].error("material '" + shown(mat.name) + (textured ? "' is textured" : "' has an alpha texture") +
                          " but the shape this instance copies has no texture coordinates (a triangles shape or "
                          "a mesh file without them; use a quad, box or a mesh with OBJ vt, PLY s, t or glTF TEXCOORD_0)");
  }
  if (s.has("name")) in.name = s["name"].string();
  // The copy must stay within single precision, as a shape's vertices must (add_mesh).
  auto [it, added] = boxes.try_emplace(in.mesh, DVec3(kInf), DVec3(-kInf));
  if (added)
    for (const Vec3& v : ld.scene.meshes[in.mesh].p) it->second.first = glm::min(it->second.first, DVec3(v)),
                                                     it->second.second = glm::max(it->second.second, DVec3(v));
  const auto& [lo, hi] = it->second;
  DVec3 corner[8];
  for (int i = 0; i < 8; ++i) {
    DVec3 c(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    corner[i] = DVec3(in.to_world * glm::dvec4(c, 1.0));
    if (!is_finite(Vec3(corner[i]))) s["transform"].error("the transform takes the shape's vertices beyond single precision");
  }
  for (const DVec3& w : corner)  // and within the coordinate limit (loader.hpp)
    for (int k = 0; k < 3; ++k)
      if (!(std::fabs(w[k]) <= kMaxCoordinate))
        s["transform"].error(Node::beyond_coordinates("the copy's bounding-box corner", w[k]));
  return in;
}

}  // namespace

void Loader::parse_instances(const Node& shapes) {
  std::set<std::uint32_t> instanced;
  Boxes boxes;
  for (std::size_t i = 0; i < shapes.j.size(); ++i) {
    Node s = shapes.at(i);
    if (s["type"].string() != "instance") continue;
    const std::size_t first = scene.instances.size();
    scene.instances.push_back(make_instance(*this, s, boxes));
    const std::uint32_t mesh = scene.instances[first].mesh;
    if (instanced.insert(mesh).second && scene.meshes[mesh].visible) {
      // The shape itself renders as an identity instance of its own BVH, so that BVH is built once.
      Instance self;
      self.mesh = mesh;
      self.identity = true;
      self.name = scene.meshes[mesh].name;
      scene.meshes[mesh].visible = false;
      scene.instances.insert(scene.instances.begin() + std::ptrdiff_t(first), std::move(self));
    }
  }
  for (const auto& [name, n] : named)
    if (n.kind == NamedShape::kMesh && !scene.meshes[n.index].visible && !instanced.count(n.index))
      scene.warnings.push_back(file + ": " + shown_pointer(n.ptr) + ": shape '" + printable(name) +
                               "' has \"visible\": false and no instance copies it: it is not rendered");
}

}  // namespace rendeq::detail
