// JSON scene loader. Every error names the file, the place (JSON pointer or line:column) and the
// problem; unknown keys get the closest valid one; duplicate keys and non-finite numbers are refused.
#define TINYOBJLOADER_USE_MAPBOX_EARCUT_DISABLED
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include "fail.hpp"
#include "obj_text.hpp"
#include "rendeq/scene/input.hpp"
#include "rendeq/scene/lights.hpp"
#include "rendeq/scene/loader.hpp"

namespace rendeq {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

using detail::fail;
using detail::fail_plain;

// "unknown KIND 'NAME'" with the closest of `names` (README, "Errors and exit codes").
// `context` follows the name ("unknown key 'x' for a lambert material").
std::string unknown(const std::string& kind, const std::string& name, const std::vector<std::string>& names,
                    const std::string& context = "") {
  std::string hint = suggest_name(name, names);
  return "unknown " + kind + " '" + shown(name) + "'" + context + (hint.empty() ? "" : " (did you mean '" + hint + "'?)");
}

// A double as the shortest text that reads back as the same value (1.5, 3e+38).
std::string number_text(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::pair<int, int> line_col(const std::string& text, std::size_t byte) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') ++line, col = 1;
    else ++col;
  }
  return {line, col};
}

// A JSON value with its place in the file, for error messages.
struct Node {
  const json& j;
  std::string ptr;
  const std::string& file;

  [[noreturn]] void error(const std::string& what) const { fail(file, ptr, what); }
  Node operator[](const std::string& key) const { return Node{j.at(key), ptr + "/" + key, file}; }
  Node at(std::size_t i) const { return Node{j.at(i), ptr + "/" + std::to_string(i), file}; }
  bool has(const std::string& key) const { return j.is_object() && j.contains(key); }

  void expect_object(const std::vector<std::string>& allowed) const {
    if (!j.is_object()) error("expected an object, found " + std::string(j.type_name()));
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end())
        fail(file, ptr + "/" + it.key(), unknown("key", it.key(), allowed));
    }
  }
  Node require(const std::string& key) const {
    if (!has(key)) error("missing required key '" + key + "'");
    return (*this)[key];
  }
  double number() const {
    if (!j.is_number()) error("expected a number, found " + std::string(j.type_name()));
    double v = j.get<double>();
    if (!std::isfinite(v)) error("number is not finite");
    if (std::fabs(v) > 3.0e38) error("number is out of range for single precision");
    return v;
  }
  double number_in(double lo, double hi, const char* what) const {
    double v = number();
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << what << " must lie in [" << lo << ", " << hi << "], got " << v;
      error(os.str());
    }
    return v;
  }
  // A whole number in [lo, hi]: 1.5 is "WHAT must be an integer, got 1.5" (`what` may say more,
  // e.g. "resolution must be a whole number of pixels (an integer)"); the range is checked after.
  double integer(const std::string& what) const {
    double v = number();
    if (v != std::floor(v)) error(what + (what.find("integer") == std::string::npos ? " must be an integer" : "") +
                                  ", got " + number_text(v));
    return v;
  }
  std::string string() const {
    if (!j.is_string()) error("expected a string, found " + std::string(j.type_name()));
    return j.get<std::string>();
  }
  bool boolean() const {
    if (!j.is_boolean()) error("expected true or false, found " + std::string(j.type_name()));
    return j.get<bool>();
  }
  const json& array(std::size_t n = 0) const {
    if (!j.is_array()) error("expected an array, found " + std::string(j.type_name()));
    if (n && j.size() != n) error("expected an array of " + std::to_string(n) + " elements, found " + std::to_string(j.size()));
    return j;
  }
  Vec3 vec3() const {
    array(3);
    return Vec3(float(at(0).number()), float(at(1).number()), float(at(2).number()));
  }
  // An RGB colour: a triple or one number (grey); non-negative.
  Color color() const {
    Color c = j.is_number() ? Color(float(number())) : vec3();
    if (c.x < 0.f || c.y < 0.f || c.z < 0.f) error("colour components must be non-negative");
    return c;
  }
  // An emitted radiance, intensity or irradiance: a colour of at most kMaxEmission per component
  // (loader.hpp: above it, radiance x throughput / pdf overflows single precision).
  Color emitted(const char* what) const {
    Color c = color();
    double m = 0.0;  // the largest component as written (the float may round above 1e30)
    for (double v : numbers()) m = std::max(m, v);
    if (m > kMaxEmission)
      error(std::string(what) + " " + number_text(m) + " is above the limit of 1e30 (radiance x throughput / pdf "
            "must stay finite in single precision; every sample would be NaN or infinite)");
    return c;
  }
  std::vector<double> numbers() const {
    if (j.is_number()) return {number()};
    array();
    std::vector<double> v;
    for (std::size_t i = 0; i < j.size(); ++i) v.push_back(at(i).number());
    return v;
  }
};

// 4x4 affine transform: M = T * R * S (scale first, then rotations in order, then translation).
struct Transform {
  glm::dmat4 m{1.0};
  bool uniform_scale = true;
  double scale = 1.0;
  Vec3 point(const Vec3& p) const { return Vec3(m * glm::dvec4(DVec3(p), 1.0)); }
  Vec3 normal(const Vec3& n) const {
    return Vec3(glm::transpose(glm::inverse(glm::dmat3(m))) * DVec3(n));
  }
};

Transform parse_transform(const Node& t) {
  t.expect_object({"scale", "rotate", "translate", "matrix"});
  Transform tr;
  if (t.has("matrix")) {
    if (t.has("scale") || t.has("rotate") || t.has("translate"))
      t.error("'matrix' cannot be combined with scale/rotate/translate");
    Node m = t["matrix"];
    m.array(16);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) tr.m[c][r] = m.at(std::size_t(4 * r + c)).number();  // row-major in file
    glm::dmat3 a(tr.m);
    double sx = glm::length(a[0]), sy = glm::length(a[1]), sz = glm::length(a[2]);
    tr.scale = sx;
    tr.uniform_scale = std::fabs(sx - sy) <= 1e-9 * sx && std::fabs(sx - sz) <= 1e-9 * sx &&
                       std::fabs(glm::dot(a[0], a[1])) <= 1e-9 * sx * sy && std::fabs(glm::dot(a[0], a[2])) <= 1e-9 * sx * sz;
  } else {
    glm::dmat4 S(1.0), R(1.0), T(1.0);
    if (t.has("scale")) {
      Node s = t["scale"];
      DVec3 sc = s.j.is_number() ? DVec3(s.number()) : DVec3(s.vec3());
      if (sc.x == 0.0 || sc.y == 0.0 || sc.z == 0.0) s.error("scale must be non-zero");
      S = glm::dmat4(glm::dvec4(sc.x, 0, 0, 0), glm::dvec4(0, sc.y, 0, 0), glm::dvec4(0, 0, sc.z, 0), glm::dvec4(0, 0, 0, 1));
      tr.uniform_scale = sc.x == sc.y && sc.y == sc.z;
      tr.scale = std::fabs(sc.x);
    }
    if (t.has("rotate")) {
      Node r = t["rotate"];
      auto one = [&](const Node& n) {
        n.expect_object({"axis", "angle"});
        DVec3 axis(n.require("axis").vec3());
        if (glm::length(axis) == 0.0) n["axis"].error("rotation axis must be non-zero");
        axis = glm::normalize(axis);
        double a = n.require("angle").number() * M_PI / 180.0;
        // Rodrigues' rotation formula [Rodrigues 1840; pbrt-v4, sec. 3.10.3].
        double c = std::cos(a), s = std::sin(a);
        glm::dmat4 M(1.0);
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 3; ++k) {
            double v = axis[i] * axis[k] * (1 - c) + (i == k ? c : 0.0);
            int e = 3 - i - k;  // the remaining axis when i != k
            if (i != k) v += ((i + 1) % 3 == k ? -1.0 : 1.0) * axis[e] * s;
            M[k][i] = v;  // column k, row i
          }
        R = M * R;
      };
      if (r.j.is_array()) {
        for (std::size_t i = 0; i < r.j.size(); ++i) one(r.at(i));
      } else {
        one(r);
      }
    }
    if (t.has("translate")) T = glm::translate(glm::dmat4(1.0), DVec3(t["translate"].vec3()));
    tr.m = T * R * S;
  }
  return tr;
}

struct Loader {
  std::string file;
  fs::path base;
  Scene& scene;
  std::map<std::string, std::uint32_t> material_ids;

  std::uint32_t add_material(const std::string& name, Bsdf b) {
    scene.materials.push_back({name, std::move(b)});
    return std::uint32_t(scene.materials.size() - 1);
  }

  // kd + ks > 1 creates energy and is refused (the BRDFs throw ParamError) unless the material asks
  // for "renormalize": true, which scales kd and ks by 1/max_channel(kd + ks) (README, "Materials").
  static void renormalize_kd_ks(Params& p, const ParamSpec* specs, std::size_t n) {
    auto def = [&](const char* key) {
      for (std::size_t i = 0; i < n; ++i)
        if (std::string_view(specs[i].name) == key) return specs[i].default_value;
      return 0.f;
    };
    // Malformed values (not one number or an RGB triple) are left for make_bsdf to report.
    for (const char* key : {"kd", "ks"})
      if (p.has(key) && p.values().at(key).size() != 1 && p.values().at(key).size() != 3) return;
    Color kd = p.color("kd", def("kd")), ks = p.color("ks", def("ks"));
    double m = max_component(kd + ks);
    if (!(m > 1.0)) return;
    Color k = Color(float(1.0 / m));
    kd *= k, ks *= k;
    // Rounding may leave the sum a hair above 1; pull ks down to the last ulp (sum <= 1 exactly).
    for (int c = 0; c < 3; ++c)
      while (kd[c] + ks[c] > 1.f) ks[c] = std::nextafter(ks[c], 0.f);
    p.set("kd", {kd.x, kd.y, kd.z});
    p.set("ks", {ks.x, ks.y, ks.z});
  }

  Bsdf parse_bsdf(const Node& m) {
    if (!m.j.is_object()) m.error("a material is an object with a 'type'");
    std::string type = m.require("type").string();
    // The parameter names of this type, to name the offending key (with a did-you-mean).
    std::vector<std::string> names;
    const ParamSpec* specs = nullptr;
    std::size_t nspecs = 0;
    for_each_bsdf_type([&]<class T>() {
      if (type == T::kName) {
        specs = T::kParams.data(), nspecs = T::kParams.size();
        for (const auto& ps : T::kParams) names.emplace_back(ps.name);
      }
    });
    if (!specs) m["type"].error(unknown("material type", type, bsdf_names()));
    const bool has_kd_ks = std::find(names.begin(), names.end(), "ks") != names.end();
    bool renormalize = false;
    Params p;
    for (auto it = m.j.begin(); it != m.j.end(); ++it) {
      if (it.key() == "type") continue;
      if (it.key() == "renormalize" && has_kd_ks) {
        renormalize = m["renormalize"].boolean();
        continue;
      }
      if (std::find(names.begin(), names.end(), it.key()) == names.end()) {
        auto all = names;
        all.push_back("type");
        if (has_kd_ks) all.push_back("renormalize");
        m[it.key()].error(unknown("key", it.key(), all, " for a " + type + " material"));
      }
      Node v = m[it.key()];
      std::vector<double> x = v.numbers();
      for (double d : x)
        if (d < 0.0) v.error("'" + it.key() + "' must be non-negative");
      p.set(it.key(), std::move(x));
    }
    if (renormalize) renormalize_kd_ks(p, specs, nspecs);
    try {
      return make_bsdf(type, p);
    } catch (const ParamError& e) {
      std::string what = e.what();
      if (what.find("kd + ks > 1") != std::string::npos) what += "; add \"renormalize\": true to scale both down";
      m.error(what);
    }
  }

  std::optional<std::uint32_t> default_id;
  std::uint32_t default_material() {
    if (!default_id) default_id = add_material("default", Lambert{Color(0.5f)});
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
      }
    }
    for (const Vec3& v : mesh.p)
      if (!is_finite(v)) where.error("mesh has a non-finite vertex position");
    scene.meshes.push_back(std::move(mesh));
  }

  void shape_quad(const Node& s, const Transform& tr, std::uint32_t mat, const std::optional<Emission>& em) {
    Node v = s.require("vertices");
    v.array(4);
    Mesh m;
    for (std::size_t i = 0; i < 4; ++i) m.p.push_back(tr.point(v.at(i).vec3()));
    // Split along the v0-v2 diagonal: (v0,v1,v2) and (v0,v2,v3) (README, "Conventions").
    m.idx = {0, 1, 2, 0, 2, 3};
    m.material.assign(2, mat);
    add_mesh(std::move(m), {em}, s, true);
  }

  void shape_triangles(const Node& s, const Transform& tr, std::uint32_t mat, const std::optional<Emission>& em) {
    Node v = s.require("vertices");
    Node ix = s.require("indices");
    Mesh m;
    for (std::size_t i = 0; i < v.array().size(); ++i) m.p.push_back(tr.point(v.at(i).vec3()));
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
        for (Vec2 k : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)})
          m.p.push_back(tr.point(c + 0.5f * k.x * u + 0.5f * k.y * v));
        for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.idx.push_back(b + i);
      }
    m.material.assign(12, mat);
    m.convex = true;  // affine maps keep the cube convex
    add_mesh(std::move(m), {em}, s, true);
  }

  void shape_sphere(const Node& s, const Transform& tr, std::uint32_t mat, const std::optional<Emission>& em) {
    if (!tr.uniform_scale) s["transform"].error("a sphere takes only a uniform scale, rotations and a translation");
    Sphere sp;
    sp.center = DVec3(tr.point(s.has("center") ? s["center"].vec3() : Vec3(0.f)));
    double r = s.has("radius") ? s["radius"].number() : 1.0;
    if (!(r > 0.0)) s["radius"].error("radius must be positive");
    sp.radius = r * tr.scale;
    sp.material = mat;
    if (em) {
      Light l;
      l.type = Light::Type::kSphere;
      l.value = em->radiance;
      l.two_sided = em->two_sided;
      l.p = Vec3(sp.center);
      l.radius = float(sp.radius);
      l.area = float(4.0 * M_PI * sp.radius * sp.radius);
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
    cam.position = c.require("position").vec3();
    cam.look_at = c.require("look_at").vec3();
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

  void parse_shape(const Node& s) {
    if (!s.j.is_object()) s.error("a shape is an object with a 'type'");
    std::string type = s.require("type").string();
    static const std::map<std::string, std::vector<std::string>> keys = {
        {"quad", {"type", "name", "vertices", "material", "emission", "transform"}},
        {"triangles", {"type", "name", "vertices", "indices", "material", "emission", "transform"}},
        {"box", {"type", "name", "material", "emission", "transform"}},
        {"sphere", {"type", "name", "center", "radius", "material", "emission", "transform"}},
        {"mesh", {"type", "name", "file", "material", "emission", "transform", "renormalize"}}};
    auto k = keys.find(type);
    if (k == keys.end()) {
      std::vector<std::string> names;
      for (auto& [n, v] : keys) names.push_back(n);
      s["type"].error(unknown("shape type", type, names));
    }
    s.expect_object(k->second);
    Transform tr = s.has("transform") ? parse_transform(s["transform"]) : Transform{};
    auto em = parse_emission(s);
    if (type == "mesh") {
      std::optional<std::uint32_t> mat;
      if (s.has("material")) mat = material_ref(s);
      shape_mesh(s, tr, mat, em);
      return;
    }
    std::uint32_t mat = material_ref(s);
    if (type == "quad") shape_quad(s, tr, mat, em);
    else if (type == "triangles") shape_triangles(s, tr, mat, em);
    else if (type == "box") shape_box(s, tr, mat, em);
    else shape_sphere(s, tr, mat, em);
  }

  void parse_light(const Node& l) {
    if (!l.j.is_object()) l.error("a light is an object with a 'type'");
    std::string type = l.require("type").string();
    Light light;
    if (type == "point") {
      l.expect_object({"type", "position", "intensity"});
      light.type = Light::Type::kPoint;
      light.p = l.require("position").vec3();
      light.value = l.require("intensity").emitted("intensity");
    } else if (type == "directional") {
      l.expect_object({"type", "direction", "irradiance"});
      light.type = Light::Type::kDirectional;
      Vec3 d = l.require("direction").vec3();
      if (!(glm::length(d) > 0.f)) l["direction"].error("direction must be non-zero");
      light.n = glm::normalize(d);
      light.value = l.require("irradiance").emitted("irradiance");
    } else if (type == "environment") {
      l.expect_object({"type", "radiance"});
      light.type = Light::Type::kEnvironment;
      light.value = l.require("radiance").emitted("radiance");
      if (scene.environment >= 0) l.error("only one environment light is allowed");
      scene.environment = int(scene.lights.size());
    } else {
      l["type"].error(unknown("light type", type, {"point", "directional", "environment"}) +
                      "; area lights are shapes with an 'emission'");
    }
    scene.lights.push_back(light);
  }
};

void Loader::shape_mesh(const Node& s, const Transform& tr, const std::optional<std::uint32_t>& override_mat,
                        const std::optional<Emission>& em) {
  std::string rel = s.require("file").string();
  fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : base / rel;
  std::string obj_text;
  try {
    obj_text = read_input_file(p.string(), kMaxObjBytes, "an OBJ file");
  } catch (const InputFileError& e) {
    s["file"].error("mesh file '" + p.string() + "' " + e.what());
  }
  const detail::ObjData data = detail::parse_obj(p, obj_text, scene.inputs);
  obj_text = std::string();  // the text is parsed: free it before the mesh is built
  const bool renormalize = s.has("renormalize") && s["renormalize"].boolean();
  const std::string obj = p.string();
  const auto& attrib = data.attrib;
  const auto& shapes = data.shapes;
  const auto& mtls = data.materials;

  // MTL mapping (README, "OBJ and MTL"): Kd->kd, Ks->ks, Ns->shininess, Ke->emission, illum 3/5/7 -> mirror.
  std::vector<std::uint32_t> mtl_ids;
  std::vector<std::optional<Emission>> mtl_em;
  for (const auto& m : mtls) {
    Color kd(m.diffuse[0], m.diffuse[1], m.diffuse[2]), ks(m.specular[0], m.specular[1], m.specular[2]);
    Color ke(m.emission[0], m.emission[1], m.emission[2]);
    Params prm;
    std::string type;
    if (m.illum == 3 || m.illum == 5 || m.illum == 7) {
      type = "mirror";
      prm.set("reflectance", {ks.x, ks.y, ks.z});
    } else if (is_black(ks)) {
      type = "lambert";
      prm.set("albedo", {kd.x, kd.y, kd.z});
    } else {
      type = "phong";
      prm.set("kd", {kd.x, kd.y, kd.z});
      prm.set("ks", {ks.x, ks.y, ks.z});
      prm.set("shininess", {m.shininess});
      if (renormalize) renormalize_kd_ks(prm, Phong::kParams.data(), Phong::kParams.size());
    }
    try {
      mtl_ids.push_back(add_material(m.name, make_bsdf(type, prm)));
    } catch (const ParamError& e) {
      std::string what = e.what();
      if (what.find("kd + ks > 1") != std::string::npos)
        what += "; add \"renormalize\": true to the mesh shape to scale both down";
      fail(obj, "material '" + shown(m.name) + "'", what);
    }
    mtl_em.push_back(is_black(ke) ? std::nullopt : std::optional<Emission>(Emission{ke, false}));
  }
  std::uint32_t fallback = override_mat ? *override_mat : default_material();

  Mesh mesh;
  mesh.name = rel;
  std::vector<std::optional<Emission>> tri_em;
  const std::size_t nv = attrib.vertices.size() / 3, nn = attrib.normals.size() / 3;
  bool all_normals = true;
  std::map<std::pair<int, int>, std::uint32_t> remap;
  std::vector<Vec3> normals;
  for (const auto& sh : shapes) {
    for (std::size_t f = 0; f < sh.mesh.num_face_vertices.size(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const auto& id = sh.mesh.indices[3 * f + k];
        if (id.vertex_index < 0 || std::size_t(id.vertex_index) >= nv)
          fail(obj, "shape '" + shown(sh.name) + "' face " + std::to_string(f + 1),
               "vertex index out of range (the file has " + std::to_string(nv) + " vertices)");
        if (id.normal_index >= 0 && std::size_t(id.normal_index) >= nn)
          fail(obj, "shape '" + shown(sh.name) + "' face " + std::to_string(f + 1), "normal index out of range");
        if (id.normal_index < 0) all_normals = false;
        auto key = std::make_pair(id.vertex_index, id.normal_index);
        auto it = remap.find(key);
        if (it == remap.end()) {
          it = remap.emplace(key, std::uint32_t(mesh.p.size())).first;
          const float* v = &attrib.vertices[3 * std::size_t(id.vertex_index)];
          mesh.p.push_back(tr.point(Vec3(v[0], v[1], v[2])));
          if (id.normal_index >= 0) {
            const float* n = &attrib.normals[3 * std::size_t(id.normal_index)];
            Vec3 nw = data.nan_normals.count(id.normal_index) ? Vec3(0.f) : tr.normal(Vec3(n[0], n[1], n[2]));
            float len = glm::length(nw);
            normals.push_back(len > 0.f && std::isfinite(len) ? nw / len : Vec3(0.f));  // zero/NaN: face normal
          } else {
            normals.push_back(Vec3(0.f));
          }
        }
        mesh.idx.push_back(it->second);
      }
      int mid = sh.mesh.material_ids.empty() ? -1 : sh.mesh.material_ids[f];
      bool from_mtl = !override_mat && mid >= 0 && std::size_t(mid) < mtl_ids.size();
      mesh.material.push_back(from_mtl ? mtl_ids[std::size_t(mid)] : fallback);
      tri_em.push_back(em ? em : (mid >= 0 && std::size_t(mid) < mtl_em.size() ? mtl_em[std::size_t(mid)] : std::nullopt));
    }
  }
  if (mesh.idx.empty()) s["file"].error("mesh file '" + obj + "' has no faces");
  if (all_normals) mesh.n = std::move(normals);
  if (tri_em.empty()) tri_em.push_back(std::nullopt);
  add_mesh(std::move(mesh), tri_em, s);
}

}  // namespace

std::unique_ptr<Scene> load_scene_from_string(const std::string& text, const std::string& path, const LoadOptions& opt) {
  // Duplicate keys are refused (nlohmann-json silently keeps the last one). The parse callback sees
  // the events in document order; a stack of open containers gives the JSON pointer of each key.
  struct Open {
    bool object;
    std::set<std::string> keys;
    std::string key;
    long index = -1;
  };
  std::vector<Open> stack;
  std::string dup, dup_ptr;
  auto pointer = [&] {
    std::string p;
    for (const Open& o : stack) p += "/" + (o.object ? o.key : std::to_string(o.index));
    return p;
  };
  auto cb = [&](int /*depth*/, json::parse_event_t ev, json& parsed) {
    using E = json::parse_event_t;
    if ((ev == E::object_start || ev == E::array_start || ev == E::value) && !stack.empty() && !stack.back().object)
      ++stack.back().index;
    if (ev == E::object_start) stack.push_back({true, {}, {}, -1});
    else if (ev == E::array_start) stack.push_back({false, {}, {}, -1});
    else if ((ev == E::object_end || ev == E::array_end) && !stack.empty()) stack.pop_back();
    else if (ev == E::key && !stack.empty()) {
      std::string k = parsed.get<std::string>();
      stack.back().key = k;
      if (!stack.back().keys.insert(k).second && dup.empty()) dup = k, dup_ptr = pointer();
    }
    return true;
  };
  json root;
  try {
    root = json::parse(text, cb, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const json::parse_error& e) {
    auto [line, col] = line_col(text, e.byte > 0 ? e.byte - 1 : 0);
    std::string msg = e.what();
    auto pos = msg.find("syntax error");
    fail_plain(path + ":" + std::to_string(line) + ":" + std::to_string(col),
               pos != std::string::npos ? msg.substr(pos) : msg);
  } catch (const json::exception& e) {
    // Number overflow (e.g. 1e999) is an out_of_range error without a position; the message quotes
    // the literal, whose first occurrence gives line and column.
    std::string msg = e.what();
    auto q0 = msg.find('\''), q1 = msg.rfind('\'');
    std::string where = path;
    if (q0 != std::string::npos && q1 > q0) {
      auto at = text.find(msg.substr(q0 + 1, q1 - q0 - 1));
      if (at != std::string::npos) {
        auto [line, col] = line_col(text, at);
        where += ":" + std::to_string(line) + ":" + std::to_string(col);
      }
    }
    auto pos = msg.find("] ");
    fail_plain(where, (pos != std::string::npos ? msg.substr(pos + 2) : msg) + " (not representable as a finite number)");
  }
  if (!dup.empty())
    fail(path, dup_ptr, "duplicate key '" + shown(dup) + "' (each key may appear once per object)");

  auto scene = std::make_unique<Scene>();
  scene->path = path;
  scene->inputs.push_back(path);
  Loader ld{path, fs::path(path).parent_path(), *scene, {}, {}};
  Node r{root, "", path};
  if (!root.is_object()) r.error("a scene is a JSON object");
  r.expect_object({"camera", "materials", "shapes", "lights", "local", "comment"});
  if (r.has("local")) {
    Node l = r["local"];
    l.expect_object({"ambient"});
    if (l.has("ambient")) scene->local_ambient = l["ambient"].color();
  }
  ld.parse_camera(r.require("camera"));
  if (r.has("materials")) ld.parse_materials(r["materials"]);
  if (r.has("shapes")) {
    Node ss = r["shapes"];
    ss.array();
    for (std::size_t i = 0; i < ss.j.size(); ++i) ld.parse_shape(ss.at(i));
  }
  if (r.has("lights")) {
    Node ls = r["lights"];
    ls.array();
    for (std::size_t i = 0; i < ls.j.size(); ++i) ld.parse_light(ls.at(i));
  }
  if (opt.resolution) {
    scene->camera.width = opt.resolution->first;
    scene->camera.height = opt.resolution->second;
  }
  scene->camera.finalize();
  if (opt.commit) scene->commit();
  return scene;
}

std::unique_ptr<Scene> load_scene(const std::string& path, const LoadOptions& opt) {
  std::string text;
  try {
    text = read_input_file(path, kMaxSceneBytes, "a scene file");
  } catch (const InputFileError& e) {
    detail::fail_plain(path, std::string("cannot open the scene file: it ") + e.what());
  }
  return load_scene_from_string(text, path, opt);
}

}  // namespace rendeq
