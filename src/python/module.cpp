// The C++ half of the Python module (docs/python.md): _rendeq, wrapped by src/python/rendeq/*.py.
// A thin layer over the library the CLI uses: the loader, the render loop (render.cpp), EXR files,
// the error metrics of `rendeq compare` and the BRDF tests of `rendeq brdf-test`.
#include <pybind11/stl.h>
#include "python/convert.hpp"
#include "python/render.hpp"
#include "rendeq/bsdf/list.hpp"
#include "rendeq/bsdf/testing.hpp"
#include "rendeq/film/metrics.hpp"
#include "rendeq/io/heatmap.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/app/stats.hpp"
#include "rendeq/scene/loader.hpp"

namespace rendeq::python {

namespace {

LoadOptions load_options(std::optional<std::pair<int, int>> resolution) {
  LoadOptions lo;
  if (resolution && (resolution->first < 1 || resolution->second < 1 || resolution->first > 65536 ||
                     resolution->second > 65536))
    throw py::value_error("resolution: each side must lie in [1, 65536]");
  lo.resolution = resolution;
  return lo;
}

SceneHandle load_file(const std::string& path, std::optional<std::pair<int, int>> resolution,
                      const std::vector<std::string>& allow_paths) {
  LoadOptions lo = load_options(resolution);
  lo.allow_paths = allow_paths;  // docs/scene-format.md, "Files a scene reads"
  return {std::shared_ptr<Scene>(load_scene(path, lo)), path};
}

SceneHandle load_text(const std::string& text, const std::string& name,
                      std::optional<std::pair<int, int>> resolution, const std::vector<std::string>& allow_paths) {
  LoadOptions lo = load_options(resolution);
  lo.allow_paths = allow_paths;
  return {std::shared_ptr<Scene>(load_scene_from_string(text, name, lo)), name};
}

py::dict read_exr_file(const std::string& path, const std::string& prefix) {
  std::map<std::string, std::string> attrs;
  Image img = read_exr(path, prefix, &attrs);
  py::dict out;
  out["image"] = to_numpy(std::move(img));
  out["attributes"] = attrs;
  return out;
}

void write_exr_file(const std::string& path, const py::handle& image, const py::handle& variance,
                    const std::map<std::string, std::string>& attrs) {
  check_outputs({path}, {});
  check_image_name(path, "path", ".exr");
  const Image img = from_numpy(image, "image");
  Image var;
  std::vector<ExrLayer> layers{{"", &img}};
  if (!variance.is_none()) {
    var = from_numpy(variance, "variance");
    if (var.width != img.width || var.height != img.height)
      throw py::value_error("variance: its shape differs from the image's");
    layers.push_back({"variance.", &var});
  }
  write_exr(path, layers, attrs);
}

// The metrics of `rendeq compare` (its JSON as a dict), and its heat map if `heatmap` is a path.
py::object compare_arrays(const py::handle& a, const py::handle& ref, const std::string& heatmap,
                           double heatmap_max) {
  const Image img = from_numpy(a, "a"), r = from_numpy(ref, "b");
  if (img.width != r.width || img.height != r.height)
    throw py::value_error("compare: a is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                          " but b is " + std::to_string(r.width) + "x" + std::to_string(r.height) +
                          ": images of different sizes cannot be compared");
  auto js = metrics_json(compare_images(img, r));
  if (!heatmap.empty()) {
    check_outputs({heatmap}, {});
    check_image_name(heatmap, "heatmap", ".png");
    const double vmax = write_error_heatmap(heatmap, img, r, heatmap_max);
    js["heatmap"] = {{"file", heatmap}, {"error", "mean over channels of |a-b|"}, {"max", vmax}};
  }
  make_utf8(js);
  return to_python(js);
}

// `rendeq brdf-test --brdf NAME [--param k=v ...] [--theta ...]`: the results JSON of its --json, as a dict.
py::object brdf_test(const std::string& name, const std::map<std::string, std::vector<double>>& params,
                      const std::vector<double>& thetas, std::uint64_t samples, std::uint64_t seed) {
  using namespace bsdftest;
  TestOptions opt;
  // The CLI shrinks the chi-square chart below 5 samples a cell (cmd_brdf_test.cpp, fit_chart); the
  // module keeps the full chart and asks for enough samples.
  const std::uint64_t need = 5ull * std::uint64_t(opt.rings) * std::uint64_t(opt.sectors);
  if (samples < need || samples > (std::uint64_t(1) << 32))
    throw py::value_error("samples must be in [" + std::to_string(need) + ", 2^32] (5 per chi-square cell)");
  opt.samples = opt.albedo_samples = samples;
  opt.seed = seed;
  opt.family_size = suite_test_count(opt.thetas_deg);  // the Sidak family: the whole default grid
  for (double t : thetas)
    if (!(t >= 0 && t <= 89.99)) throw py::value_error("theta must be in [0, 89.99] degrees, got " + std::to_string(t));
  if (!thetas.empty()) opt.thetas_deg = thetas;
  Params p;
  for (const auto& [k, v] : params) p.set(k, v);
  make_bsdf(name, p);  // validates the name and the parameters (ParamError: ValueError)
  std::vector<CaseResult> all;
  {
    py::gil_scoped_release nogil;
    for_each_bsdf_type([&]<class B>() {
      if (name != B::kName) return;
      const std::vector<Params> grid = params.empty() ? B::test_grid() : std::vector<Params>{p};
      all = run_bsdf_tests<B>(grid, opt);
    });
  }
  return to_python(nlohmann::json::parse(results_json(all, opt)));  // the text of the tester (bsdf/testing.hpp)
}

}  // namespace

}  // namespace rendeq::python

PYBIND11_MODULE(_rendeq, m) {
  using namespace rendeq;
  using namespace rendeq::python;
  m.doc() = "rendeq's library (docs/python.md); use the package rendeq";
  m.attr("version") = RENDEQ_VERSION;
  // The loader's messages ("FILE: PLACE: PROBLEM") become the exceptions' text.
  static py::exception<SceneError> scene_error(m, "SceneError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneError& e) {
      scene_error(e.what());
    } catch (const IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const WriteError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const OptionError& e) {  // app/render_options.hpp: the message names the option
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  py::class_<SceneHandle>(m, "SceneHandle")
      .def_property_readonly("width", [](const SceneHandle& s) { return s.scene->camera.width; })
      .def_property_readonly("height", [](const SceneHandle& s) { return s.scene->camera.height; })
      .def_property_readonly("warnings", [](const SceneHandle& s) { return s.scene->warnings; })
      .def_property_readonly("inputs", [](const SceneHandle& s) { return s.scene->inputs; })
      .def_readonly("name", &SceneHandle::name);
  m.def("load_file", &load_file, py::arg("path"), py::arg("resolution") = py::none(),
        py::arg("allow_paths") = std::vector<std::string>{});
  m.def("load_text", &load_text, py::arg("text"), py::arg("name"), py::arg("resolution") = py::none(),
        py::arg("allow_paths") = std::vector<std::string>{});
  bind_render(m);  // render.hpp: _rendeq.render with typed keyword arguments
  m.def("read_exr", &read_exr_file, py::arg("path"), py::arg("prefix") = "");
  m.def("write_exr", &write_exr_file, py::arg("path"), py::arg("image"), py::arg("variance"), py::arg("attributes"));
  m.def("compare", &compare_arrays, py::arg("a"), py::arg("b"), py::arg("heatmap") = "", py::arg("heatmap_max") = 0.0);
  m.def("brdf_test", &brdf_test, py::arg("name"), py::arg("params"), py::arg("thetas"), py::arg("samples"),
        py::arg("seed"));
  m.def("bsdf_names", &bsdf_names);
}
