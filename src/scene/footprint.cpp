// Texture footprints of camera hits from ray differentials (include/rendeq/scene/footprint.hpp).
#include "rendeq/scene/footprint.hpp"
#include <algorithm>
#include <cmath>
#include "rendeq/scene/texcoord.hpp"

namespace rendeq {

namespace {

// Where o + t d meets the plane n.x = n.p: t = (n.p - n.o) / (n.d) [pbrt-v4, sec. 10.1.2].
bool plane_point(const DVec3& o, const DVec3& d, const DVec3& p, const DVec3& n, Vec3& q) {
  const double nd = glm::dot(n, d);
  if (nd == 0.0) return false;
  const double t = glm::dot(n, p - o) / nd;
  q = Vec3(o + t * d);
  return is_finite(q);
}

Vec2 clamp_footprint(Vec2 v) {
  for (int i = 0; i < 2; ++i)
    v[i] = std::isfinite(v[i]) ? std::clamp(v[i], -kHugeFootprint, kHugeFootprint) : kHugeFootprint;
  return v;
}

}  // namespace

bool camera_offset_points(const Camera& cam, const Ray& r, const Vec3& p, const Vec3& n, Vec3& px, Vec3& py) {
  // One pixel along the film's x and y (Camera::generate: film x to sx = (2 fx / W - 1) half_w, film y
  // to sy = (1 - 2 fy / H) half_h) [pbrt-v4, sec. 10.1.1, "Camera ray differentials"].
  const DVec3 step_x = DVec3(cam.right) * (2.0 * double(cam.half_w) / double(cam.width));
  const DVec3 step_y = DVec3(cam.upv) * (-2.0 * double(cam.half_h) / double(cam.height));
  const DVec3 o(r.o), P(p), N(n);
  if (cam.type == Camera::Type::kOrthographic) {
    const DVec3 d(r.d);
    return plane_point(o + step_x, d, P, N, px) && plane_point(o + step_y, d, P, N, py);
  }
  // The pinhole ray's direction before normalisation, forward + sx right + sy up (its forward part is 1).
  const double f = glm::dot(DVec3(r.d), DVec3(cam.forward));
  if (!(f > 0.0)) return false;
  const DVec3 D = DVec3(r.d) / f;
  return plane_point(o, D + step_x, P, N, px) && plane_point(o, D + step_y, P, N, py);
}

Vec2 mesh_st_delta(const Scene& s, const SurfaceHit& hit, const Vec3& dp) {
  const GeomRef& g = s.geoms()[hit.geom];
  const Instance* in = g.kind == GeomRef::Kind::kInstance ? &s.instances[g.index] : nullptr;
  const Mesh& m = s.meshes[in ? in->mesh : g.index];
  if (m.uv.empty()) return Vec2(0.f);
  const std::uint32_t* ix = &m.idx[3 * std::size_t(hit.prim)];
  DVec3 P[3];
  for (int k = 0; k < 3; ++k)
    P[k] = in && !in->identity ? DVec3(Vec3(in->to_world * glm::dvec4(DVec3(m.p[ix[k]]), 1.0))) : DVec3(m.p[ix[k]]);
  // Ericson 2005, sec. 3.4: the normal equations of dp = b1 e1 + b2 e2.
  const DVec3 e1 = P[1] - P[0], e2 = P[2] - P[0], v(dp);
  const double d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
  const double r1 = glm::dot(v, e1), r2 = glm::dot(v, e2), det = d11 * d22 - d12 * d12;
  if (!(det > 0.0)) return Vec2(0.f);  // degenerate: never hit
  const double b1 = (d22 * r1 - d12 * r2) / det, b2 = (d11 * r2 - d12 * r1) / det;
  const glm::dvec2 uv0(m.uv[ix[0]]), uv1(m.uv[ix[1]]), uv2(m.uv[ix[2]]);
  return Vec2(b1 * (uv1 - uv0) + b2 * (uv2 - uv0));
}

Vec2 sphere_st_difference(Vec2 a, Vec2 b) {
  Vec2 d = a - b;
  d.x -= std::round(d.x);  // s wraps at phi = 0 = 2 pi
  return d;
}

TexFootprint sphere_footprint(const Camera& cam, const Ray& r, const SurfaceHit& hit, const Sphere& sp, Vec2 st) {
  Vec3 px, py;
  if (!camera_offset_points(cam, r, hit.p, hit.ng, px, py)) return {Vec2(kHugeFootprint), Vec2(kHugeFootprint)};
  auto st_at = [&](const Vec3& q) { return sphere_st(sp.to_local * Vec3(glm::normalize(DVec3(q) - sp.center))); };
  return {clamp_footprint(sphere_st_difference(st_at(px), st)), clamp_footprint(sphere_st_difference(st_at(py), st))};
}

TexFootprint camera_footprint(const Scene& s, const SurfaceHit& hit, const Ray& r, Vec2 st) {
  const GeomRef& g = s.geoms()[hit.geom];
  if (g.kind == GeomRef::Kind::kSphere) return sphere_footprint(s.camera, r, hit, s.spheres[hit.prim], st);
  Vec3 px, py;
  if (!camera_offset_points(s.camera, r, hit.p, hit.ng, px, py)) return {Vec2(kHugeFootprint), Vec2(kHugeFootprint)};
  return {clamp_footprint(mesh_st_delta(s, hit, px - hit.p)), clamp_footprint(mesh_st_delta(s, hit, py - hit.p))};
}

}  // namespace rendeq
