#pragma once
// What the feature-interaction tests share (tests/test_feature_interactions.cpp: textures;
// tests/test_feature_interactions_scenes.cpp: environment maps and instances).
#include <exception>
#include <string>
#include "rendeq/integrators/render.hpp"

namespace rendeq::test::interactions {

inline constexpr double kAlpha = 0.01;  // family-wise level of each statistical test case

// A Lambert checker of albedos 0.2 and 0.8, 4 x 4 cells over the texture.
inline const char* const kChecker =
    R"({"type": "lambert", "albedo": {"checker": {"a": 0.2, "b": 0.8}, "scale": [4, 4]}})";

// The message of the exception `render` throws, or "".
inline std::string render_error(const Scene& s, const RenderSettings& st) {
  try {
    render(s, st);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace rendeq::test::interactions
