// --integrator auto: bdpt only where unidirectional sampling reaches the light poorly (bdpt.hpp,
// choose_integrator; docs/bdpt.md, "Choosing the integrator").
#include <cmath>
#include <sstream>
#include <variant>
#include <vector>
#include "rendeq/integrators/bdpt.hpp"

namespace rendeq {

namespace {

// A light that BSDF sampling hits rarely or never: a point or directional light, or an area light
// smaller than kSmallLight of the scene's bounding-sphere cross-section pi R^2.
constexpr double kSmallLight = 0.05;
// A lobe sharp enough that NEE through it is hopeless: its pdf in the mirror direction above this
// (per steradian; a Lambert surface has cos/pi < 0.32, a Phong lobe of exponent n about (n+1)/(2 pi)).
constexpr float kSharpPdf = 20.f;

std::string small_light(const Scene& scene) {
  const double disk = kPi * double(scene.bsphere_radius) * double(scene.bsphere_radius);
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    if (l.is_delta()) return "light " + std::to_string(i) + " is a point or directional light";
    if (l.type != Light::Type::kEnvironment && disk > 0 && double(l.area) < kSmallLight * disk) {
      std::ostringstream s;
      s << "light " << i << " is small (area " << l.area << ", " << 100.0 * l.area / disk
        << " % of the scene's cross-section)";
      return s.str();
    }
  }
  return "";
}


// Through the BSDF interface alone: the flags, and the pdf of the mirror direction of wo at 30 degrees.
std::string sharp_surface(const Scene& scene, const std::vector<bool>& used) {
  const Vec3 wo = glm::normalize(Vec3(0.5f, 0.f, 0.866f)), wi(-wo.x, -wo.y, wo.z);
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    if (!used[i]) continue;
    const Material& m = scene.materials[i];
    const auto [flags, pdf] = std::visit([&](const auto& b) { return std::pair{unsigned(b.flags()), b.pdf(wo, wi)}; }, m.bsdf);
    if (flags & kSpecular) return "material '" + m.name + "' is specular";
    if ((flags & kGlossy) && pdf > kSharpPdf) {
      std::ostringstream s;
      s << "material '" << m.name << "' has a sharp glossy lobe (pdf " << pdf << "/sr at the mirror direction)";
      return s.str();
    }
  }
  return "";
}

}  // namespace

IntegratorChoice choose_integrator(const Scene& scene) {
  const std::vector<bool> used = used_materials(scene);
  const std::string light = small_light(scene), surface = sharp_surface(scene, used);
  if (!light.empty() && !surface.empty())
    return {IntegratorKind::kBdpt, light + " and " + surface + ": light reaches surfaces through it that only "
                                   "light paths find (caustics)"};
  if (light.empty()) return {IntegratorKind::kPath, "every light is an area or environment light that BSDF sampling finds"};
  return {IntegratorKind::kPath, light + ", but no surface is specular or sharply glossy: next-event estimation reaches it"};
}

}  // namespace rendeq
