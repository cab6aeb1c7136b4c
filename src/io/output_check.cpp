// Output checks before a long run (docs/rendering.md, "Outputs are never lost"): an output never names an
// input or another output, is a regular file if it exists, and can be created.
#include <sys/stat.h>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include "rendeq/io/output.hpp"

namespace rendeq {

namespace fs = std::filesystem;

namespace {

bool is_file_name(const fs::path& name) { return !name.empty() && name != "." && name != ".."; }

const char* file_type(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "a special file";
}

// A file as compared: its resolved path and, if it exists, its (device, inode).
struct Resolved {
  std::string given, resolved;
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
};

Resolved resolve_input(const std::string& path) {
  Resolved r{path, path};
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::path(path), ec);  // follows every symlink that exists
  if (!ec) r.resolved = p.string();
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) r.exists = true, r.dev = st.st_dev, r.ino = st.st_ino;
  return r;
}

Resolved resolve_output_file(const std::string& path) {
  Resolved r{path, resolve_output(path)};
  struct stat st;
  if (::lstat(r.resolved.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode))
      throw IoError(path + ": is " + file_type(st.st_mode) + ", not a regular file (rendeq writes regular files only)");
    r.exists = true, r.dev = st.st_dev, r.ino = st.st_ino;
  }
  return r;
}

// "" if a and b are different files, else why they are the same.
std::string same_file(const Resolved& a, const Resolved& b) {
  if (a.exists && b.exists && a.dev == b.dev && a.ino == b.ino)
    return a.resolved == b.resolved ? (a.given == b.given ? "" : " (both are " + a.resolved + ")")
                                    : " (the same file: " + a.resolved + " and " + b.resolved + " are hard links)";
  if (a.resolved == b.resolved) return a.given == b.given ? "" : " (both are " + a.resolved + ")";
  return "-";  // different
}

// What an input is, for the message ("the input scene file s.json").
std::string input_kind(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".json") return "scene file ";
  if (ext == ".obj") return "mesh ";
  if (ext == ".mtl") return "material library ";
  if (ext == ".exr") return "image ";
  return "file ";
}

}  // namespace

std::string resolve_output(const std::string& path) {
  if (path.empty()) throw IoError("an output path is empty");
  fs::path p(path);
  for (int hop = 0; hop < 40; ++hop) {  // 40: Linux's limit on symlinks in one lookup (path_resolution(7))
    const fs::path name = p.filename();
    if (!is_file_name(name))
      throw IoError(path + (hop ? ": is a symlink to " + p.string() + ", which is not a file name" : ": is not a file name"));
    const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
    std::error_code ec;
    const fs::path dir = fs::canonical(parent, ec);
    if (ec) throw IoError(path + ": cannot write here (directory " + parent.string() + ": " + ec.message() + ")");
    if (!fs::is_directory(dir, ec)) throw IoError(path + ": cannot write here (" + parent.string() + " is not a directory)");
    const fs::path full = dir / name;
    struct stat st;
    if (::lstat(full.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return full.string();
    const fs::path target = fs::read_symlink(full, ec);
    if (ec) throw IoError(path + ": cannot read the symlink " + full.string() + " (" + ec.message() + ")");
    p = target.is_absolute() ? target : dir / target;
  }
  throw IoError(path + ": too many levels of symbolic links");
}

void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
  std::vector<Resolved> ins, outs;
  for (const auto& i : inputs)
    if (!i.empty()) ins.push_back(resolve_input(i));
  for (const auto& o : outputs) {
    if (o.empty()) continue;
    Resolved r = resolve_output_file(o);
    for (const Resolved& in : ins) {
      std::string why = same_file(r, in);
      if (why != "-") throw IoError(o + ": this output would overwrite the input " + input_kind(in.given) + in.given + why);
    }
    for (const Resolved& other : outs) {
      std::string why = same_file(r, other);
      if (why != "-") throw IoError(o + ": this output names the same file as the output " + other.given + why);
    }
    outs.push_back(std::move(r));
  }
  for (const Resolved& o : outs) check_writable(o.given);
}

void check_image_name(const std::string& path, const std::string& option, const std::string& ext) {
  if (path.empty()) return;
  auto extension = [](const std::string& p) {
    std::string e = fs::path(p).extension().string();
    for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e;
  };
  // The name given and, for a symlink, the file it writes (resolve_output).
  const std::string target = resolve_output(path);
  const bool link = fs::path(target).filename() != fs::path(path).filename();
  const std::string got = extension(path), got_target = extension(target);
  if (got == ext && got_target == ext) return;
  const bool exr = ext == ".exr";
  const std::string what = exr ? "an OpenEXR image (linear HDR)" : "a PNG image (8-bit sRGB)";
  const std::string bad = got != ext ? got : got_target;
  std::string msg = path + ": " + (got == ext && link ? "is a symlink to " + target + "; " : "") + option + " writes " +
                    what + ", " + (bad.empty() ? "but the name has no extension" : "but the name ends in " + bad);
  if (got != ext) msg += ": name it " + fs::path(path).replace_extension(ext).string();
  if (exr && got == ".png" && option == "-o") msg += " (and add --png " + path + " for a tonemapped preview)";
  throw IoError(msg);
}

// UTF-8 validation by the byte-sequence table of RFC 3629, sec. 4 (no overlong forms, no surrogates
// D800-DFFF, nothing above U+10FFFF).
std::string utf8_or_escaped(const std::string& s) {
  auto seq_len = [&](std::size_t i) -> std::size_t {
    auto b = [&](std::size_t k) { return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : 0u; };
    auto tail = [](unsigned c) { return c >= 0x80 && c <= 0xBF; };
    const unsigned c0 = b(0);
    if (c0 < 0x80) return 1;
    if (c0 >= 0xC2 && c0 <= 0xDF) return tail(b(1)) ? 2 : 0;
    if (c0 >= 0xE0 && c0 <= 0xEF) {
      const unsigned lo = c0 == 0xE0 ? 0xA0 : 0x80, hi = c0 == 0xED ? 0x9F : 0xBF;
      return b(1) >= lo && b(1) <= hi && tail(b(2)) ? 3 : 0;
    }
    if (c0 >= 0xF0 && c0 <= 0xF4) {
      const unsigned lo = c0 == 0xF0 ? 0x90 : 0x80, hi = c0 == 0xF4 ? 0x8F : 0xBF;
      return b(1) >= lo && b(1) <= hi && tail(b(2)) && tail(b(3)) ? 4 : 0;
    }
    return 0;
  };
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = seq_len(i);
    if (n == 0) {
      static const char* hex = "0123456789ABCDEF";
      const unsigned c = static_cast<unsigned char>(s[i++]);
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out.append(s, i, n);
      i += n;
    }
  }
  return out;
}

}  // namespace rendeq
