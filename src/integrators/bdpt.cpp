// Bidirectional path tracing (bdpt.hpp): the product's kernel, bdpt_kernel.hpp's with its policy,
// and the settings and scenes bdpt and lighttrace refuse.
#include "rendeq/integrators/bdpt.hpp"
#include <stdexcept>
#include <variant>
#include <vector>
#include "bdpt_kernel.hpp"

namespace rendeq {

std::size_t bdpt_bytes_per_thread() { return 2 * bdpt::kMaxVertices * sizeof(bdpt::Vertex); }

// The lighttrace rule (bdpt_vertex.hpp, Vertex::connectible): a delta vertex never connects to the
// camera, so where the camera sees a delta BSDF lighttrace renders black.
std::vector<std::string> light_trace_warnings(const Scene& scene) {
  std::vector<std::string> w;
  for_each_used_material(scene, [&](const Material& m, unsigned flags) {
    if (flags & kSpecular)
      w.push_back(scene.path + ": material '" + m.name + "' has a delta BSDF: --integrator lighttrace renders it " +
                  "black where the camera sees it (no light path connects to it; docs/bdpt.md, \"Light tracing\")");
  });
  return w;
}

namespace {
// Light tracing reaches the camera by t = 1 connections only: a pinhole camera, and lights that
// light subpaths start from (docs/bdpt.md, "Light tracing").
void check_light_traceable(const Scene& scene) {
  if (scene.camera.type != Camera::Type::kPinhole)
    throw std::invalid_argument(scene.path + ": --integrator lighttrace needs a pinhole camera (an orthographic "
                                "camera's direction is a delta that no light path can hit)");
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light::Type t = scene.lights[i].type;
    if (t == Light::Type::kDirectional || t == Light::Type::kEnvironment)
      throw std::invalid_argument(scene.path + ": light " + std::to_string(i) + " is " +
                                  (t == Light::Type::kDirectional ? "directional" : "the environment") +
                                  ": --integrator lighttrace starts paths on point and area lights only");
  }
}

}  // namespace

void check_bdpt_settings(const Scene& scene, const RenderSettings& st) {
  const std::string name = std::string("render(): --integrator ") + enum_name(st.integrator);
  if (st.adaptive) throw std::invalid_argument(name + " does not do adaptive sampling");
  if (st.general_kernel || !st.effects.shadows || st.effects.continue_lobes != EffectLimits{}.continue_lobes)
    throw std::invalid_argument(name + " renders every effect: no --effects or --kernel general");
  if (st.estimator != Estimator::kMis)
    throw std::invalid_argument(name + " weighs its own strategies: --estimator does not apply");
  if (st.integrator == IntegratorKind::kLightTrace) check_light_traceable(scene);
}

Color bdpt_kernel(const Scene& scene, const KernelParams& kp, std::uint64_t pixel, std::uint64_t sample,
                  const Ray& camera_ray, PathCounters& counters) {
  return bdpt::kernel<bdpt::BdptPolicy>(scene, kp, pixel, sample, camera_ray, counters);
}

}  // namespace rendeq
