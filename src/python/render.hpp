#pragma once
// The render binding (render.cpp) and the loaded scene the module hands to Python (module.cpp).
#include <pybind11/pybind11.h>
#include <cstdint>
#include <memory>
#include <string>
#include "rendeq/app/render_options.hpp"
#include "rendeq/integrators/render.hpp"

namespace rendeq::python {

namespace py = pybind11;

// A scene as the loader built it; `name` is the file (or "<dict>") its messages name.
struct SceneHandle {
  std::shared_ptr<Scene> scene;
  std::string name;
};

// Binds _rendeq.render(scene, progress, *, the options of rendeq.render by name, typed).
void bind_render(py::module_& m);

// Renders with the GIL released; returns {"raised": the exception Ctrl-C or `progress` raised, or
// None; "spp"; and unless spp is 0: "image", "variance" (float32 H x W x 3), "stats" (the stats
// JSON as a dict), "attributes" (the EXR header of `rendeq render`, app/exr_header.hpp), "max_depth"}. `progress(spp, seconds)` is called after each pass (None: not called).
py::dict render_scene(SceneHandle& s, const RenderOptions& o, py::object progress);

}  // namespace rendeq::python
