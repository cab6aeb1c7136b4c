// Textures in the scene file (docs/scene-format.md, "Textures"): parsing a parameter's texture, reading
// its image once per file, binding textures to a BRDF's parameters and checking their value ranges.
#include <cctype>
#include <cmath>
#include <sstream>
#include "rendeq/io/exr_read.hpp"
#include "rendeq/scene/alpha.hpp"
#include "mesh_assimp.hpp"
#include "scene_builder.hpp"
#include "text_lines.hpp"

namespace rendeq::detail {

namespace {

std::string color_text(const Color& c) {
  std::ostringstream os;
  if (c.x == c.y && c.y == c.z) os << c.x;
  else os << "[" << c.x << ", " << c.y << ", " << c.z << "]";
  return os.str();
}

// The values of every parameter with each binding at lo + t (hi - lo); "" if the BRDF accepts them,
// else its reason.
template <class T>
std::string try_corner(const MaterialTextures& mt, const std::vector<Color>& lo, const std::vector<Color>& hi, double t) {
  std::vector<Color> v = mt.base;
  for (std::size_t i = 0; i < mt.bindings.size(); ++i)
    v[mt.bindings[i].slot] = lo[i] + float(t) * (hi[i] - lo[i]);
  try {
    T::from_params(Params::view(T::kParams, v.data()));
    return "";
  } catch (const ParamError& e) {
    return e.what();
  }
}

// Binds the textures to T's parameters. Range check: the BRDF's own checks (from_params) at the
// corner of every texture at its smallest value and at the corner of every texture at its largest;
// where a corner is refused, the textures' range is narrowed by bisection on the segment between the
// corners to the last accepted point and looked-up values are clamped to it, with a warning. The BRDFs'
// checks are bounds on single values or sums (albedo <= 1, kd + ks <= 1, roughness > 0), so a box whose
// corners pass passes everywhere.
template <class T>
Material bind(const Params& p, const std::vector<Loader::TextureUse>& uses, const std::string& where,
              std::vector<std::string>& warnings) {
  static_assert(T::kParams.size() <= 16, "MaterialTextures::at holds 16 parameter values");
  auto mt = std::make_shared<MaterialTextures>();
  mt->build = &build_bsdf_from_values<T>;
  for (const ParamSpec& s : T::kParams)
    mt->base.push_back(s.kind == ParamKind::kColor ? p.color(s) : Color(p.scalar(s)));
  std::vector<Color> lo, hi;
  for (const auto& u : uses) {
    TextureBinding b;
    for (std::size_t i = 0; i < T::kParams.size(); ++i)
      if (u.key == T::kParams[i].name) b.slot = i, b.scalar = T::kParams[i].kind == ParamKind::kScalar;
    b.tex = u.tex;
    Color l, h;
    b.tex.range(l, h);
    if (b.scalar) l = Color(std::min({l.x, l.y, l.z})), h = Color(std::max({h.x, h.y, h.z}));
    lo.push_back(l), hi.push_back(h);
    mt->bindings.push_back(b);
  }
  std::string names;
  for (const auto& u : uses) names += (names.empty() ? "'" : ", '") + u.key + "' (" + u.tex.source + ")";
  const std::string at_lo = try_corner<T>(*mt, lo, hi, 0.0), at_hi = try_corner<T>(*mt, lo, hi, 1.0);
  double t_lo = 0.0, t_hi = 1.0;
  if (!at_lo.empty()) {
    if (!at_hi.empty())
      throw ParamError("the textures of " + names + " give refused values at their smallest and their largest: " + at_lo);
    double a = 0.0, b = 1.0;  // a refused, b accepted
    for (int i = 0; i < 40; ++i) (try_corner<T>(*mt, lo, hi, 0.5 * (a + b)).empty() ? b : a) = 0.5 * (a + b);
    t_lo = b;
    warnings.push_back(where + ": textures of " + names + ": at their smallest values " + at_lo +
                       "; looked-up values are clamped from below");
  }
  if (!at_hi.empty()) {
    double a = t_lo, b = 1.0;  // a accepted, b refused
    for (int i = 0; i < 40; ++i) (try_corner<T>(*mt, lo, hi, 0.5 * (a + b)).empty() ? a : b) = 0.5 * (a + b);
    t_hi = a;
    warnings.push_back(where + ": textures of " + names + ": at their largest values " + at_hi +
                       "; looked-up values are clamped from above");
  }
  std::vector<Color> top = mt->base;
  for (std::size_t i = 0; i < mt->bindings.size(); ++i) {
    TextureBinding& b = mt->bindings[i];
    const Color l = lo[i] + float(t_lo) * (hi[i] - lo[i]), h = lo[i] + float(t_hi) * (hi[i] - lo[i]);
    if (t_lo > 0.0) b.lo = l;
    if (t_hi < 1.0) {
      b.hi = h;
      warnings.back() += " ('" + uses[i].key + "' at most " + color_text(h) + ")";
    }
    top[b.slot] = h;
  }
  // The material's BRDF as the rest of rendeq sees it (lobes, effect plan): every texture at its largest.
  Material m{"", T::from_params(Params::view(T::kParams, top.data())), nullptr, nullptr};
  mt->fallback = m.bsdf;
  m.textures = mt;
  return m;
}

}  // namespace

std::shared_ptr<const TextureImage> Loader::texture_image(const fs::path& p, bool srgb,
                                                   const std::function<void(const std::string&)>& err) {
  auto key = std::make_pair(p.string(), srgb);
  if (auto it = images.find(key); it != images.end()) return it->second;
  try {
    auto im = read_texture_image(p.string(), srgb);
    scene.inputs.push_back(p.string());
    return images[key] = im;
  } catch (const ImageInputError& e) {
    err("image '" + p.string() + "' " + e.what());
  }
  return nullptr;  // not reached: err throws
}

Texture Loader::parse_texture(const Node& v) {
  Texture t;
  if (v.has("checker")) {
    v.expect_object({"checker", "scale"});
    Node c = v["checker"];
    c.expect_object({"a", "b"});
    t.check_a = c.has("a") ? c["a"].color() : Color(0.f);
    t.check_b = c.has("b") ? c["b"].color() : Color(1.f);
    t.source = "checker";
  } else {
    v.expect_object({"texture", "scale", "wrap", "encoding", "factor"});
    const std::string rel = v.require("texture").string();
    const fs::path p = input_path(v["texture"], rel, "image");
    bool srgb = true;
    if (v.has("encoding")) {
      const std::string e = v["encoding"].string();
      if (e != "srgb" && e != "linear") v["encoding"].error(unknown_type("encoding", e, {"srgb", "linear"}));
      srgb = e == "srgb";
    }
    if (v.has("wrap")) {
      const std::string w = v["wrap"].string();
      if (w != "repeat" && w != "clamp") v["wrap"].error(unknown_type("wrap mode", w, {"repeat", "clamp"}));
      t.wrap = w == "clamp" ? TextureWrap::kClamp : TextureWrap::kRepeat;
    }
    if (v.has("factor")) t.factor = v["factor"].color();
    Node tn = v["texture"];
    t.image = texture_image(p, srgb, [&](const std::string& what) { tn.error(what); });
    t.source = p.string();
  }
  if (v.has("scale")) {
    Node s = v["scale"];
    s.array(2);
    t.scale = Vec2(float(s.at(0).number()), float(s.at(1).number()));
  }
  return t;
}

Material Loader::textured_material(const std::string& type, const Params& p, const std::vector<TextureUse>& uses,
                                   const std::string& where) {
  std::optional<Material> out;
  for_each_bsdf_type([&]<class T>() {
    if (!out && type == T::kName) {
      validate_params(T::kName, T::kParams.data(), T::kParams.size(), p);
      if constexpr (HasKeyCheck<T>) {  // parameters that exclude each other, given as values or textures
        std::set<std::string> keys;
        for (const auto& kv : p.values()) keys.insert(kv.first);
        for (const auto& u : uses) keys.insert(u.key);
        T::check_keys(keys);
      }
      out = bind<T>(p, uses, where, scene.warnings);
    }
  });
  if (!out) throw ParamError("unknown material type '" + type + "'");  // not reached: parse_bsdf checked it
  return *out;
}

void Loader::check_shape_uvs(const Node& s, std::size_t first_mesh) {
  for (std::size_t i = first_mesh; i < scene.meshes.size(); ++i) {
    const Mesh& m = scene.meshes[i];
    if (!m.uv.empty()) continue;
    bool warned = false;
    for (std::uint32_t id : m.material) {
      const Material& mat = scene.materials[id];
      if (bsdf_anisotropic(mat.bsdf) && !warned) {  // docs/scene-format.md, "Tangents"
        warned = true;
        scene.warnings.push_back(file + ": " + shown_pointer(s.ptr) + ": material '" + shown(mat.name) +
                                 "' is anisotropic but this shape has no texture coordinates: its tangent, and so the "
                                 "direction of the anisotropy, is an arbitrary one from the normal (give it uvs)");
      }
      const bool textured = mat.textures && mat.textures->needs_uv;
      if (!textured && !(mat.alpha && mat.alpha->needs_uv())) continue;
      std::string why = " (a triangles shape has none; use a quad, box, sphere or a mesh with OBJ vt, PLY s, t or glTF TEXCOORD_0)";
      if (s.has("file")) {
        std::string ext = fs::path(s["file"].string()).extension().string();
        for (char& c : ext) c = char(std::tolower((unsigned char)c));
        why = ext == ".obj" ? " (its OBJ needs a 'vt' on every face)"
                            : " (" + missing_uv_reason(fs::path(s["file"].string())) + ")";  // mesh_assimp.cpp
      }
      s.error("material '" + shown(mat.name) + (textured ? "' is textured" : "' has an alpha texture") +
              " but this shape has no texture coordinates" + why);
    }
  }
}

}  // namespace rendeq::detail

namespace rendeq::detail {

namespace {

// The parameter of BRDF `type` that the MTL value of texture key `key` (map_Kd: Kd, map_Ks: Ks, map_Ns:
// Ns) maps to, found by the BRDF's own MTL mapping (from_mtl) with a marker value; false if none does
// (or not as the value itself).
bool mtl_parameter(const std::string& type, const std::string& key, std::string& param) {
  MtlValues v;
  std::vector<double> marker;
  if (key == "map_Kd") v.Kd = Color(0.25f, 0.5f, 0.75f), marker = {0.25, 0.5, 0.75};
  else if (key == "map_Ks") v.Ks = Color(0.25f, 0.5f, 0.75f), marker = {0.25, 0.5, 0.75};
  else v.Ns = 37.f, marker = {37.0};
  const std::optional<Params> p = bsdf_params_from_mtl(type, v);
  if (!p) return false;
  for (const auto& [k, x] : p->values())
    if (x == marker) return param = k, true;
  return false;
}

// The options of an MTL texture line before its file name: -s u v [w] (scale), -clamp on|off; others
// are named in a warning. Returns the index of the file name.
std::size_t mtl_options(const MtlTextureLine& l, Texture& t, const std::function<void(const std::string&)>& err,
                        std::vector<std::string>& ignored) {
  std::size_t i = 0;
  auto number = [&](std::size_t k, double& out) {
    return k + 1 < l.args.size() && parse_real(l.args[k], out);
  };
  while (i + 1 < l.args.size() && l.args[i].size() > 1 && l.args[i][0] == '-') {
    const std::string opt = l.args[i++];
    if (opt == "-clamp") {
      if (i + 1 >= l.args.size() || (l.args[i] != "on" && l.args[i] != "off")) err("-clamp takes on or off");
      t.wrap = l.args[i++] == "on" ? TextureWrap::kClamp : TextureWrap::kRepeat;
      continue;
    }
    std::vector<double> nums;
    for (double x; number(i, x); ++i) nums.push_back(x);
    if (opt == "-s") {
      if (nums.size() < 1 || nums.size() > 3) err("-s takes one to three numbers");
      t.scale = Vec2(float(nums[0]), float(nums.size() > 1 ? nums[1] : nums[0]));
    } else {
      ignored.push_back(opt);
    }
  }
  if (i + 1 != l.args.size()) err("takes options and then one image file name (a name with spaces is not supported)");
  return i;
}

}  // namespace

Material Loader::mtl_material(const std::string& type, const Params& p, const MtlValues& v, const std::string& obj,
                              const std::string& name, const std::vector<MtlTextureLine>& lines) {
  std::vector<TextureUse> uses;
  std::shared_ptr<AlphaMask> alpha;
  for (const MtlTextureLine& l : lines) {
    if (l.material != name) continue;
    const std::string where = l.file + ":" + std::to_string(l.line);
    auto err = [&](const std::string& what) { fail_plain(where, "'" + l.key + "' " + what); };
    std::string param;
    if (l.key == "map_d") {  // the alpha mask (docs/textures.md, "Alpha masks"); the constant d stays ignored
      Texture t;
      std::vector<std::string> ignored;
      fs::path img(l.args[mtl_options(l, t, err, ignored)]);
      for (const auto& o : ignored)
        scene.warnings.push_back(printable(where + ": 'map_d' option '" + o + "' is ignored (rendeq reads -s and -clamp)"));
      if (!img.is_absolute()) img = fs::path(l.file).parent_path() / img;
      if (std::string pr = roots.problem(img); !pr.empty()) err("image '" + img.string() + "' " + pr);
      t.image = alpha_image(img, err);
      t.source = img.string();
      alpha = std::make_shared<AlphaMask>();
      alpha->tex = t;
      continue;
    }
    if (!mtl_parameter(type, l.key, param)) {
      scene.warnings.push_back(printable(where + ": '" + l.key + "' is ignored: material '" + name + "' is a " + type +
                                         ", which takes no parameter from " + l.key.substr(4)));
      continue;
    }
    Texture t;
    std::vector<std::string> ignored;
    const std::size_t fi = mtl_options(l, t, err, ignored);
    for (const auto& o : ignored)
      scene.warnings.push_back(printable(where + ": '" + l.key + "' option '" + o + "' is ignored (rendeq reads -s and -clamp)"));
    fs::path img(l.args[fi]);
    if (!img.is_absolute()) img = fs::path(l.file).parent_path() / img;
    if (std::string pr = roots.problem(img); !pr.empty()) err("image '" + img.string() + "' " + pr);
    // MTL: the map's value is multiplied by the constant [Wavefront MTL specification, map_Kd]; a
    // black (absent) constant is taken as 1. map_Ns holds data, not colour: read linear.
    const Color c = l.key == "map_Kd" ? v.Kd : l.key == "map_Ks" ? v.Ks : Color(v.Ns);
    t.factor = is_black(c) ? Color(1.f) : c;
    t.image = texture_image(img, l.key != "map_Ns", [&](const std::string& what) { err(what); });
    t.source = img.string();
    uses.push_back({param, t});
  }
  Material m = uses.empty() ? Material{"", make_bsdf(type, p), nullptr, nullptr}
                            : textured_material(type, p, uses, obj + ": material '" + shown(name) + "'");
  m.alpha = std::move(alpha);
  return m;
}

}  // namespace rendeq::detail
