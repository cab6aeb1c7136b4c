// rendeq.render (docs/python.md, "Rendering"): the library's one render loop, as `rendeq render` drives
// it (src/cli/cmd_render.cpp), on a worker thread while the calling thread waits without the GIL and
// checks for Ctrl-C and calls the progress callback between passes.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <pybind11/stl.h>
#include <thread>
#include "python/convert.hpp"
#include "python/render.hpp"
#include "rendeq/app/exr_header.hpp"
#include "rendeq/integrators/bdpt.hpp"
#include "rendeq/app/stats.hpp"
#include "rendeq/scene/warnings.hpp"

namespace rendeq::python {

namespace {

// What the worker thread and the waiting caller share.
struct Progress {
  std::mutex mu;
  std::condition_variable cv;
  bool done = false;
  int pass_spp = -1;  // the latest pass's sample count not yet reported, or -1
};

// The CLI's warning for a black image the scene's warnings did not foresee (docs/robustness.md, "Warnings"),
// or "".
std::string black_warning(const std::string& name, const Scene& scene, const RenderResult& res) {
  bool black = !res.image.px.empty();
  for (const Color& c : res.image.px) black = black && c.x == 0.f && c.y == 0.f && c.z == 0.f;
  if (res.stats.spp > 0 && black && dark_scene_reason(scene).empty())
    return name + ": the image is black (every pixel is 0), with an estimated error of 0";
  return "";
}

// The stats JSON of the CLI's write_image (src/cli/cmd_render.cpp). The warnings of the render go into
// this render's stats only (the CLI adds it to the scene, which it renders once).
py::object stats_object(const RenderResult& res, const RenderSettings& st, const SceneHandle& s) {
  auto js = stats_json(res.stats, st, *s.scene);
  // What the CLI adds to the scene's warnings before and after its render (src/cli/cmd_render.cpp):
  // what the integrator cannot render, a black image, dropped NaN samples.
  for (const std::string& w : integrator_warnings(*s.scene, st.integrator)) js["warnings"].push_back(w);
  if (const std::string w = black_warning(s.name, *s.scene, res); !w.empty()) js["warnings"].push_back(w);
  if (const std::string w = dropped_samples_warning(s.name, res.stats); !w.empty()) js["warnings"].push_back(w);
  js["resumed_spp"] = res.stats.resumed_spp;
  if (st.integrator == IntegratorKind::kLocal)
    js["local"] = {{"lighting", enum_name(st.local.lighting)}, {"shading", enum_name(st.local.shading)},
                   {"tessellation", st.local.tessellation}, {"ambient", enum_name(st.local.ambient)},
                   {"specular", specular_name(st.local)}};
  return to_python(js);
}

}  // namespace

py::dict render_scene(SceneHandle& s, const RenderOptions& o, py::object progress) {
  RenderSettings st = make_render_settings(o, OptionSpelling::kPython);
  std::atomic<bool> stop{false};
  st.interrupt = &stop;
  Progress pr;
  // Between passes the loop calls `checkpoint` (every pass with checkpoint_every = 0): the hook for
  // the progress callback. Adaptive renders take no checkpoints (render.cpp), so no progress calls.
  if (!progress.is_none() && !st.adaptive) {
    st.checkpoint = [&pr](const Film&, int spp) {
      std::lock_guard<std::mutex> lk(pr.mu);
      pr.pass_spp = spp;
      pr.cv.notify_all();
    };
    st.checkpoint_every = 0;
  }
  RenderResult res;
  std::exception_ptr failure;
  py::object raised = py::none();  // what Ctrl-C or the callback raised
  const auto t0 = std::chrono::steady_clock::now();
  std::thread worker([&] {
    try {
      res = render(*s.scene, st);
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard<std::mutex> lk(pr.mu);
    pr.done = true;
    pr.cv.notify_all();
  });
  for (bool done = false; !done;) {
    int spp = -1;
    {
      py::gil_scoped_release nogil;
      std::unique_lock<std::mutex> lk(pr.mu);
      pr.cv.wait_for(lk, std::chrono::milliseconds(50), [&] { return pr.done || pr.pass_spp >= 0; });
      done = pr.done;
      std::swap(spp, pr.pass_spp);
    }
    if (!raised.is_none()) {
      // Stopping: wait for the worker. A further Ctrl-C is the same request as the first: consumed
      // here, so that it cannot surface as a plain KeyboardInterrupt without the partial result.
      if (PyErr_CheckSignals() != 0) PyErr_Clear();
      continue;
    }
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C: KeyboardInterrupt
      if (spp >= 0 && !progress.is_none())
        progress(spp, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    } catch (py::error_already_set& e) {
      raised = e.value();  // the loop stops after the current pass (the first one is cut and undone)
      stop = true;
    }
  }
  {
    py::gil_scoped_release nogil;
    worker.join();
  }
  if (!raised.is_none() && PyErr_CheckSignals() != 0) PyErr_Clear();  // the same: one more Ctrl-C
  if (failure) std::rethrow_exception(failure);
  py::dict out;
  out["raised"] = raised;
  out["spp"] = res.stats.spp;
  if (res.stats.spp == 0) return out;  // interrupted before the first pass finished: nothing
  out["stats"] = stats_object(res, st, s);
  out["attributes"] = exr_attributes(render_record(res.stats, st, s.name, "python: rendeq.render"));
  out["max_depth"] = depth_limit(st);
  out["image"] = to_numpy(std::move(res.image));
  out["variance"] = to_numpy(std::move(res.variance));
  return out;
}

}  // namespace rendeq::python
