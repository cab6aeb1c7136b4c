#pragma once
// Bidirectional path tracing (--integrator bdpt; docs/bdpt.md): the kernel the render loop runs per
// camera sample. Its light-tracing connections go to kp.splats, which the loop folds into the film.
#include <string>
#include <vector>
#include "rendeq/integrators/render.hpp"

namespace rendeq {

Color bdpt_kernel(const Scene& scene, const KernelParams& kp, std::uint64_t pixel, std::uint64_t sample,
                  const Ray& camera_ray, PathCounters& counters);
// The settings bdpt and lighttrace refuse (adaptive sampling, effect restrictions, another
// estimator) and, for lighttrace, scenes it cannot render (not a pinhole camera; directional or
// environment lights): std::invalid_argument naming the scene and the reason.
void check_bdpt_settings(const Scene& scene, const RenderSettings& st);
// The pixels (1 per pixel, row-major) whose camera rays can meet an emitter or a delta surface first:
// the screen bounds of the emitters and of the delta (or textured) surfaces, 2 pixels wider; every
// pixel with an environment light (src/integrators/bdpt_mask.cpp). bdpt's splits run there only:
// elsewhere they add exactly zero.
std::vector<std::uint8_t> bdpt_split_mask(const Scene& scene);
// The subpath vertex storage of one thread (the stats' path-vertex memory).
std::size_t bdpt_bytes_per_thread();
// What lighttrace cannot render in the scene, as warnings "SCENE: ..." (docs/robustness.md, "Warnings"):
// surfaces with a delta BSDF, which no light path connects to the camera.
std::vector<std::string> light_trace_warnings(const Scene& scene);

// --integrator auto: bdpt when the scene has light that unidirectional sampling reaches poorly and
// light subpaths bring (a point light and a delta surface, or a small area light and a mirror), path
// otherwise, and why (src/integrators/choose.cpp; docs/bdpt.md, "Choosing the integrator").
struct IntegratorChoice {
  IntegratorKind kind;
  std::string reason;
};
IntegratorChoice choose_integrator(const Scene& scene);

}  // namespace rendeq
