// MTL text checks (src/scene/mtl_text.hpp).
#include "mtl_text.hpp"
#include <algorithm>
#include <functional>
#include <set>
#include <sstream>
#include "fail.hpp"
#include "rendeq/scene/input.hpp"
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
  if ((k == "d" && v[0] < 1.0) || (k == "Tr" && v[0] > 0.0))
    return "'" + k + " " + (std::ostringstream() << v[0]).str() +
           "' is ignored: no transparency (the material is rendered opaque)";
  if ((k == "Tf" || k == "Kt") && nonzero()) return "'" + k + "' is ignored: no transmission (the material is rendered opaque)";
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
    if (n == 5 || n == 7)
      return "illum " + std::to_string(n) + " (" + what[n] + ") is rendered as a mirror of reflectance Ks (" +
             (n == 5 ? "no Fresnel term)" : "no refraction, no Fresnel term)");
    if (n == 4 || n == 6 || (n >= 8 && n <= 10))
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
  // An illum that is not rendered as written warns unless the material's rendeq_brdf overrides it.
  std::pair<int, std::string> illum;
  bool brdf = false;
  auto end_material = [&] {
    if (!illum.second.empty() && !brdf) warn.add(illum.first, illum.second);
    illum = {}, brdf = false;
  };
  for_each_line(text, [&](int ln, const Tokens& t) {
    auto err = [&](const std::string& what) { fail_plain(file + ":" + std::to_string(ln), what); };
    if (t.empty()) return;
    const std::string k(t[0]);
    if (k == "newmtl") {
      if (t.size() < 2) err("newmtl without a name");
      material = std::string(t[1]);
      return end_material();
    }
    if (k == "rendeq_brdf") {
      check_mtl_brdf(err, t);
      brdf = true;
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
    const std::string why = mtl_ignored(k, values);
    if (why.empty()) return;
    if (k == "illum") illum = {ln, why};
    else warn.add(ln, why);
  });
  end_material();
  warn.flush(file, warnings);
}

}  // namespace rendeq::detail
