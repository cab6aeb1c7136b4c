// The OBJ file streamed once: each piece checked (obj_check.cpp), then read by tinyobjloader, with the
// MTL texts (src/scene/obj_text.hpp; the MTL checks are mtl_text.cpp).
#define TINYOBJLOADER_USE_MAPBOX_EARCUT_DISABLED
#include "obj_text.hpp"
#include <algorithm>
#include <cmath>
#include <exception>
#include <future>
#include <map>
#include <mutex>
#include <sstream>
#include "fail.hpp"
#include "mtl_text.hpp"
#include "obj_check.hpp"
#include "rendeq/input/input.hpp"
#include "rendeq/scene/loader.hpp"
#include "text_lines.hpp"

namespace rendeq::detail {

namespace fs = std::filesystem;

namespace {

// tinyobjloader asks for each `mtllib` name; it gets the text read (and checked) before, or, for a
// name the check did not see (tinyobjloader splits `mtllib` differently), the file read and checked
// now. tinyobjloader never opens a file itself. Thread-safe (the check runs on a worker).
class MtlTexts : public tinyobj::MaterialReader {
 public:
  MtlTexts(const fs::path& obj, const InputRoots& roots, std::vector<std::string>& inputs,
           std::vector<std::string>& warnings, std::vector<MtlTextureLine>& textures)
      : obj_(obj), roots_(roots), inputs_(inputs), warnings_(warnings), textures_(textures) {}
  // The MTLs the checked lines name (from the check's worker): the first error is kept, not thrown,
  // since the OBJ's own errors come first.
  void add_named(const fs::path& p) { add_or_keep(p, named_error); }
  bool has_named_error() {
    std::lock_guard<std::mutex> lock(mutex_);
    return bool(named_error);
  }
  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* map, std::string* warn, std::string* err) override {
    const std::string* text = add_or_keep(obj_.parent_path() / name, late_error);
    if (!text) return false;
    TextBuf buf(*text);  // a std::map's element stays where it is while others are added
    std::istream in(&buf);
    tinyobj::LoadMtl(map, materials, &in, warn, err);
    return true;
  }
  std::exception_ptr named_error;  // an MTL the OBJ names (mtllib, as the check splits it)
  std::exception_ptr late_error;   // an MTL only tinyobjloader's split of mtllib names

 private:
  // Reads, checks and keeps the MTL at `p` (once); the first error in `slot` instead of thrown.
  const std::string* add_or_keep(const fs::path& p, std::exception_ptr& slot) {
    std::lock_guard<std::mutex> lock(mutex_);  // the check's worker and tinyobjloader both ask
    try {
      return &add(p);
    } catch (const SceneError&) {
      if (!slot) slot = std::current_exception();
      return nullptr;
    }
  }
  const std::string& add(const fs::path& p) {
    auto it = texts_.find(p.string());
    if (it != texts_.end()) return it->second;
    if (std::string pr = roots_.problem(p); !pr.empty()) fail(obj_.string(), "mtllib", "material file '" + p.string() + "' " + pr);
    inputs_.push_back(p.string());
    std::string text;
    try {
      text = read_input_file(p.string(), kMaxMtlBytes, "an MTL file");
    } catch (const InputFileError& e) {
      fail(obj_.string(), "mtllib", "material file '" + p.string() + "' " + e.what());
    }
    check_mtl_text(p.string(), text, warnings_, &textures_);
    return texts_.emplace(p.string(), std::move(text)).first->second;
  }

  fs::path obj_;
  const InputRoots& roots_;
  std::vector<std::string>& inputs_;
  std::vector<std::string>& warnings_;
  std::vector<MtlTextureLine>& textures_;
  std::map<std::string, std::string> texts_;
  std::mutex mutex_;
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

// The OBJ file as an istream for tinyobjloader, read in pieces of 1 MiB; each piece goes through the
// line checks before tinyobjloader sees it (the check is never behind the parser), and the MTL files
// the checked lines name are read and checked as they appear. The next piece is read and checked on a
// second thread while tinyobjloader parses the current one. An error stops the stream (tinyobjloader
// then sees the end of the file) and is kept in `error` for parse_obj, which throws it: exceptions do
// not cross the istream, which would swallow them.
class CheckedObj : public std::streambuf {
 public:
  CheckedObj(InputFile& f, ObjChecker check, MtlTexts& mtls)
      : file_(f), check_(std::move(check)), scan_(Line{&check_}), mtls_(mtls), bufs_{std::vector<char>(1 << 20),
                                                                                       std::vector<char>(1 << 20)} {}
  std::exception_ptr error;
  void name(const std::string& file) { scan_.file = file; }  // for the long-line message
  // Reads and checks what tinyobjloader left unread.
  void drain() {
    while (!done_) next();
  }
  const ObjCheck& checked() const { return result_; }

 protected:
  int_type underflow() override {
    if (gptr() == egptr() && !done_) next();
    return gptr() < egptr() ? traits_type::to_int_type(*gptr()) : traits_type::eof();
  }

 private:
  struct Line {
    ObjChecker* c;
    void operator()(int ln, const Tokens& t) const { c->line(ln, t); }
  };
  // On the worker: the next piece into b, checked; 0 at the end of the file (then the final checks).
  std::size_t read_checked(std::vector<char>& b) {
    const std::size_t n = file_.read(b.data(), b.size());
    if (n == 0) {
      scan_.finish();
      add_mtls();
      result_ = check_.finish();
      return 0;
    }
    scan_.feed(std::string_view(b.data(), n));
    add_mtls();
    return n;
  }
  void start(std::vector<char>& b) {
    ahead_ = std::async(std::launch::async, [this, &b] { return read_checked(b); });
  }
  void next() {
    if (!ahead_.valid()) start(bufs_[1 - cur_]);
    std::size_t n = 0;
    try {
      n = ahead_.get();
    } catch (...) {
      error = std::current_exception();
    }
    cur_ = 1 - cur_;
    char* p = bufs_[cur_].data();
    setg(p, p, p + n);
    if (n == 0) done_ = true;
    else start(bufs_[1 - cur_]);  // tinyobjloader is done with that one
  }
  void add_mtls() {
    const auto& names = check_.so_far().mtls;
    for (; added_ < names.size() && !mtls_.has_named_error(); ++added_) mtls_.add_named(names[added_]);
  }

  InputFile& file_;
  ObjChecker check_;
  LineScanner<Line> scan_;
  MtlTexts& mtls_;
  std::vector<char> bufs_[2];
  int cur_ = 0;
  bool done_ = false;
  std::size_t added_ = 0;
  ObjCheck result_;
  std::future<std::size_t> ahead_;  // last: destroyed (waited for) before what the worker uses
};

}  // namespace

ObjData parse_obj(const fs::path& p, const InputRoots& roots, std::vector<std::string>& inputs) {
  const std::string obj = p.string();
  InputFile file(obj, kMaxObjBytes, "an OBJ file");  // InputFileError: the caller names the shape
  inputs.push_back(obj);
  ObjData d;
  MtlTexts mtls(p, roots, inputs, d.mtl_warnings, d.mtl_textures);
  CheckedObj in(file, ObjChecker(obj), mtls);
  in.name(obj);
  // As tinyobj::ObjReader::ParseFromFile with its default config (triangulate, vertex colours), but
  // from the checked stream and the MTL texts read here.
  std::istream is(&in);
  std::string warn, err;
  const bool ok = tinyobj::LoadObj(&d.attrib, &d.shapes, &d.materials, &warn, &err, &is, &mtls, /*triangulate=*/true,
                                   /*default_vcols_fallback=*/true);
  in.drain();  // the checks see the whole file even if tinyobjloader stopped early
  // The errors in the order of the checks: the OBJ's lines, the MTL files it names, the others.
  for (const std::exception_ptr& e : {in.error, mtls.named_error, mtls.late_error})
    if (e) std::rethrow_exception(e);
  if (!ok) fail_plain(obj, "cannot read OBJ: " + err);
  const ObjCheck& checked = in.checked();
  check_usemtl(obj, checked, d.materials);
  d.nan_normals = checked.nan_normals;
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
