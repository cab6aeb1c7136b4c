// rendeq.render (docs/python.md, "Rendering"): the library's one render loop, as `rendeq render` drives
// it (src/cli/cmd_render.cpp), on a worker thread while the calling thread waits without the GIL and
// checks for Ctrl-C and calls the progress callback between passes.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>
#include "python/render.hpp"
#include "python/convert.hpp"
#include "rendeq/integrators/bdpt.hpp"
#include "rendeq/app/stats.hpp"
#include "rendeq/scene/warnings.hpp"

namespace rendeq::python {

namespace {

template <class E> E enum_arg(const char* option, const std::string& name) {
  if (auto e = enum_from_name<E>(name)) return *e;
  std::string all;
  for (const auto& n : enum_names<E>()) all += (all.empty() ? "" : ", ") + n;
  throw py::value_error(std::string(option) + ": unknown value '" + name + "' (one of " + all + ")");
}

// `what` says the range, e.g. "a finite number of seconds >= 0".
void check_finite_range(const char* option, double v, double lo, double hi, const char* what) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", v);
    throw py::value_error(std::string(option) + " must be " + what + ", got " + got);
  }
}

LocalSettings local_settings(const RenderOptions& o) {
  LocalSettings ls;
  ls.lighting = enum_arg<LocalLighting>("lighting", o.lighting.value_or("material"));
  ls.shading = enum_arg<LocalShading>("shading", o.shading.value_or("phong"));
  ls.ambient = enum_arg<LocalAmbient>("ambient", o.ambient.value_or("scene"));
  ls.tessellation = o.tessellation.value_or(0);
  if (ls.tessellation == 1 || ls.tessellation < 0 || ls.tessellation > 1024)
    throw py::value_error("tessellation: a sphere needs 2 to 1024 latitude bands (0: the default), got " +
                          std::to_string(ls.tessellation));
  ls.normalized_specular = !o.classic_specular.value_or(false);
  return ls;
}

}  // namespace

// The same settings as the CLI's make_settings (src/cli/cmd_render.cpp) from the same option values.
RenderSettings make_settings(const RenderOptions& o) {
  RenderSettings st;
  st.integrator = enum_arg<IntegratorKind>("integrator", o.integrator);
  st.estimator = enum_arg<Estimator>("estimator", o.estimator);
  st.sampler = enum_arg<SamplerKind>("sampler", o.sampler);
  st.texture_filter = enum_arg<TextureFilter>("texture_filter", o.texture_filter);
  if (o.spp && (*o.spp < 1 || *o.spp > (1 << 24)))
    throw py::value_error("spp must be in [1, 2^24], got " + std::to_string(*o.spp));
  check_finite_range("time", o.time, 0, 1e12, "a finite number of seconds >= 0 (0: no time budget)");
  check_finite_range("target_error", o.target_error, 0, 10, "a finite number in [1e-9, 10] (0: none)");
  if (o.target_error != 0 && o.target_error < 1e-9) check_finite_range("target_error", o.target_error, 1e-9, 10,
                                                                       "a finite number in [1e-9, 10] (0: none)");
  if (o.max_depth < -1) throw py::value_error("max_depth must be >= -1 (-1: unlimited)");
  if (o.threads < 0 || o.threads > 4096) throw py::value_error("threads must be in [0, 4096] (0: all cores)");
  if (o.kernel != "planned" && o.kernel != "general")
    throw py::value_error("kernel: unknown value '" + o.kernel + "' (one of planned, general)");
  st.spp = o.spp.value_or(16);
  if ((o.time > 0 || o.target_error > 0) && !o.spp) st.spp = 0;  // open-ended, as the CLI
  st.seed = o.seed;
  st.time_budget = o.time;
  st.target_error = o.target_error;
  st.threads = o.threads;
  st.adaptive = o.adaptive;
  st.debug_nan = o.debug_nan;
  st.general_kernel = o.kernel == "general";
  ParsedEffects effects;
  try {
    effects = parse_effects(o.effects);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("effects: ") + e.what());
  }
  st.effects = effects.limits;
  st.max_depth = min_depth(o.max_depth, effects.max_depth.value_or(-1));
  const bool local_given = o.lighting || o.shading || o.ambient || o.tessellation || o.classic_specular;
  if (st.integrator == IntegratorKind::kLocal) st.local = local_settings(o);
  else if (local_given) throw py::value_error("lighting, shading, ambient, tessellation and classic_specular only "
                                              "apply to integrator='local'");
  return st;
}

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
std::string stats_text(const RenderResult& res, const RenderSettings& st, const SceneHandle& s) {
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
                   {"specular", st.local.normalized_specular ? "normalized" : "classic"}};
  return js.dump();
}

}  // namespace

py::dict render_scene(SceneHandle& s, const RenderOptions& o, py::object progress) {
  RenderSettings st = make_settings(o);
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
  out["stats"] = stats_text(res, st, s);
  out["max_depth"] = depth_limit(st);
  out["image"] = to_numpy(std::move(res.image));
  out["variance"] = to_numpy(std::move(res.variance));
  return out;
}

}  // namespace rendeq::python
