#pragma once
// Texture coordinates of a hit (docs/scene-format.md, "Texture coordinates"), computed only where a
// textured material asks for them, so untextured scenes pay nothing.
#include <algorithm>
#include <cmath>
#include "rendeq/scene/intersect.hpp"

namespace rendeq {

// The texture coordinates st of a hit found by intersect():
//   a mesh with per-vertex uv: their barycentric interpolation b0 uv0 + b1 uv1 + b2 uv2;
//   a mesh without: (0, 0) (the loader refuses a texture that needs uv on such a mesh);
//   a sphere: s = phi / 2pi, t = 1 - theta / pi of its outward normal n in its own frame (the world's
//   turned by its transform's rotation), phi = atan2(n.y, n.x) in [0, 2pi) about its +z axis, theta = acos(n.z) from +z, so t = 1 at the +z pole and the
//   image's top row lies there [pbrt-v4, sec. 6.2.1, u = phi / phiMax, v = (theta - thetaZMin) / ...].
Vec2 hit_st(const Scene& s, const SurfaceHit& hit);

// The texture coordinates of a sphere point with outward unit normal n in the sphere's frame (as in hit_st).
Vec2 sphere_st(const Vec3& n);

// dp/du of triangle p0 p1 p2 with texture coordinates uv0 uv1 uv2: the solution of
// p_i - p_2 = (u_i - u_2) dp/du + (v_i - v_2) dp/dv, i = 0, 1 [pbrt-v4, sec. 6.5.3, eq. 6.7], so that
// neighbouring triangles of one parametrisation (a quad's two) share the tangent. Zero where the uvs
// are (nearly) collinear; the shading frame then falls back to one from the normal alone.
inline Vec3 triangle_dpdu(const Vec3& p0, const Vec3& p1, const Vec3& p2, Vec2 uv0, Vec2 uv1, Vec2 uv2) {
  const Vec2 d02 = uv0 - uv2, d12 = uv1 - uv2;
  const float det = d02.x * d12.y - d02.y * d12.x;
  const float scale = std::max(std::abs(d02.x), std::abs(d02.y)) * std::max(std::abs(d12.x), std::abs(d12.y));
  if (!(std::abs(det) > 1e-6f * scale)) return Vec3(0.f);
  return (d12.y * (p0 - p2) - d02.y * (p1 - p2)) / det;
}

// The tangent of triangle `prim` of mesh m (corners p0 p1 p2 as placed in the world): dp/du from its
// uvs, or zero for a mesh without uvs (the frame is then the normal's own, the same over a plane).
inline Vec3 mesh_dpdu(const Mesh& m, std::uint32_t prim, const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  if (m.uv.empty()) return Vec3(0.f);
  const std::uint32_t* ix = &m.idx[3 * std::size_t(prim)];
  return triangle_dpdu(p0, p1, p2, m.uv[ix[0]], m.uv[ix[1]], m.uv[ix[2]]);
}

// The BRDF of the hit's material at its texture coordinates (Material::at; st only when textured).
inline Bsdf bsdf_at(const Scene& s, const SurfaceHit& hit) {
  const Material& m = s.materials[hit.material];
  return m.textures ? m.textures->at(hit_st(s, hit)) : m.bsdf;
}

}  // namespace rendeq
