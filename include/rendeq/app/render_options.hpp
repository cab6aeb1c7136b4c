#pragma once
// The options of a render as the front ends take them (`rendeq render`, rendeq.render; docs/rendering.md)
// and the one function that checks them and makes the RenderSettings: the ranges live here, once.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include "rendeq/integrators/render.hpp"

namespace rendeq {

// A refused option value; what() names the option as the front end spells it.
struct OptionError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// How a front end spells an option in messages: `rendeq render --target-error`, rendeq.render(target_error=).
enum class OptionSpelling { kCli, kPython };
std::string option_name(const std::string& name, OptionSpelling spelling);  // name: the Python spelling

// The range of an integer option, and its text in messages.
struct IntRange {
  std::int64_t lo, hi;
  const char* text;
};
inline constexpr IntRange kSppRange{1, 1 << 24, "[1, 2^24]"};
inline constexpr IntRange kThreadsRange{0, 4096, "[0, 4096]"};
inline constexpr IntRange kMaxDepthRange{-1, 1 << 20, "[-1, 2^20]"};
inline constexpr IntRange kTessellationRange{0, 1024, "[0, 1024]"};
inline constexpr double kTargetErrorMin = 1e-9, kTargetErrorMax = 10;

// The options by their Python names (the CLI's are "--" and dashes); unset optionals: not given.
struct RenderOptions {
  std::string integrator = "path", estimator = "mis", sampler = "sobol", effects, kernel = "planned";
  std::string texture_filter = "auto";  // docs/textures.md, "Mip-mapping"
  std::optional<std::int64_t> spp;      // unset: 16, or open-ended with time or target_error
  std::uint64_t seed = 0;
  double time = 0, target_error = 0;
  std::int64_t max_depth = -1, threads = 0;
  bool adaptive = false, debug_nan = false, progress = false;
  // --integrator local (docs/local-models.md)
  std::optional<std::string> lighting, shading, ambient;
  std::optional<std::int64_t> tessellation;
  std::optional<bool> classic_specular;
};

// Checks every option (OptionError naming the first bad one) and returns the settings of the render.
RenderSettings make_render_settings(const RenderOptions& o, OptionSpelling spelling);

}  // namespace rendeq
