// --integrator auto: bdpt only where unidirectional sampling reaches the light poorly and the
// measurements say bdpt pays (bdpt.hpp, choose_integrator; docs/bdpt.md, "Choosing the integrator").
#include <cmath>
#include <sstream>
#include <variant>
#include <vector>
#include "rendeq/integrators/bdpt.hpp"

namespace rendeq {

namespace {

// An area light that BSDF sampling hits rarely: smaller than kSmallLight of the scene's
// bounding-sphere cross-section pi R^2.
constexpr double kSmallLight = 0.05;

// The first point light, or -1. Only a point light starts light subpaths among the delta lights: a
// directional light is reached by s <= 1 alone (docs/bdpt.md, "The estimator"), as in the path tracer.
int point_light(const Scene& scene) {
  for (std::size_t i = 0; i < scene.lights.size(); ++i)
    if (scene.lights[i].type == Light::Type::kPoint) return int(i);
  return -1;
}

std::string small_light(const Scene& scene) {
  const double disk = kPi * double(scene.bsphere_radius) * double(scene.bsphere_radius);
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    if (l.is_delta() || l.type == Light::Type::kEnvironment || !(disk > 0) || double(l.area) >= kSmallLight * disk)
      continue;
    std::ostringstream s;
    s << "light " << i << " is small (area " << l.area << ", " << 100.0 * l.area / disk << " % of the scene's cross-section)";
    return s.str();
  }
  return "";
}

// The first used material with a delta lobe that reflects only (a mirror: `transmits` false) or
// that transmits (smooth glass: `transmits` true), through the BSDF interface alone (its flags).
std::string delta_surface(const Scene& scene, const std::vector<bool>& used, bool transmits) {
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    if (!used[i]) continue;
    const Material& m = scene.materials[i];
    const unsigned flags = std::visit([](const auto& b) { return unsigned(b.flags()); }, m.bsdf);
    if ((flags & kSpecular) && bool(flags & kTransmission) == transmits) return "material '" + m.name + "'";
  }
  return "";
}

// Whether a used material has a lobe that is not delta (diffuse or glossy): where caustics land and
// light subpaths connect. A scene of mirrors alone has none, so bdpt has nothing to add there.
bool receiver(const Scene& scene, const std::vector<bool>& used) {
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    if (used[i] && (std::visit([](const auto& b) { return unsigned(b.flags()); }, scene.materials[i].bsdf) &
                    (kDiffuse | kGlossy)))
      return true;
  return false;
}

}  // namespace

// bdpt where light reaches surfaces through a delta surface and light subpaths bring it: a point
// light seen through any delta surface (the path tracer cannot render that light at all: NEE meets
// the delta surface, BSDF sampling never hits a point), or a point or small area light and a mirror
// (its caustics are light paths: bdpt 1.8x lower MSE x time on the box with spheres), each with a
// surface that is not delta to receive that light (else bdpt adds nothing). Measured to be
// path's cases (docs/accuracy.md, "References"): a small light and smooth glass only (the box with
// glass, path 1.6x lower), a point light and sharp glossy lobes (the shininess sweep, path 4.8x lower).
IntegratorChoice choose_integrator(const Scene& scene) {
  const std::vector<bool> used = used_materials(scene);
  const int point = point_light(scene);
  const std::string mirror = delta_surface(scene, used, false), glass = delta_surface(scene, used, true);
  const std::string point_name = "light " + std::to_string(point) + " is a point light";
  if (!(mirror + glass).empty() && !receiver(scene, used))
    return {IntegratorKind::kPath, "every surface is specular: no light path connects to one, so bdpt adds nothing"};
  if (point >= 0 && !(mirror + glass).empty())
    return {IntegratorKind::kBdpt, point_name + " and " + (mirror.empty() ? glass : mirror) + " is specular: the " +
                                   "light it brings there only light paths find (caustics)"};
  const std::string small = small_light(scene);
  if (!small.empty() && !mirror.empty())
    return {IntegratorKind::kBdpt, small + " and " + mirror + " is a mirror: light reaches surfaces through it that " +
                                   "only light paths find often (caustics)"};
  if (!small.empty() && !glass.empty())
    return {IntegratorKind::kPath, small + " and " + glass + " is smooth glass, no mirror: the path tracer reaches " +
                                   "the light through it (measured faster than bdpt on the box with glass)"};
  if (point >= 0 || !small.empty())
    return {IntegratorKind::kPath, (point >= 0 ? point_name : small) + ", but no surface is specular: next-event " +
                                   "estimation reaches it (sharp glossy lobes too: measured faster on the shininess sweep)"};
  return {IntegratorKind::kPath, "every light is a large area, directional or environment light that the path tracer finds"};
}

}  // namespace rendeq
