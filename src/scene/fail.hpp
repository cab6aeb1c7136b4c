#pragma once
// Scene-loader errors (internal to src/scene/): "FILE: PLACE: PROBLEM" on one line, with every
// control byte and invalid UTF-8 escaped (docs/robustness.md, "Errors and exit codes").
#include <string>
#include "rendeq/input/input.hpp"
#include "rendeq/scene/loader.hpp"

namespace rendeq::detail {

// A JSON pointer as shown: every reference token cut to 64 bytes (keys may be 40 KB long).
inline std::string shown_pointer(const std::string& ptr) {
  if (ptr.size() <= 200) return ptr;
  std::string out;
  std::size_t start = 0;
  while (start <= ptr.size()) {
    std::size_t end = ptr.find('/', start + 1);
    if (end == std::string::npos) end = ptr.size();
    out += shown(std::string_view(ptr).substr(start, end - start));
    start = end;
    if (end == ptr.size()) break;
  }
  return out;
}

[[noreturn]] inline void fail(const std::string& file, const std::string& where, const std::string& what) {
  throw SceneError(printable(file + ": " + (where.empty() ? "/" : shown_pointer(where)) + ": " + what));
}

// For places that are not JSON pointers: "FILE:LINE: problem" or "FILE: problem".
[[noreturn]] inline void fail_plain(const std::string& file_and_line, const std::string& what) {
  throw SceneError(printable(file_and_line + ": " + what));
}

}  // namespace rendeq::detail
