// _rendeq.render's typed keyword arguments (docs/python.md, "Rendering"): the options of rendeq.render
// into the front ends' RenderOptions (app/render_options.hpp), which checks them all.
#include <pybind11/stl.h>
#include "python/render.hpp"

namespace rendeq::python {

namespace {

// An integer option: a bool or a non-integer is a ValueError naming the option, as is a value beyond
// 64 bits (pybind11's own conversion would raise a TypeError about the signature). The range is
// checked by make_render_settings.
py::int_ integer(const char* name, const py::object& v, const char* range) {
  if (PyBool_Check(v.ptr()) || !PyIndex_Check(v.ptr()))
    throw py::value_error(std::string(name) + " must be an integer in " + range + ", got " + std::string(py::repr(v)));
  return py::reinterpret_steal<py::int_>(PyNumber_Index(v.ptr()));
}

std::int64_t int64_option(const char* name, const py::object& v, const IntRange& r) {
  const py::int_ i = integer(name, v, r.text);
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow) throw py::value_error(std::string(name) + " must be in " + r.text + ", got " + std::string(py::str(py::handle(i))));
  return x;
}

std::uint64_t seed_option(const py::object& v) {
  const char* range = "[0, 2^64 - 1]";
  const py::int_ i = integer("seed", v, range);
  const unsigned long long x = PyLong_AsUnsignedLongLong(i.ptr());
  if (PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error(std::string("seed must be in ") + range + ", got " + std::string(py::str(py::handle(i))));
  }
  return x;
}

py::dict render_binding(SceneHandle& scene, py::object progress, std::string integrator, std::string estimator,
                        std::string sampler, std::string texture_filter, py::object spp, py::object seed,
                        double time, double target_error, py::object max_depth, py::object threads, bool adaptive,
                        bool debug_nan, std::string effects, std::string kernel,
                        std::optional<std::string> lighting, std::optional<std::string> shading,
                        std::optional<std::string> ambient, py::object tessellation,
                        std::optional<bool> classic_specular) {
  RenderOptions o;
  o.integrator = std::move(integrator), o.estimator = std::move(estimator), o.sampler = std::move(sampler);
  o.texture_filter = std::move(texture_filter), o.effects = std::move(effects), o.kernel = std::move(kernel);
  if (!spp.is_none()) o.spp = int64_option("spp", spp, kSppRange);
  o.seed = seed_option(seed);
  o.time = time, o.target_error = target_error;
  o.max_depth = int64_option("max_depth", max_depth, kMaxDepthRange);
  o.threads = int64_option("threads", threads, kThreadsRange);
  o.adaptive = adaptive, o.debug_nan = debug_nan;
  o.lighting = std::move(lighting), o.shading = std::move(shading), o.ambient = std::move(ambient);
  if (!tessellation.is_none()) o.tessellation = int64_option("tessellation", tessellation, kTessellationRange);
  o.classic_specular = classic_specular;
  return render_scene(scene, o, std::move(progress));
}

}  // namespace

void bind_render(py::module_& m) {
  using py::arg;
  // The defaults are rendeq.render's (src/python/rendeq/_render.py), which passes every one by name.
  m.def("render", &render_binding, arg("scene"), arg("progress") = py::none(), py::kw_only(),
        arg("integrator") = "path", arg("estimator") = "mis", arg("sampler") = "sobol",
        arg("texture_filter") = "auto", arg("spp") = py::none(), arg("seed") = 0, arg("time") = 0.0,
        arg("target_error") = 0.0, arg("max_depth") = -1, arg("threads") = 0, arg("adaptive") = false,
        arg("debug_nan") = false, arg("effects") = "", arg("kernel") = "planned", arg("lighting") = py::none(),
        arg("shading") = py::none(), arg("ambient") = py::none(), arg("tessellation") = py::none(),
        arg("classic_specular") = py::none());
}

}  // namespace rendeq::python
