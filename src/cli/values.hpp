#pragma once
// Strict parsing of option values: what does not parse exactly, or falls outside its range, is an
// error naming the option and the value (never a silent wrap, saturation or NaN).
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include "rendeq/integrators/kinds.hpp"

namespace rendeq::cli {

// A decimal integer in [0, 2^64 - 1]: no sign, no spaces, no overflow.
inline std::uint64_t parse_u64(const std::string& option, const std::string& s) {
  std::uint64_t v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size())
    throw CLI::ValidationError(option, "must be an integer in [0, 2^64 - 1], got '" + s + "'");
  return v;
}

// Refuses NaN and infinities before CLI11 converts a floating-point option.
inline CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || *end != '\0') return "not a number: '" + s + "'";
        if (!std::isfinite(v)) return "must be a finite number, got '" + s + "'";
        return {};
      },
      "FINITE");
}

// An option's value through its enum's name table (integrators/kinds.hpp); the option's check
// CLI::IsMember(enum_names<E>()) has refused other names already.
template <class E> E enum_option(const std::string& option, const std::string& name) {
  if (auto e = enum_from_name<E>(name)) return *e;
  throw CLI::ValidationError(option, "unknown value '" + name + "'");
}

}  // namespace rendeq::cli
