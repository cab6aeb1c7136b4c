// OBJ line checks (src/scene/obj_check.hpp).
#include "obj_check.hpp"
#include <cctype>
#include "fail.hpp"

namespace rendeq::detail {

namespace fs = std::filesystem;

void ObjChecker::err(int line, const std::string& what) const { fail_plain(file_ + ":" + std::to_string(line), what); }

void ObjChecker::line(int ln, const Tokens& t) {
  if (t.empty()) return;
  const std::string_view k = t[0];
  if (k == "v") numbers(ln, t, 3, 7, "vertex"), ++nv_;  // x y z [w] or x y z r g b
  else if (k == "vn") numbers(ln, t, 3, 3, "normal", true), ++nvn_;
  else if (k == "vt") numbers(ln, t, 1, 3, "texture coordinate"), ++nvt_;
  else if (k == "f" || k == "l" || k == "p") element(ln, t);
  else if (k == "usemtl") {
    if (t.size() < 2) err(ln, "usemtl without a material name");
    out_.usemtl.push_back({ln, std::string(t[1])});
  } else if (k == "mtllib") {
    for (std::size_t i = 1; i < t.size(); ++i) out_.mtls.push_back(fs::path(file_).parent_path() / t[i]);
  }
}

ObjCheck ObjChecker::finish() {
  for (const Ref& r : forward_) {
    long n = r.kind == 'v' ? nv_ : r.kind == 't' ? nvt_ : nvn_;
    const char* name = r.kind == 'v' ? "vertex" : r.kind == 't' ? "texture coordinate" : "normal";
    if (r.index > n)
      err(r.line, std::string(name) + " index " + std::to_string(r.index) + " out of range (the file has " +
                      std::to_string(n) + ")");
  }
  return std::move(out_);
}

// lo to hi finite numbers after the keyword (with allow_nan, "nan" marks a normal to replace).
void ObjChecker::numbers(int ln, const Tokens& t, std::size_t lo, std::size_t hi, const char* what, bool allow_nan) {
  if (t.size() - 1 < lo || t.size() - 1 > hi)
    err(ln, std::string(what) + " takes " + std::to_string(lo) + (lo == hi ? "" : " to " + std::to_string(hi)) +
                " numbers, found " + std::to_string(t.size() - 1));
  for (std::size_t i = 1; i < t.size(); ++i) {
    double v;
    if (parse_real(t[i], v)) continue;
    std::string low(t[i]);
    for (char& c : low) c = char(std::tolower((unsigned char)c));
    if (allow_nan && (low == "nan" || low == "-nan" || low == "+nan")) {
      out_.nan_normals.insert(nvn_);
      continue;
    }
    err(ln, std::string(what) + " component '" + shown(t[i]) + "' is not a finite number");
  }
}

// A face, line or point: enough vertices, each v, v/vt, v//vn or v/vt/vn.
void ObjChecker::element(int ln, const Tokens& t) {
  const std::string_view k = t[0];
  std::size_t need = k == "f" ? 3 : k == "l" ? 2 : 1;
  if (t.size() - 1 < need)
    err(ln, "'" + std::string(k) + "' needs at least " + std::to_string(need) + " vertices, found " +
                std::to_string(t.size() - 1));
  for (std::size_t i = 1; i < t.size(); ++i) element_vertex(ln, t[i]);
}

void ObjChecker::element_vertex(int ln, std::string_view tok) {
  std::string_view parts[3];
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
    if (v > counts[q] && v > top_[q]) forward_.push_back({ln, v, kinds[q]}), top_[q] = v;
  }
}

}  // namespace rendeq::detail
