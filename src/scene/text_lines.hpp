#pragma once
// The lines of an OBJ or MTL text (internal to src/scene/). What tinyobjloader lets through is
// checked on the text first: it reads "nan" (and any other non-number) as 0, skips faces with
// out-of-range indices with only a warning, and warns about a missing MTL file. Errors read
// "FILE:LINE: problem". The scanner streams: it takes the text in pieces of any size and hands each
// logical line to its callback as tokens viewing the text (no copy, except of a line cut by a piece's
// end or continued by a backslash).
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <streambuf>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
#include "rendeq/input/input.hpp"
#include "rendeq/scene/loader.hpp"

namespace rendeq::detail {

// An istream over a string without copying it (an OBJ may be hundreds of MB).
struct TextBuf : std::streambuf {
  explicit TextBuf(const std::string& s) {
    char* p = const_cast<char*>(s.data());  // read only: the get area is never written
    setg(p, p, p + s.size());
  }
};

using Tokens = std::vector<std::string_view>;

// A finite number that fits single precision, the whole token consumed, as strtod reads it (strtod
// would take "1x"). from_chars settles the plain decimal case; anything else (a sign '+', hex, inf,
// overflow, subnormals) goes to strtod, so the accepted set is strtod's.
inline bool parse_real(std::string_view tok, double& v) {
  if (tok.empty()) return false;
  auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec == std::errc() && end == tok.data() + tok.size() && (v == 0.0 || std::isnormal(v)) && std::fabs(v) <= 3.0e38)
    return true;  // (strtod's ERANGE for a subnormal result is strtod's to give)
  const std::string s(tok);
  char* e = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &e);
  return e == s.c_str() + s.size() && errno != ERANGE && std::isfinite(v) && std::fabs(v) <= 3.0e38;
}

// An integer in (-2^30, 2^30), the whole token consumed, as strtol reads it.
inline bool parse_int(std::string_view tok, long& v) {
  if (tok.empty()) return false;
  auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec == std::errc() && end == tok.data() + tok.size()) return v > -(1L << 30) && v < (1L << 30);
  const std::string s(tok);
  char* e = nullptr;
  errno = 0;
  v = std::strtol(s.c_str(), &e, 10);
  return e == s.c_str() + s.size() && errno != ERANGE && v > -(1L << 30) && v < (1L << 30);
}

// Logical lines with their 1-based number: lines end at '\n' (a last line without one counts), one
// trailing '\r' is dropped, a trailing backslash continues a line (as tinyobjloader reads them), '#'
// starts a comment, tokens are separated by the C locale's white space. `F` is called as f(line, tokens).
// A line (physical, or joined by backslashes) longer than kMaxLineBytes is refused as "FILE:LINE:
// ..." with `file` (docs/robustness.md, "Size limits"): a 7 GB OBJ of NUL bytes is one line, which
// was held in memory twice (14.7 GB).
inline constexpr std::size_t kMaxLineBytes = std::size_t(16) << 20;  // 16 MiB
template <class F> class LineScanner {
 public:
  explicit LineScanner(F f) : f_(std::forward<F>(f)) {}
  std::string file;  // names the text in the long-line message

  // The next piece of the text.
  void feed(std::string_view s) {
    std::size_t start = 0;
    for (;;) {
      const std::size_t nl = s.find('\n', start);
      if (nl == std::string_view::npos) break;
      if (cut_.empty()) {
        physical(s.substr(start, nl - start));
      } else {
        cut_.append(s.substr(start, nl - start));
        physical(cut_);
        cut_.clear();
      }
      start = nl + 1;
    }
    cut_.append(s.substr(start));
    if (cut_.size() > kMaxLineBytes) too_long(n_ + 1);
  }

  // The end of the text.
  void finish() {
    if (!cut_.empty()) {
      std::string last = std::move(cut_);
      cut_.clear();
      physical(last);
    }
    if (cont_) cont_ = false, logical(first_, joined_);
  }

 private:
  void physical(std::string_view v) {
    ++n_;
    if (v.size() > kMaxLineBytes) too_long(n_);
    if (!v.empty() && v.back() == '\r') v.remove_suffix(1);
    if (!cont_) {
      first_ = n_;
      if (v.empty() || v.back() != '\\') return logical(first_, v);
      joined_.assign(v.substr(0, v.size() - 1));
      cont_ = true;
      return;
    }
    joined_.append(v);
    if (joined_.size() > kMaxLineBytes) too_long(first_);
    if (!joined_.empty() && joined_.back() == '\\') return joined_.pop_back();
    cont_ = false;
    logical(first_, joined_);
  }

  [[noreturn]] void too_long(int line) const {
    throw SceneError(printable(file + ":" + std::to_string(line) + ": the line is longer than the limit of 16 MiB " +
                               "(is it a text file?)"));
  }
  void logical(int line, std::string_view v) {
    if (std::size_t hash = v.find('#'); hash != std::string_view::npos) v = v.substr(0, hash);
    toks_.clear();
    // The C locale's white space: ' ', '\t', '\n', '\v', '\f', '\r' (10 to 13).
    auto ws = [](char c) { return c == ' ' || c == '\t' || (c >= '\n' && c <= '\r'); };
    const char *p = v.data(), *end = p + v.size();
    for (;;) {
      while (p < end && ws(*p)) ++p;
      if (p == end) break;
      const char* b = p;
      while (p < end && !ws(*p)) ++p;
      toks_.emplace_back(b, std::size_t(p - b));
    }
    f_(line, static_cast<const Tokens&>(toks_));
  }

  F f_;
  std::string cut_;     // a line cut by the end of a piece
  std::string joined_;  // a line continued by a backslash
  bool cont_ = false;
  int n_ = 0, first_ = 0;
  Tokens toks_;
};

// Every logical line of a whole text; `file` names it in the long-line message.
template <class F> void for_each_line(std::string_view text, F&& f, const std::string& file = "") {
  LineScanner<F&> scan(f);
  scan.file = file;
  scan.feed(text);
  scan.finish();
}

}  // namespace rendeq::detail
