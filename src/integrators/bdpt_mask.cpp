// The pixels where bdpt's splits can find anything (bdpt.hpp, bdpt_split_mask).
//
// A split's term is emission that the pixel's camera rays meet first or through delta bounces, so it
// is zero in every sample of a pixel whose rays can meet neither an emitter nor a delta surface
// first. Such pixels are found from screen-space bounds: each emitter's and each delta (or textured)
// surface's world bounding box projected by its 8 corners (the projection of a box in front of the
// camera lies in the bounds of its projected corners), 2 pixels wider for rounding. Occlusion is
// ignored (conservative); a box that reaches behind the camera plane, or an environment light, marks
// every pixel. The mask is a function of the scene alone, so images stay a function of (scene, seed,
// spp); in the pixels it leaves out the splits would have added exactly zero, so images do not change.
#include <algorithm>
#include <cmath>
#include <variant>
#include "rendeq/integrators/bdpt.hpp"

namespace rendeq {

namespace {

struct Box {
  Vec3 lo{kInf}, hi{-kInf};
  void add(const Vec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
  bool empty() const { return !(lo.x <= hi.x); }
};

// A material whose BSDF may sample a delta lobe somewhere (textured ones: conservatively).
bool maybe_delta(const Material& m) {
  const unsigned flags = std::visit([](const auto& b) { return unsigned(b.flags()); }, m.bsdf);
  return m.textures || (flags & kSpecular);
}

class Marker {
 public:
  explicit Marker(const Camera& cam) : cam_(cam), mask_(std::size_t(cam.width) * std::size_t(cam.height), 0) {}

  void all() { std::fill(mask_.begin(), mask_.end(), std::uint8_t(1)); }

  // Marks the screen bounds of the box (corners through `to_world`, an affine map).
  void box(const Box& b, const glm::dmat4& to_world = glm::dmat4(1.0)) {
    if (b.empty()) return;
    float x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
    for (int i = 0; i < 8; ++i) {
      const glm::dvec4 c{i & 1 ? b.hi.x : b.lo.x, i & 2 ? b.hi.y : b.lo.y, i & 4 ? b.hi.z : b.lo.z, 1.0};
      const Vec3 p = Vec3(to_world * c);
      float fx, fy;
      if (!project(p, fx, fy)) return all();
      x0 = std::min(x0, fx), x1 = std::max(x1, fx), y0 = std::min(y0, fy), y1 = std::max(y1, fy);
    }
    // Camera::generate's film coordinates: pixel (x, y) covers [x, x + 1) x [y, y + 1).
    const int W = cam_.width, H = cam_.height;
    if (!(x1 >= -2.f && x0 <= float(W) + 2.f && y1 >= -2.f && y0 <= float(H) + 2.f)) return;
    x0 = std::max(x0, -4.f), x1 = std::min(x1, float(W) + 4.f), y0 = std::max(y0, -4.f), y1 = std::min(y1, float(H) + 4.f);
    const int ix0 = std::max(0, int(std::floor(x0)) - 2), ix1 = std::min(W - 1, int(std::floor(x1)) + 2);
    const int iy0 = std::max(0, int(std::floor(y0)) - 2), iy1 = std::min(H - 1, int(std::floor(y1)) + 2);
    for (int y = iy0; y <= iy1; ++y)
      std::fill(mask_.begin() + std::ptrdiff_t(y) * W + ix0, mask_.begin() + std::ptrdiff_t(y) * W + ix1 + 1,
                std::uint8_t(1));
  }

  std::vector<std::uint8_t> take() { return std::move(mask_); }

 private:
  // Film coordinates of p (the inverse of Camera::generate); false if p is not in front of a pinhole.
  bool project(const Vec3& p, float& fx, float& fy) const {
    const Vec3 v = p - cam_.position;
    float sx = glm::dot(v, cam_.right), sy = glm::dot(v, cam_.upv);
    if (cam_.type == Camera::Type::kPinhole) {
      const float z = glm::dot(v, cam_.forward);
      if (!(z > 1e-6f * (std::fabs(sx) + std::fabs(sy) + 1e-30f))) return false;
      sx /= z, sy /= z;
    }
    fx = 0.5f * (sx / cam_.half_w + 1.f) * float(cam_.width);
    fy = 0.5f * (1.f - sy / cam_.half_h) * float(cam_.height);
    return std::isfinite(fx) && std::isfinite(fy);
  }

  const Camera& cam_;
  std::vector<std::uint8_t> mask_;
};

}  // namespace

std::vector<std::uint8_t> bdpt_split_mask(const Scene& scene) {
  Marker mark(scene.camera);
  if (scene.environment >= 0) {
    mark.all();
    return mark.take();
  }
  // Per mesh: the bounds of its emitting and delta triangles (for the mesh and for its instances).
  std::vector<Box> special(scene.meshes.size()), whole(scene.meshes.size());
  for (std::size_t mi = 0; mi < scene.meshes.size(); ++mi) {
    const Mesh& m = scene.meshes[mi];
    for (std::size_t t = 0; t < m.material.size(); ++t) {
      const bool s = m.light[t] >= 0 || maybe_delta(scene.materials[m.material[t]]);
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = m.p[m.idx[3 * t + std::size_t(k)]];
        whole[mi].add(p);
        if (s) special[mi].add(p);
      }
    }
    if (m.visible) mark.box(special[mi]);
  }
  for (const Instance& in : scene.instances) {
    const bool override_delta = in.material && maybe_delta(scene.materials[*in.material]);
    mark.box(override_delta ? whole[in.mesh] : special[in.mesh], in.to_world);
  }
  // Area lights are shapes (a mesh's emitting triangles, an emitting sphere), so they are marked above.
  for (const Sphere& sp : scene.spheres)
    if (sp.light >= 0 || maybe_delta(scene.materials[sp.material])) {
      const Vec3 c(sp.center), r(float(sp.radius) * 1.0001f);
      Box b;
      b.add(c - r), b.add(c + r);
      mark.box(b);
    }
  return mark.take();
}

}  // namespace rendeq
