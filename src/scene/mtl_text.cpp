// MTL text checks (src/scene/mtl_text.hpp).
#include "mtl_text.hpp"
#include <algorithm>
#include <functional>
#include <set>
#include <sstream>
#include "fail.hpp"
#include "rendeq/input/input.hpp"
#include "rendeq/scene/loader.hpp"
#include "text_lines.hpp"

namespace rendeq::detail {

namespace {

// The MTL keys rendeq reads (docs/scene-format.md, "OBJ and MTL"), those that mean nothing lost at their
// default value, and those it does not read: a line of the last two kinds that changes the material warns
// (once per key and file, with the first line and the count of the others).
const std::set<std::string> kMtlColours{"Ka", "Kd", "Ks", "Ke", "Kt", "Tf"};
const std::set<std::string> kMtlScalars{"Ns", "Ni", "d", "Tr", "illum", "Pr", "Pm", "Ps", "Pc", "Pcr", "aniso",
                                        "anisor", "sharpness"};
const std::set<std::string> kMtlTextures{"map_Ka", "map_Kd", "map_Ks", "map_Ke", "map_Ns", "map_d", "map_bump",
                                         "map_Bump", "bump", "disp", "map_disp", "decal", "refl", "norm",
                                         "map_Pr", "map_Pm", "map_Ps", "map_Pc", "map_Pcr", "map_aniso"};

// Why an MTL line is not rendered as written ("" if it is), from its key and numbers.
std::string mtl_ignored(const std::string& k, const std::vector<double>& v) {
  auto nonzero = [&] { return std::any_of(v.begin(), v.end(), [](double x) { return x != 0.0; }); };
  if (kMtlTextures.count(k)) {
    const bool constant = k.size() == 6 && k.rfind("map_K", 0) == 0;
    return "'" + k + "' is ignored: rendeq reads map_Kd, map_Ks, map_Ns and map_d only" +
           (constant ? " (the constant " + k.substr(4) + " is used)" : "");
  }
  if (k == "Ka" && nonzero())
    return "'Ka' is ignored: a path tracer has no ambient term (the local models take theirs from the scene's "
           "\"local\": {\"ambient\"})";
  // d, Tr, Tf, Kt and illum 4, 6, 7 depend on whether the material is glass (MtlMaterial::warn).
  // Pr and Pm: a metal (Pm > 0) is a ggx conductor (mesh_shape.cpp, which warns of a Pr it ignores).
  if (k == "Pm" && v[0] > 0.0 && v[0] < 1.0)
    return "'Pm " + (std::ostringstream() << v[0]).str() + "' is taken as 1: rendeq has no blend of metal and " +
           "dielectric (the material is a ggx metal)";
  if ((k == "Ps" || k == "Pc" || k == "Pcr" || k == "aniso" || k == "anisor") && nonzero())
    return "'" + k + "' is ignored: only Pr and Pm of the PBR extension of MTL are rendered";
  if (k == "illum") {
    const int n = int(v[0]);
    static const char* what[11] = {"", "", "", "", "transparency", "Fresnel reflection", "refraction",
                                   "refraction and Fresnel reflection", "reflection without ray tracing",
                                   "transparency without ray tracing", "shadows on invisible surfaces"};
    if (n == 5) return "illum 5 (Fresnel reflection) is rendered as a mirror of reflectance Ks (no Fresnel term)";
    if (n == 4 || n == 6 || n == 7)
      return "illum " + std::to_string(n) + " (" + what[n] + ") is ignored: the material is not glass (Pm > 0 makes it a ggx metal)";
    if (n >= 8 && n <= 10)
      return "illum " + std::to_string(n) + " (" + what[n] + ") is rendered as illum 2 (opaque, Kd and Ks)";
    if (n > 10) return "illum " + std::to_string(n) + " is not an MTL illumination model (0 to 10): rendered as illum 2";
  }
  return "";
}

// One warning per (file, reason): the first line, and how many more lines have it.
struct MtlWarnings {
  std::vector<std::pair<std::string, std::pair<int, int>>> seen;  // reason -> (first line, count)
  void add(int line, const std::string& why) {
    for (auto& [w, lc] : seen)
      if (w == why) return void(++lc.second);
    seen.push_back({why, {line, 1}});
  }
  void flush(const std::string& file, std::vector<std::string>& out) const {
    for (const auto& [w, lc] : seen)
      out.push_back(printable(file + ":" + std::to_string(lc.first) + ": " + w +
                              (lc.second == 2 ? " (and on 1 more line)"
                               : lc.second > 2 ? " (and on " + std::to_string(lc.second - 1) + " more lines)" : "")));
  }
};

// What one material's lines say about glass (docs/scene-format.md, "OBJ and MTL"): it is glass when its
// BRDF transmits (bsdf_transmits), the BRDF its rendeq_brdf names or else the one its values choose
// (mtl_bsdf_name, as mesh_shape.cpp's mtl_brdf; d wins over Tr, as in tinyobjloader). Lines whose
// meaning depends on that warn at the end of the material.
struct MtlMaterial {
  int newmtl_line = 0;
  std::pair<int, double> d{0, 1.0}, tr{0, 0.0}, ni{0, 1.0};
  std::pair<int, std::vector<double>> tf, kt, kd, ks;
  std::pair<int, int> illum{0, 0};
  std::string illum_why, brdf;
  bool metal = false;
  // d, else 1 - Tr (tinyobjloader's dissolve), 1 without either.
  double opacity() const { return d.first ? d.second : tr.first ? 1.0 - tr.second : 1.0; }
  bool transparent() const { return opacity() < 1.0; }
  bool glass() const {
    if (!brdf.empty()) return bsdf_transmits(brdf);
    MtlValues v;
    v.Pm = metal ? 1.f : 0.f, v.d = opacity(), v.illum = illum.second;
    return bsdf_transmits(mtl_bsdf_name(v));
  }
  static std::string num(double x) { return (std::ostringstream() << x).str(); }
  template <class W> void warn(W& w) const {
    const bool g = glass();
    const auto& t = d.first ? d : tr;
    const std::string key = d.first ? "d" : "Tr";
    auto colour = [](const std::vector<double>& v, double x) { return std::all_of(v.begin(), v.end(), [&](double y) { return y == x; }); };
    if (t.first && transparent() && !g)
      w.add(t.first, "'" + key + " " + num(t.second) + "' is ignored: no transparency (the material is rendered opaque: " +
                         (brdf.empty() ? "Pm > 0 makes it a ggx metal)" : "its rendeq_brdf is " + brdf + ")"));
    if (t.first && g && opacity() > 0.0 && opacity() < 1.0)
      w.add(t.first, "'" + key + " " + num(t.second) + "' makes the material glass (a dielectric): its partial opacity is not "
                     "rendered (the glass reflects and transmits as its Fresnel term says)");
    for (const auto* c : {&tf, &kt}) {
      const std::string k = c == &tf ? "Tf" : "Kt";
      if (!c->first) continue;
      if (!g && !colour(c->second, 0.0)) w.add(c->first, "'" + k + "' is ignored: no transmission (the material is rendered opaque)");
      if (g && !colour(c->second, 1.0))
        w.add(c->first, "'" + k + "' is ignored: the dielectric has no transmittance tint (clear glass, as " + k + " 1 1 1)");
    }
    if (g)
      for (const auto* c : {&kd, &ks})
        if (c->first && !colour(c->second, 0.0))
          w.add(c->first, std::string("'") + (c == &kd ? "Kd" : "Ks") + "' is ignored: a dielectric has no colour (clear glass)");
    if (g && ni.second == 1.0)
      w.add(ni.first ? ni.first : newmtl_line, std::string("glass of ior 1 (") + (ni.first ? "'Ni 1'" : "no 'Ni': the MTL default 1") +
                                                   ") is index-matched: it refracts nothing and reflects nothing, it is invisible");
    if (!illum_why.empty() && brdf.empty() && !(g && illum.second >= 4 && illum.second <= 7)) w.add(illum.first, illum_why);
  }
};

void check_mtl_brdf(const std::function<void(const std::string&)>& err, const Tokens& t) {
  const std::vector<std::string> types = mtl_bsdf_names();
  std::string list;
  for (const auto& n : types) list += (list.empty() ? "" : ", ") + n;
  if (t.size() != 2) err("'rendeq_brdf' takes one name: one of " + list);
  if (std::find(types.begin(), types.end(), t[1]) == types.end()) {
    const std::string hint = suggest_name(t[1], types);
    err("'rendeq_brdf' must be one of " + list + ", got '" + shown(t[1]) + "'" +
        (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
  }
}

}  // namespace

void check_mtl_text(const std::string& file, const std::string& text, std::vector<std::string>& warnings,
                    std::vector<MtlTextureLine>* textures) {
  std::string material;
  MtlWarnings warn;
  // An illum that is not rendered as written warns unless the material's rendeq_brdf overrides it;
  // the lines about transparency warn by whether the material is glass.
  MtlMaterial cur;
  auto end_material = [&](int line) {
    cur.warn(warn);
    cur = MtlMaterial{};
    cur.newmtl_line = line;
  };
  for_each_line(text, [&](int ln, const Tokens& t) {
    auto err = [&](const std::string& what) { fail_plain(file + ":" + std::to_string(ln), what); };
    if (t.empty()) return;
    const std::string k(t[0]);
    if (k == "newmtl") {
      if (t.size() < 2) err("newmtl without a name");
      material = std::string(t[1]);
      return end_material(ln);
    }
    if (k == "rendeq_brdf") {
      check_mtl_brdf(err, t);
      cur.brdf = std::string(t[1]);
      return;
    }
    if (textures && (k == "map_Kd" || k == "map_Ks" || k == "map_Ns" || k == "map_d")) {
      if (t.size() < 2) err("'" + k + "' without an image file name");
      MtlTextureLine tl{file, ln, material, k, {}};
      for (std::size_t i = 1; i < t.size(); ++i) tl.args.emplace_back(t[i]);
      return textures->push_back(std::move(tl));
    }
    if (kMtlTextures.count(k)) return warn.add(ln, mtl_ignored(k, {}));
    const bool col = kMtlColours.count(k) != 0, sca = kMtlScalars.count(k) != 0;
    if (!col && !sca) {
      std::vector<std::string> known{"newmtl", "rendeq_brdf"};
      for (const auto* set : {&kMtlColours, &kMtlScalars, &kMtlTextures}) known.insert(known.end(), set->begin(), set->end());
      const std::string hint = suggest_name(k, known);
      return warn.add(ln, "unknown MTL key '" + shown(k) + "' is ignored" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
    if (t.size() != 2 && !(col && t.size() == 4)) err("'" + k + "' takes " + (col ? "one or three numbers" : "one number"));
    std::vector<double> values;
    for (std::size_t i = 1; i < t.size(); ++i) {
      double v;
      if (!parse_real(t[i], v)) err("'" + k + "' value '" + shown(t[i]) + "' is not a finite number");
      if (v < 0.0) err("'" + k + "' value " + std::string(t[i]) + " is negative");
      if (k == "illum" && v != std::floor(v)) err("'illum' must be an integer, got " + std::string(t[i]));
      if (k == "Ke" && v > kMaxEmission)
        err("'Ke' value " + std::string(t[i]) + " is above the limit of 1e30 for emitted radiance (every sample would overflow)");
      values.push_back(v);
    }
    if (k == "d") cur.d = {ln, values[0]};
    if (k == "Tr") cur.tr = {ln, values[0]};
    if (k == "Ni") cur.ni = {ln, values[0]};
    if (k == "Pm") cur.metal = values[0] > 0.0;
    if (k == "Tf") cur.tf = {ln, values};
    if (k == "Kt") cur.kt = {ln, values};
    if (k == "Kd") cur.kd = {ln, values};
    if (k == "Ks") cur.ks = {ln, values};
    if (k == "illum") cur.illum = {ln, int(values[0])};
    const std::string why = mtl_ignored(k, values);
    if (why.empty()) return;
    if (k == "illum") cur.illum_why = why;
    else warn.add(ln, why);
  }, file);
  end_material(0);
  warn.flush(file, warnings);
}

}  // namespace rendeq::detail
