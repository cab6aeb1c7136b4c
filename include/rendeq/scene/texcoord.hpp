#pragma once
// Texture coordinates of a hit (docs/scene-format.md, "Texture coordinates"), computed only where a
// textured material asks for them, so untextured scenes pay nothing.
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

// The BRDF of the hit's material at its texture coordinates (Material::at; st only when textured).
inline Bsdf bsdf_at(const Scene& s, const SurfaceHit& hit) {
  const Material& m = s.materials[hit.material];
  return m.textures ? m.textures->at(hit_st(s, hit)) : m.bsdf;
}

}  // namespace rendeq
