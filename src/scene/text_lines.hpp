#pragma once
// The lines of an OBJ or MTL text (internal to src/scene/). What tinyobjloader lets through is
// checked on the text first: it reads "nan" (and any other non-number) as 0, skips faces with
// out-of-range indices with only a warning, and warns about a missing MTL file. Errors read
// "FILE:LINE: problem".
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <istream>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

namespace rendeq::detail {

// An istream over a string without copying it (an OBJ may be hundreds of MB).
struct TextBuf : std::streambuf {
  explicit TextBuf(const std::string& s) {
    char* p = const_cast<char*>(s.data());  // read only: the get area is never written
    setg(p, p, p + s.size());
  }
};

inline std::vector<std::string> split_ws(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream is(line);
  for (std::string t; is >> t;) out.push_back(t);
  return out;
}

// A finite number that fits single precision, the whole token consumed (strtod would take "1x").
inline bool parse_real(const std::string& tok, double& v) {
  if (tok.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(tok.c_str(), &end);
  return end == tok.c_str() + tok.size() && errno != ERANGE && std::isfinite(v) && std::fabs(v) <= 3.0e38;
}

inline bool parse_int(const std::string& tok, long& v) {
  if (tok.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtol(tok.c_str(), &end, 10);
  return end == tok.c_str() + tok.size() && errno != ERANGE && v > -(1L << 30) && v < (1L << 30);
}

// Logical lines (a trailing backslash continues a line, as tinyobjloader reads them) with their
// 1-based number.
template <class F> void for_each_line(const std::string& text, F&& f) {
  TextBuf buf(text);
  std::istream in(&buf);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    int first = n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    while (!line.empty() && line.back() == '\\') {
      line.pop_back();
      std::string more;
      if (!std::getline(in, more)) break;
      ++n;
      if (!more.empty() && more.back() == '\r') more.pop_back();
      line += more;
    }
    auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    f(first, split_ws(line));
  }
}

}  // namespace rendeq::detail
