// The body of a PLY file against its header (docs/meshes.md, "PLY, STL and glTF"): Assimp 5.2 reads
// past the end of a truncated binary PLY (garbage indices) and repeats the last face of a truncated
// ASCII one, so rendeq walks the body first [PLY format, Turk 1994: one line per element item in
// ASCII, the properties' bytes in order in binary, a list as its count then its items].
#include "mesh_assimp.hpp"
#include <cctype>
#include <cstring>
#include <fstream>
#include <sstream>
#include "fail.hpp"

namespace rendeq::detail {

namespace {

int type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct Property {
  int size = 0;        // a scalar's bytes, or a list's item bytes
  int count_size = 0;  // a list's count bytes (0: a scalar)
};
struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
};

// The unsigned count of a list in `n` bytes at p, in the file's byte order.
std::uint64_t read_count(const unsigned char* p, int n, bool big) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t(p[big ? n - 1 - i : i]) << (8 * i);
  return v;
}

std::string item(const Element& e, std::uint64_t i) {
  return "element '" + shown(e.name) + "' item " + std::to_string(i + 1) + " of " + std::to_string(e.count);
}

void check_binary(const std::string& file, const std::string& body, const std::vector<Element>& els, bool big) {
  const auto* p = reinterpret_cast<const unsigned char*>(body.data());
  std::size_t at = 0;
  const std::size_t n = body.size();
  for (const Element& e : els)
    for (std::uint64_t i = 0; i < e.count; ++i)
      for (const Property& pr : e.props) {
        std::uint64_t bytes = std::uint64_t(pr.size);
        if (pr.count_size) {
          if (at + std::size_t(pr.count_size) > n) fail_plain(file, "truncated: " + item(e, i) + " is cut off");
          bytes = read_count(p + at, pr.count_size, big) * std::uint64_t(pr.size);
          at += std::size_t(pr.count_size);
        }
        if (bytes > n - at) fail_plain(file, "truncated: " + item(e, i) + " is cut off");
        at += std::size_t(bytes);
      }
}

void check_ascii(const std::string& file, std::istream& in, int line_no, const std::vector<Element>& els) {
  std::string line;
  for (const Element& e : els)
    for (std::uint64_t i = 0; i < e.count; ++i) {
      do {
        if (!std::getline(in, line)) fail_plain(file, "truncated: " + item(e, i) + " is missing");
        ++line_no;
      } while (line.find_first_not_of(" \t\r") == std::string::npos);
      std::istringstream ls(line);
      std::vector<std::string> tok;
      for (std::string t; ls >> t;) tok.push_back(t);
      std::size_t want = 0;
      const std::string at = file + ":" + std::to_string(line_no);
      for (const Property& pr : e.props) {
        if (!pr.count_size || want >= tok.size()) {
          ++want;
          continue;
        }
        const std::size_t n = std::strtoull(tok[want].c_str(), nullptr, 10);
        for (std::size_t k = want + 1; e.name == "face" && k <= want + n && k < tok.size(); ++k)
          if (tok[k][0] == '-') fail_plain(at, item(e, i) + ": vertex index " + shown(tok[k]) + " is negative");
        want += 1 + n;
      }
      if (tok.size() != want)  // Assimp ignores extra numbers: a line with them is not what was meant
        fail_plain(at, item(e, i) + " needs " + std::to_string(want) + " numbers, the line has " + std::to_string(tok.size()));
    }
}

}  // namespace

void check_ply_body(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line, format;
  std::vector<Element> els;
  int line_no = 0;
  bool ended = false;
  while (std::getline(in, line) && line_no < 100000) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string w;
    ls >> w;
    // Assimp 5.2 hangs on some malformed headers ("element vertex x"): they are refused here.
    const std::string at = file + ":" + std::to_string(line_no);
    // ... and reads past the end of the file when "end_header" follows a '\r' (fuzz/regressions/mesh/).
    if (!line.empty() && std::isspace((unsigned char)line[0]))
      fail_plain(at, "a PLY header line starts with white space");
    if (w == "end_header") {
      ended = true;
      break;
    }
    if (w == "format") {
      ls >> format;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        fail_plain(at, "unknown PLY format '" + shown(format) + "' (ascii, binary_little_endian, binary_big_endian)");
    } else if (w == "element") {
      Element e;
      std::string rest;
      if (!(ls >> e.name >> e.count) || (ls >> rest, !rest.empty()))
        fail_plain(at, "'element' needs a name and a count (and nothing after them)");
      // Assimp 5.2 misreads a header that declares an element twice (a bad free: fuzz/regressions/mesh/).
      for (const Element& o : els)
        if (o.name == e.name) fail_plain(at, "element '" + shown(e.name) + "' is declared twice");
      els.push_back(e);
    } else if (w == "property") {
      std::string t, ct, it;
      ls >> t;
      Property pr;
      if (t == "list") ls >> ct >> it, pr.count_size = type_size(ct), pr.size = type_size(it);
      else pr.size = type_size(t);
      if (els.empty()) fail_plain(at, "'property' before any 'element'");
      if (pr.size == 0 || (t == "list" && pr.count_size == 0)) fail_plain(at, "unknown property type");
      els.back().props.push_back(pr);
    } else if (line_no == 1 && w != "ply") {
      fail_plain(at, "not a PLY file (it must start with 'ply')");
    } else if (w != "ply" && w != "comment" && w != "obj_info" && !w.empty()) {
      fail_plain(at, "unknown header line '" + shown(w) + "'");
    }
  }
  if (!ended) fail_plain(file, "the PLY header has no 'end_header'");
  if (format.empty()) fail_plain(file, "the PLY header has no 'format'");
  if (format == "ascii") return check_ascii(file, in, line_no, els);
  std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  check_binary(file, body, els, format == "binary_big_endian");
}

}  // namespace rendeq::detail
