#pragma once
// The scene under construction from its JSON (internal to src/scene/): materials, shapes, lights
// and camera. Every error names the file, the JSON pointer and the problem.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include "json_node.hpp"
#include "mtl_text.hpp"
#include "rendeq/input/input.hpp"
#include "rendeq/scene/lights.hpp"
#include "rendeq/scene/scene.hpp"

namespace rendeq::detail {

namespace fs = std::filesystem;

struct Loader {
  std::string file;
  fs::path base;
  Scene& scene;
  const InputRoots& roots;  // where the scene may read files (docs/scene-format.md, "Files a scene reads")
  std::map<std::string, std::uint32_t> material_ids;
  // `rel` (the value of node `n`) resolved against the scene's directory; refused at `n`, naming the
  // file as "<what> 'PATH'", if it lies outside the roots (loader.cpp).
  fs::path input_path(const Node& n, const std::string& rel, const std::string& what) const;

  std::uint32_t add_material(const std::string& name, Bsdf b) { return add_material(name, Material{"", std::move(b), nullptr, nullptr}); }
  std::uint32_t add_material(const std::string& name, Material m) {
    m.name = name;
    scene.materials.push_back(std::move(m));
    return std::uint32_t(scene.materials.size() - 1);
  }

  // Textures (src/scene/texture_load.cpp; docs/scene-format.md, "Textures"): a parameter's
  // {"texture": ...} or {"checker": ...}, the images read once per file, and the material's bindings
  // with their value ranges checked against the BRDF (clamped with a warning).
  struct TextureUse {
    std::string key;
    Texture tex;
  };
  std::map<std::pair<std::string, bool>, std::shared_ptr<const TextureImage>> images;
  Texture parse_texture(const Node& v);
  std::shared_ptr<const TextureImage> texture_image(const fs::path& p, bool srgb, const std::function<void(const std::string&)>& err);
  Material textured_material(const std::string& type, const Params& p, const std::vector<TextureUse>& uses,
                             const std::string& where);
  // An MTL material's BRDF with its map_Kd, map_Ks, map_Ns lines and its map_d mask (those of material `name` in `lines`).
  Material mtl_material(const std::string& type, const Params& p, const MtlValues& v, const std::string& obj,
                        const std::string& name, const std::vector<MtlTextureLine>& lines);
  // A mesh made by shape `s` whose material is textured (or alpha-textured) must have texture coordinates.
  void check_shape_uvs(const Node& s, std::size_t first_mesh);
  // Alpha masks (src/scene/alpha_load.cpp; docs/textures.md, "Alpha masks"): a material's "alpha", its
  // images read once per file, and a shape's check (no emitter with a mask).
  std::map<std::string, std::shared_ptr<const TextureImage>> alpha_images;
  std::shared_ptr<const AlphaMask> parse_alpha(const Node& v);
  std::shared_ptr<const TextureImage> alpha_image(const fs::path& p, const std::function<void(const std::string&)>& err);
  void check_shape_alpha(const Node& s, std::size_t first_mesh, std::size_t first_sphere);

  Material parse_bsdf(const Node& m) {
    if (!m.j.is_object()) m.error("a material is an object with a 'type'");
    std::string type = m.require("type").string();
    // The parameter names of this type, to name the offending key (with a did-you-mean).
    const auto specs = bsdf_params(type);
    if (!specs) m["type"].error(unknown_type("material type", type, bsdf_names()));
    std::vector<std::string> names;
    for (const auto& ps : *specs) names.emplace_back(ps.name);
    const bool can_renormalize = bsdf_renormalizes(type);
    bool renormalize = false;
    Params p;
    std::vector<TextureUse> uses;
    std::shared_ptr<const AlphaMask> alpha;
    for (auto it = m.j.begin(); it != m.j.end(); ++it) {
      if (it.key() == "type") continue;
      if (it.key() == "alpha") {
        alpha = parse_alpha(m["alpha"]);
        continue;
      }
      if (it.key() == "renormalize" && can_renormalize) {
        renormalize = m["renormalize"].boolean();
        continue;
      }
      if (std::find(names.begin(), names.end(), it.key()) == names.end()) {
        auto all = names;
        all.push_back("type"), all.push_back("alpha");
        if (can_renormalize) all.push_back("renormalize");
        m[it.key()].error(unknown("key", it.key(), all, " for a " + type + " material"));
      }
      Node v = m[it.key()];
      if (v.j.is_object()) {
        uses.push_back({it.key(), parse_texture(v)});
        continue;
      }
      std::vector<double> x = v.numbers();
      for (double d : x)
        if (d < 0.0) v.error("'" + it.key() + "' must be non-negative");
      p.set(it.key(), std::move(x));
    }
    if (renormalize) renormalize_bsdf_params(type, p);
    try {
      Material out = uses.empty() ? Material{"", make_bsdf(type, p), nullptr, nullptr}
                                  : textured_material(type, p, uses, file + ": " + m.ptr);
      out.alpha = std::move(alpha);
      return out;
    } catch (const ParamError& e) {
      std::string what = e.what();
      if (what.find("kd + ks > 1") != std::string::npos) what += "; add \"renormalize\": true to scale both down";
      m.error(what);
    }
  }

  std::optional<std::uint32_t> default_id;
  std::uint32_t default_material() {
    if (!default_id) default_id = add_material("default", default_bsdf());
    return *default_id;
  }

  std::uint32_t material_ref(const Node& shape) {
    if (!shape.has("material")) return default_material();
    Node m = shape["material"];
    if (m.j.is_string()) {
      std::string name = m.string();
      auto it = material_ids.find(name);
      if (it == material_ids.end()) {
        std::vector<std::string> names;
        for (auto& [k, v] : material_ids) names.push_back(k);
        m.error(unknown("material", name, names));
      }
      return it->second;
    }
    return add_material("inline" + m.ptr, parse_bsdf(m));
  }

  std::optional<Emission> parse_emission(const Node& shape) {
    if (!shape.has("emission")) return std::nullopt;
    Node e = shape["emission"];
    e.expect_object({"radiance", "two_sided"});
    Emission em;
    em.radiance = e.require("radiance").emitted("radiance");
    if (e.has("two_sided")) em.two_sided = e["two_sided"].boolean();
    if (is_black(em.radiance)) return std::nullopt;
    return em;
  }

  // Adds a triangle mesh; emission (if any) turns every non-degenerate triangle into a light. With
  // `quads`, triangles 2k and 2k+1 are the quad (v0,v1,v2), (v0,v2,v3) and become one kQuad light
  // when the quad is a rectangle (make_quad_light).
  void add_mesh(Mesh mesh, const std::vector<std::optional<Emission>>& tri_emission, const Node& where,
                bool quads = false) {
    std::size_t nt = mesh.idx.size() / 3;
    mesh.ng.resize(nt);
    mesh.light.assign(nt, -1);
    for (std::size_t t = 0; t < nt; ++t) {
      const Vec3 &a = mesh.p[mesh.idx[3 * t]], &b = mesh.p[mesh.idx[3 * t + 1]], &c = mesh.p[mesh.idx[3 * t + 2]];
      DVec3 n = glm::cross(DVec3(b) - DVec3(a), DVec3(c) - DVec3(a));
      double len = glm::length(n);
      mesh.ng[t] = len > 0.0 && std::isfinite(len) ? Vec3(n / len) : Vec3(0.f);
    }
    std::size_t zero_area = 0;
    for (std::size_t t = 0; t < nt; ++t) {
      const auto& em = tri_emission[tri_emission.size() == 1 ? 0 : t];
      if (!em) continue;
      const std::uint32_t* ix = &mesh.idx[3 * t];
      Light l;
      if (quads && t % 2 == 0 && t + 1 < nt && tri_emission.size() == 1 && ix[3] == ix[0] && ix[4] == ix[2]) {
        const Vec3 v[4] = {mesh.p[ix[0]], mesh.p[ix[1]], mesh.p[ix[2]], mesh.p[ix[5]]};
        if (make_quad_light(v, *em, l)) {
          mesh.light[t] = mesh.light[t + 1] = std::int32_t(scene.lights.size());
          scene.lights.push_back(l);
          ++t;
          continue;
        }
      }
      if (make_triangle_light(mesh.p[ix[0]], mesh.p[ix[1]], mesh.p[ix[2]], *em, l)) {
        mesh.light[t] = std::int32_t(scene.lights.size());
        scene.lights.push_back(l);
      } else ++zero_area;
    }
    if (zero_area)  // docs/robustness.md, "Warnings": an emitter that emits nothing is said
      scene.warnings.push_back(file + ": " + where.ptr + ": " + std::to_string(zero_area) + " of its emitting triangles " +
                               "have zero area and emit nothing");
    where.check_points(mesh.p);
    scene.meshes.push_back(std::move(mesh));
  }

  void shape_quad(const Node& s, const Transform& tr, std::uint32_t mat, const std::optional<Emission>& em) {
    Node v = s.require("vertices");
    v.array(4);
    Mesh m;
    for (std::size_t i = 0; i < 4; ++i) m.p.push_back(tr.point(v.at(i).point("vertex")));
    // Split along the v0-v2 diagonal: (v0,v1,v2) and (v0,v2,v3) (docs/scene-format.md, "shapes").
    m.idx = {0, 1, 2, 0, 2, 3};
    m.uv = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};  // v0 at st (0, 0), v1 at (1, 0), v3 at (0, 1)
    m.material.assign(2, mat);
    add_mesh(std::move(m), {em}, s, true);
  }

  void shape_triangles(const Node& s, const Transform& tr, std::uint32_t mat, const std::optional<Emission>& em) {
    Node v = s.require("vertices");
    Node ix = s.require("indices");
    Mesh m;
    for (std::size_t i = 0; i < v.array().size(); ++i) m.p.push_back(tr.point(v.at(i).point("vertex")));
    if (ix.array().size() % 3 != 0) ix.error("indices must come in threes");
    for (std::size_t i = 0; i < ix.j.size(); ++i) {
      double k = ix.at(i).integer("index");
      if (k < 0 || k >= double(m.p.size()))
        ix.at(i).error("index out of range [0, " + std::to_string(m.p.size()) + ")");
      m.idx.push_back(std::uint32_t(k));
    }
    m.material.assign(m.idx.size() / 3, mat);
    add_mesh(std::move(m), {em}, s);
  }

  void shape_box(const Node& s, const Transform& tr, std::uint32_t mat, const std::optional<Emission>& em) {
    // Unit cube [-0.5, 0.5]^3 (before the transform), faces outward and counter-clockwise.
    Mesh m;
    for (int a = 0; a < 3; ++a)
      for (float sign : {1.f, -1.f}) {
        Vec3 n(0.f), u(0.f), v(0.f);
        n[a] = sign;
        u[(a + 1) % 3] = 1.f;
        v[(a + 2) % 3] = 1.f;
        if (sign < 0.f) std::swap(u, v);
        Vec3 c = 0.5f * n;
        std::uint32_t b = std::uint32_t(m.p.size());
        for (Vec2 k : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)}) {
          m.p.push_back(tr.point(c + 0.5f * k.x * u + 0.5f * k.y * v));
          m.uv.push_back(0.5f * (k + 1.f));  // each face: st in [0, 1]^2 along its edges u, v
        }
        for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.idx.push_back(b + i);
      }
    m.material.assign(12, mat);
    m.convex = true;  // affine maps keep the cube convex
    add_mesh(std::move(m), {em}, s, true);
  }

  void shape_sphere(const Node& s, const Transform& tr, std::uint32_t mat, const std::optional<Emission>& em) {
    if (!tr.uniform_scale) s["transform"].error("a sphere takes only a uniform scale, rotations and a translation");
    Sphere sp;
    sp.center = DVec3(tr.point(s.has("center") ? s["center"].point("center") : Vec3(0.f)));
    double r = s.has("radius") ? s["radius"].number() : 1.0;
    if (!(r > 0.0)) s["radius"].error("radius must be positive");
    sp.radius = r * tr.scale;
    for (int i = 0; i < 3; ++i)  // the sphere's extent, after the transform
      if (!(std::fabs(sp.center[i]) + sp.radius <= kMaxCoordinate))
        s.error(Node::beyond_coordinates("extent (center +- radius, after the transform)", std::fabs(sp.center[i]) + sp.radius));
    sp.material = mat;
    // The rotation part of the transform (uniform scale divided out); its inverse is its transpose.
    sp.to_local = glm::transpose(glm::mat3(glm::dmat3(tr.m) / tr.scale));
    if (em) {
      Light l;
      l.type = Light::Type::kSphere;
      l.value = em->radiance;
      l.two_sided = em->two_sided;
      l.p = Vec3(sp.center);
      l.radius = float(sp.radius);
      l.area = float(4.0 * M_PI * sp.radius * sp.radius);
      if (!(l.area > 0.f))  // docs/robustness.md, "Warnings"
        scene.warnings.push_back(file + ": " + s.ptr + ": the emitting sphere has zero area in single precision: it emits nothing");
      sp.light = std::int32_t(scene.lights.size());
      scene.lights.push_back(l);
    }
    scene.spheres.push_back(sp);
  }

  void shape_mesh(const Node& s, const Transform& tr, const std::optional<std::uint32_t>& override_mat,
                  const std::optional<Emission>& em);

  void parse_materials(const Node& ms) {
    if (!ms.j.is_object()) ms.error("'materials' is an object of named materials");
    for (auto it = ms.j.begin(); it != ms.j.end(); ++it) {
      Node m = ms[it.key()];
      material_ids[it.key()] = add_material(it.key(), parse_bsdf(m));
    }
  }

  void parse_camera(const Node& c) {
    c.expect_object({"type", "position", "look_at", "up", "fov", "height", "resolution"});
    Camera& cam = scene.camera;
    std::string type = c.has("type") ? c["type"].string() : "pinhole";
    if (type == "pinhole") cam.type = Camera::Type::kPinhole;
    else if (type == "orthographic") cam.type = Camera::Type::kOrthographic;
    else c["type"].error("camera type must be 'pinhole' or 'orthographic', found '" + shown(type) + "'");
    cam.position = c.require("position").point("position");
    cam.look_at = c.require("look_at").point("look_at");
    cam.up = c.has("up") ? c["up"].vec3() : Vec3(0, 1, 0);
    if (c.has("fov")) cam.fov_deg = float(c["fov"].number_in(1e-3, 179.0, "fov (degrees)"));
    if (c.has("height")) cam.ortho_height = float(c["height"].number_in(1e-30, 3e38, "height"));
    if (c.has("resolution")) {
      Node r = c["resolution"];
      r.array(2);
      for (std::size_t i = 0; i < 2; ++i) {
        r.at(i).integer("resolution must be a whole number of pixels (an integer)");
        (i ? cam.height : cam.width) = int(r.at(i).number_in(1, 65536, i ? "height" : "width"));
      }
    }
    Vec3 f = cam.look_at - cam.position;
    if (!(glm::length(f) > 0.f)) c.error("look_at must differ from position");
    if (!(glm::length(glm::cross(glm::normalize(f), cam.up)) > 1e-6f)) c.error("up must not be parallel to the view direction");
  }

  // The shape types: their keys and the function that makes one (docs/scene-format.md, "Scene format"); a
  // mesh (no function here) takes its materials from its MTL unless the shape names one.
  using ShapeFn = void (Loader::*)(const Node&, const Transform&, std::uint32_t, const std::optional<Emission>&);
  struct ShapeType {
    std::vector<std::string> keys;
    ShapeFn make;
  };
  static const std::map<std::string, ShapeType>& shape_types() {
    static const std::map<std::string, ShapeType> types = {
        {"quad", {{"type", "name", "vertices", "material", "emission", "transform", "visible"}, &Loader::shape_quad}},
        {"triangles", {{"type", "name", "vertices", "indices", "material", "emission", "transform", "visible"}, &Loader::shape_triangles}},
        {"box", {{"type", "name", "material", "emission", "transform", "visible"}, &Loader::shape_box}},
        {"sphere", {{"type", "name", "center", "radius", "material", "emission", "transform"}, &Loader::shape_sphere}},
        {"mesh", {{"type", "name", "file", "material", "emission", "transform", "renormalize", "visible"}, nullptr}},
        {"instance", {{"type", "name", "of", "transform", "material"}, nullptr}}};
    return types;
  }

  void parse_shape(const Node& s) {
    if (!s.j.is_object()) s.error("a shape is an object with a 'type'");
    std::string type = s.require("type").string();
    auto k = shape_types().find(type);
    if (k == shape_types().end()) {
      std::vector<std::string> names;
      for (auto& [n, v] : shape_types()) names.push_back(n);
      s["type"].error(unknown_type("shape type", type, names));
    }
    s.expect_object(k->second.keys);
    if (type == "instance") return name_shape(s, NamedShape::kInstance, 0);  // made by parse_instances
    Transform tr = s.has("transform") ? parse_transform(s["transform"]) : Transform{};
    auto em = parse_emission(s);
    const std::size_t first_mesh = scene.meshes.size(), first_sphere = scene.spheres.size();
    if (k->second.make) {
      (this->*k->second.make)(s, tr, material_ref(s), em);
    } else {
      std::optional<std::uint32_t> mat;
      if (s.has("material")) mat = material_ref(s);
      shape_mesh(s, tr, mat, em);
    }
    check_shape_uvs(s, first_mesh);
    check_shape_alpha(s, first_mesh, first_sphere);
    // The shape's label (docs/scene-format.md, "Scene format") stays with the one mesh or sphere it made.
    const bool sphere = k->second.make == &Loader::shape_sphere;
    if (s.has("name")) (sphere ? scene.spheres.back().name : scene.meshes.back().name) = s["name"].string();
    name_shape(s, sphere ? NamedShape::kSphere : NamedShape::kMesh,
               std::uint32_t(sphere ? scene.spheres.size() - 1 : scene.meshes.size() - 1));
    if (s.has("visible")) set_visible(s);
  }

  // Instances (src/scene/instance_shape.cpp; docs/meshes.md, "Instances"): the shapes' names, what
  // "visible" says, and the instances, made after every other shape so "of" may name a later one.
  struct NamedShape {
    enum Kind { kMesh, kSphere, kInstance } kind;
    std::uint32_t index;
    std::string ptr;
  };
  std::multimap<std::string, NamedShape> named;
  void name_shape(const Node& s, NamedShape::Kind kind, std::uint32_t index) {
    if (s.has("name")) named.insert({s["name"].string(), NamedShape{kind, index, s.ptr}});
  }
  void set_visible(const Node& s);
  void parse_instances(const Node& shapes);

  // The "file" of an environment light, its scale and rotation, into scene.environment_map; returns
  // its mean radiance (the light's value).
  Color parse_environment_map(const Node& l);

  void parse_light(const Node& l) {
    if (!l.j.is_object()) l.error("a light is an object with a 'type'");
    std::string type = l.require("type").string();
    Light light;
    if (type == "point") {
      l.expect_object({"type", "position", "intensity"});
      light.type = Light::Type::kPoint;
      light.p = l.require("position").point("position");
      light.value = l.require("intensity").emitted("intensity");
    } else if (type == "directional") {
      l.expect_object({"type", "direction", "irradiance"});
      light.type = Light::Type::kDirectional;
      Vec3 d = l.require("direction").vec3();
      if (!(glm::length(d) > 0.f)) l["direction"].error("direction must be non-zero");
      light.n = glm::normalize(d);
      light.value = l.require("irradiance").emitted("irradiance");
    } else if (type == "environment") {
      l.expect_object({"type", "radiance", "file", "scale", "rotate"});
      light.type = Light::Type::kEnvironment;
      if (scene.environment >= 0) l.error("only one environment light is allowed");
      if (l.has("file")) light.value = parse_environment_map(l);  // src/scene/envmap_load.cpp
      else light.value = l.require("radiance").emitted("radiance");
      for (const char* k : {"scale", "rotate"})
        if (!l.has("file") && l.has(k)) l[k].error(std::string("'") + k + "' applies to an environment map: give its 'file'");
      scene.environment = int(scene.lights.size());
    } else {
      l["type"].error(unknown_type("light type", type, {"point", "directional", "environment"}) +
                      "; area lights are shapes with an 'emission'");
    }
    scene.lights.push_back(light);
  }
};

}  // namespace rendeq::detail
