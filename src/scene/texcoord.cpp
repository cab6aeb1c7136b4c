// Texture coordinates of hits (include/rendeq/scene/texcoord.hpp).
#include "rendeq/scene/texcoord.hpp"
#include <algorithm>
#include <cmath>

namespace rendeq {

Vec2 sphere_st(const Vec3& n) {
  // pbrt-v4, sec. 6.2.1: phi = atan2(y, x) taken to [0, 2pi), theta = acos(z) (clamped: |z| may round past 1).
  double phi = std::atan2(double(n.y), double(n.x));
  if (phi < 0.0) phi += 2.0 * M_PI;
  const double theta = std::acos(std::clamp(double(n.z), -1.0, 1.0));
  return Vec2(float(phi / (2.0 * M_PI)), float(1.0 - theta / M_PI));
}

Vec2 hit_st(const Scene& s, const SurfaceHit& hit) {
  const GeomRef& g = s.geoms()[hit.geom];
  if (g.kind == GeomRef::Kind::kSphere) return sphere_st(s.spheres[hit.prim].to_local * hit.ng);
  const Mesh& m = s.meshes[g.kind == GeomRef::Kind::kInstance ? s.instances[g.index].mesh : g.index];
  if (m.uv.empty()) return Vec2(0.f);
  const std::uint32_t* ix = &m.idx[3 * std::size_t(hit.prim)];
  const float b1 = hit.uv.x, b2 = hit.uv.y, b0 = 1.f - b1 - b2;
  return b0 * m.uv[ix[0]] + b1 * m.uv[ix[1]] + b2 * m.uv[ix[2]];
}

}  // namespace rendeq
