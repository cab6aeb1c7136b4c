#pragma once
// Loading a scene from JSON (with OBJ/MTL meshes). Format: docs/scene-format.md, "Scene format".
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>
#include "rendeq/scene/scene.hpp"

namespace rendeq {

// A problem with a scene file; what() reads "FILE: PLACE: PROBLEM" (PLACE a JSON pointer, or
// line:column for syntax errors, or the OBJ line).
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The largest emitted radiance (emission, MTL Ke, environment), point-light intensity and
// directional irradiance accepted. A sample is radiance x throughput / pdf in single precision
// (max 3.4e38); 1e30 leaves eight orders of magnitude for throughput / pdf, where 3e38 made every
// sample non-finite. Samples above 2^35 are clamped by the film anyway (docs/distributed.md, "Determinism").
inline constexpr double kMaxEmission = 1e30;

// The largest |coordinate| accepted for a camera, a light, a vertex and a sphere's extent (after the
// shape's transform), and for the corners of an orthographic camera's image. Embree requires every
// ray's |org|, |dir|, tnear and tfar finite and below about 1.844e18 (its ray.valid() assertion aborts
// the process otherwise); 1e16 leaves two orders of magnitude for ray lengths and offsets.
inline constexpr double kMaxCoordinate = 1e16;

struct LoadOptions {
  std::optional<std::pair<int, int>> resolution;  // overrides the camera's
  bool commit = true;                             // build the Embree scene
  // Directories the scene may read files from besides its own (--allow-path; docs/scene-format.md,
  // "Files a scene reads"): any other file it names is refused.
  std::vector<std::string> allow_paths;
};

std::unique_ptr<Scene> load_scene(const std::string& path, const LoadOptions& opt = {});
// `path` names the text in messages; relative mesh paths resolve against its directory.
std::unique_ptr<Scene> load_scene_from_string(const std::string& text, const std::string& path,
                                              const LoadOptions& opt = {});

}  // namespace rendeq
