// Scenes whose image is black by construction (include/rendeq/scene/warnings.hpp).
#include "rendeq/scene/warnings.hpp"
#include <algorithm>
#include "rendeq/scene/instance.hpp"
#include <variant>

namespace rendeq {

namespace {

// Does some surface that a shape uses reflect light (a BSDF with a non-zero lobe)?
bool some_surface_reflects(const Scene& scene) {
  auto reflects = [&](std::uint32_t id) {
    return id < scene.materials.size() &&
           std::visit([](const auto& b) { return unsigned(b.flags()) != 0; }, scene.materials[id].bsdf);
  };
  for (const Mesh& m : scene.meshes)
    if (std::any_of(m.material.begin(), m.material.end(), reflects)) return true;
  for (const Instance& in : scene.instances)
    if (in.material && reflects(*in.material)) return true;
  return std::any_of(scene.spheres.begin(), scene.spheres.end(), [&](const Sphere& s) { return reflects(s.material); });
}

// The corners of the bounding box of every shape (empty if there is none).
std::vector<DVec3> geometry_box(const Scene& scene) {
  DVec3 lo(kInf), hi(-kInf);
  for (const Mesh& m : scene.meshes)
    for (const Vec3& v : m.p) lo = glm::min(lo, DVec3(v)), hi = glm::max(hi, DVec3(v));
  for (const Sphere& s : scene.spheres) lo = glm::min(lo, s.center - s.radius), hi = glm::max(hi, s.center + s.radius);
  DVec3 ilo, ihi;
  instance_bounds(scene, ilo, ihi);  // the instances' boxes (docs/meshes.md, "Instances")
  lo = glm::min(lo, ilo), hi = glm::max(hi, ihi);
  std::vector<DVec3> corners;
  if (lo.x > hi.x) return corners;
  for (int i = 0; i < 8; ++i) corners.push_back(DVec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z));
  return corners;
}

// A one-sided planar light whose front half-space holds neither the camera nor any corner of the
// geometry's box: its light reaches nothing.
bool faces_away(const Light& l, const DVec3& camera, const std::vector<DVec3>& box) {
  if (l.two_sided || (l.type != Light::Type::kTriangle && l.type != Light::Type::kQuad)) return false;
  const DVec3 p(l.p), n(l.n);
  double extent = glm::length(camera - p);
  for (const DVec3& c : box) extent = std::max(extent, glm::length(c - p));
  const double eps = 1e-6 * extent;  // points in the light's plane (its own quad) are not in front
  if (glm::dot(camera - p, n) > eps) return false;
  return std::none_of(box.begin(), box.end(), [&](const DVec3& c) { return glm::dot(c - p, n) > eps; });
}

}  // namespace

std::string dark_scene_reason(const Scene& scene) {
  std::size_t lit = 0, delta = 0, away = 0;
  const std::vector<DVec3> box = geometry_box(scene);
  const DVec3 camera(scene.camera.position);
  for (const Light& l : scene.lights) {
    if (is_black(l.value)) continue;
    ++lit;
    if (l.type == Light::Type::kEnvironment) return "";
    if (l.is_delta()) ++delta;
    else if (faces_away(l, camera, box)) ++away;
    else return "";  // an area light that may be seen or light something
  }
  const std::string black = std::string(": no light can reach the camera, the image is black") +
                            (is_black(scene.local_ambient) ? "" : " (but for the local models' ambient term)");
  if (scene.lights.empty()) return "the scene has no lights (no light, no shape with an emission, no environment)" + black;
  if (lit == 0) return "every light of the scene has zero emission" + black;
  if (delta > 0 && some_surface_reflects(scene)) return "";
  std::string why;
  if (delta > 0) why = "no surface reflects light, and point and directional lights are not seen directly";
  if (away > 0)
    why += std::string(why.empty() ? "" : "; ") +
           (away == 1 ? "the area light faces" : "every area light faces") +
           " away from the camera and from all geometry (emission is one-sided: the front is the counter-clockwise "
           "side; \"two_sided\": true emits from both)";
  return why + black;
}

}  // namespace rendeq
