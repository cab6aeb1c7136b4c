// OBJ text checks, then tinyobjloader on the OBJ and MTL texts already read (src/scene/obj_text.hpp;
// the MTL checks are mtl_text.cpp).
#define TINYOBJLOADER_USE_MAPBOX_EARCUT_DISABLED
#include "obj_text.hpp"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include "fail.hpp"
#include "mtl_text.hpp"
#include "rendeq/scene/input.hpp"
#include "rendeq/scene/loader.hpp"
#include "text_lines.hpp"

namespace rendeq::detail {

namespace fs = std::filesystem;

namespace {

struct ObjCheck {
  std::vector<fs::path> mtls;  // the MTL files the OBJ names (mtllib), resolved against its directory
  std::set<long> nan_normals;  // 0-based indices of normals with a "nan" component
  std::vector<std::pair<int, std::string>> usemtl;  // (line, material name) of each usemtl
};

// The checks of an OBJ file's lines, in order: what each statement takes, finite numbers, indices in
// range (negative ones against the counts so far, positive ones against the final counts).
// Positions and texture coordinates must be finite numbers. A normal may have a "nan" component: it
// is treated like a zero normal (the face normal is used), the rule for degenerate normals.
class ObjChecker {
 public:
  explicit ObjChecker(const std::string& file) : file_(file) {}

  void line(int ln, const std::vector<std::string>& t) {
    if (t.empty()) return;
    const std::string& k = t[0];
    if (k == "v") numbers(ln, t, 3, 7, "vertex"), ++nv_;  // x y z [w] or x y z r g b
    else if (k == "vn") numbers(ln, t, 3, 3, "normal", true), ++nvn_;
    else if (k == "vt") numbers(ln, t, 1, 3, "texture coordinate"), ++nvt_;
    else if (k == "f" || k == "l" || k == "p") element(ln, t);
    else if (k == "usemtl") {
      if (t.size() < 2) err(ln, "usemtl without a material name");
      out_.usemtl.push_back({ln, t[1]});
    } else if (k == "mtllib") {
      for (std::size_t i = 1; i < t.size(); ++i) out_.mtls.push_back(fs::path(file_).parent_path() / t[i]);
    }
  }

  // The positive indices against the final counts.
  ObjCheck finish() {
    for (const Ref& r : forward_) {
      long n = r.kind == 'v' ? nv_ : r.kind == 't' ? nvt_ : nvn_;
      const char* name = r.kind == 'v' ? "vertex" : r.kind == 't' ? "texture coordinate" : "normal";
      if (r.index > n)
        err(r.line, std::string(name) + " index " + std::to_string(r.index) + " out of range (the file has " +
                        std::to_string(n) + ")");
    }
    return std::move(out_);
  }

 private:
  struct Ref {
    int line;
    long index;
    char kind;
  };

  [[noreturn]] void err(int line, const std::string& what) const {
    fail_plain(file_ + ":" + std::to_string(line), what);
  }

  // lo to hi finite numbers after the keyword (with allow_nan, "nan" marks a normal to replace).
  void numbers(int ln, const std::vector<std::string>& t, std::size_t lo, std::size_t hi, const char* what,
               bool allow_nan = false) {
    if (t.size() - 1 < lo || t.size() - 1 > hi)
      err(ln, std::string(what) + " takes " + std::to_string(lo) + (lo == hi ? "" : " to " + std::to_string(hi)) +
                  " numbers, found " + std::to_string(t.size() - 1));
    for (std::size_t i = 1; i < t.size(); ++i) {
      double v;
      if (parse_real(t[i], v)) continue;
      std::string low = t[i];
      for (char& c : low) c = char(std::tolower((unsigned char)c));
      if (allow_nan && (low == "nan" || low == "-nan" || low == "+nan")) {
        out_.nan_normals.insert(nvn_);
        continue;
      }
      err(ln, std::string(what) + " component '" + shown(t[i]) + "' is not a finite number");
    }
  }

  // A face, line or point: enough vertices, each v, v/vt, v//vn or v/vt/vn.
  void element(int ln, const std::vector<std::string>& t) {
    const std::string& k = t[0];
    std::size_t need = k == "f" ? 3 : k == "l" ? 2 : 1;
    if (t.size() - 1 < need)
      err(ln, "'" + k + "' needs at least " + std::to_string(need) + " vertices, found " + std::to_string(t.size() - 1));
    for (std::size_t i = 1; i < t.size(); ++i) element_vertex(ln, t[i]);
  }

  void element_vertex(int ln, const std::string& tok) {
    std::string parts[3];
    int np = 0;
    std::size_t start = 0;
    for (std::size_t c = 0; c <= tok.size() && np < 4; ++c) {
      if (c == tok.size() || tok[c] == '/') {
        if (np < 3) parts[np] = tok.substr(start, c - start);
        ++np;
        start = c + 1;
      }
    }
    if (np > 3) err(ln, "face vertex '" + shown(tok) + "' has more than three indices");
    const char kinds[3] = {'v', 't', 'n'};
    const long counts[3] = {nv_, nvt_, nvn_};
    const char* names[3] = {"vertex", "texture coordinate", "normal"};
    for (int q = 0; q < np; ++q) {
      if (parts[q].empty()) {
        if (q == 0 || (q == 1 && np == 2)) err(ln, "face vertex '" + shown(tok) + "' has an empty index");
        continue;
      }
      long v;
      if (!parse_int(parts[q], v)) err(ln, std::string(names[q]) + " index '" + shown(parts[q]) + "' is not an integer");
      if (v == 0) err(ln, std::string(names[q]) + " index 0 (OBJ indices start at 1)");
      if (v < 0 && -v > counts[q])
        err(ln, std::string(names[q]) + " index " + std::to_string(v) + " out of range (only " +
                    std::to_string(counts[q]) + " defined so far)");
      if (v > 0) forward_.push_back({ln, v, kinds[q]});
    }
  }

  const std::string& file_;
  ObjCheck out_;
  long nv_ = 0, nvt_ = 0, nvn_ = 0;
  std::vector<Ref> forward_;  // positive indices, checked against the final counts
};

ObjCheck check_obj_text(const std::string& file, const std::string& text) {
  ObjChecker check(file);
  for_each_line(text, [&](int ln, const std::vector<std::string>& t) { check.line(ln, t); });
  return check.finish();
}

// tinyobjloader asks for each `mtllib` name; it gets the text read (and checked) before, or, for a
// name the check did not see (tinyobjloader splits `mtllib` differently), the file read and checked
// now. tinyobjloader never opens a file itself.
class MtlTexts : public tinyobj::MaterialReader {
 public:
  MtlTexts(const fs::path& obj, std::vector<std::string>& inputs, std::vector<std::string>& warnings)
      : obj_(obj), inputs_(inputs), warnings_(warnings) {}
  // Reads, checks and keeps the MTL at `p` (once).
  const std::string& add(const fs::path& p) {
    auto it = texts_.find(p.string());
    if (it != texts_.end()) return it->second;
    inputs_.push_back(p.string());
    std::string text;
    try {
      text = read_input_file(p.string(), kMaxMtlBytes, "an MTL file");
    } catch (const InputFileError& e) {
      fail(obj_.string(), "mtllib", "material file '" + p.string() + "' " + e.what());
    }
    check_mtl_text(p.string(), text, warnings_);
    return texts_.emplace(p.string(), std::move(text)).first->second;
  }
  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* map, std::string* warn, std::string* err) override {
    TextBuf buf(add(obj_.parent_path() / name));
    std::istream in(&buf);
    tinyobj::LoadMtl(map, materials, &in, warn, err);
    return true;
  }

 private:
  fs::path obj_;
  std::vector<std::string>& inputs_;
  std::vector<std::string>& warnings_;
  std::map<std::string, std::string> texts_;
};

// Every usemtl names a material of the MTL files: else an error with the OBJ line, the MTL files
// and the closest name (tinyobjloader only warns, and the faces get no material).
void check_usemtl(const std::string& obj, const ObjCheck& checked, const std::vector<tinyobj::material_t>& materials) {
  std::vector<std::string> names;
  for (const auto& m : materials) names.push_back(m.name);
  for (const auto& [line, name] : checked.usemtl) {
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    const std::string where = obj + ":" + std::to_string(line);
    if (checked.mtls.empty()) fail_plain(where, "usemtl '" + shown(name) + "': the OBJ names no material file (mtllib)");
    std::string files;
    for (const auto& f : checked.mtls) files += (files.empty() ? "" : ", ") + f.string();
    std::string list;
    for (std::size_t i = 0; i < names.size() && i < 8; ++i) list += (i ? ", " : "") + shown(names[i]);
    const std::string hint = suggest_name(name, names);
    fail_plain(where, "usemtl '" + shown(name) + "': no such material in " + files +
                          (!hint.empty()         ? " (did you mean '" + hint + "'?)"
                           : names.empty()       ? " (it defines none)"
                           : names.size() <= 8   ? " (the materials: " + list + ")"
                                                 : " (" + std::to_string(names.size()) + " materials, none close)"));
  }
}

}  // namespace

ObjData parse_obj(const fs::path& p, const std::string& text, std::vector<std::string>& inputs) {
  const std::string obj = p.string();
  ObjCheck checked = check_obj_text(obj, text);
  inputs.push_back(obj);
  ObjData d;
  MtlTexts mtls(p, inputs, d.mtl_warnings);
  for (const fs::path& mtl : checked.mtls) mtls.add(mtl);
  d.nan_normals = std::move(checked.nan_normals);
  // As tinyobj::ObjReader::ParseFromFile with its default config (triangulate, vertex colours), but
  // from the text and the MTL texts already read.
  TextBuf buf(text);
  std::istream in(&buf);
  std::string warn, err;
  if (!tinyobj::LoadObj(&d.attrib, &d.shapes, &d.materials, &warn, &err, &in, &mtls, /*triangulate=*/true,
                        /*default_vcols_fallback=*/true))
    fail_plain(obj, "cannot read OBJ: " + err);
  check_usemtl(obj, checked, d.materials);
  // tinyobjloader's warnings about materials mean lost input: refuse them; pass the others on.
  std::istringstream lines(warn);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("not found") != std::string::npos) fail_plain(obj, line);
    if (line.find_first_not_of(" \t.") != std::string::npos) d.warnings.push_back(printable(obj + ": " + line));
  }
  for (float v : d.attrib.vertices)
    if (!std::isfinite(v)) fail_plain(obj, "non-finite vertex coordinate");
  return d;
}

}  // namespace rendeq::detail
