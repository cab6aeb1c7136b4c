#pragma once
// The render binding (render.cpp) and the loaded scene the module hands to Python (module.cpp).
#include <pybind11/pybind11.h>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include "rendeq/integrators/render.hpp"

namespace rendeq::python {

namespace py = pybind11;

// A scene as the loader built it; `name` is the file (or "<dict>") its messages name.
struct SceneHandle {
  std::shared_ptr<Scene> scene;
  std::string name;
};

// rendeq.render's keyword arguments: the options of `rendeq render` of the same names
// (docs/rendering.md); the local model's are unset unless given.
struct RenderOptions {
  std::string integrator = "path", estimator = "mis", sampler = "sobol", effects, kernel = "planned";
  std::string texture_filter = "auto";  // docs/textures.md, "Mip-mapping"
  std::optional<int> spp;
  std::uint64_t seed = 0;
  double time = 0, target_error = 0;
  int max_depth = -1, threads = 0;
  bool adaptive = false, debug_nan = false;
  std::optional<std::string> lighting, shading, ambient;
  std::optional<int> tessellation;
  std::optional<bool> classic_specular;
};

// The RenderSettings of the options (ValueError naming the option for a bad value).
RenderSettings make_settings(const RenderOptions& o);

// Renders with the GIL released; returns {"raised": the exception Ctrl-C or `progress` raised, or
// None; "spp"; and unless spp is 0: "image", "variance" (float32 H x W x 3), "stats" (JSON text),
// "max_depth"}. `progress(spp, seconds)` is called after each pass (None: not called).
py::dict render_scene(SceneHandle& s, const RenderOptions& o, py::object progress);

}  // namespace rendeq::python
