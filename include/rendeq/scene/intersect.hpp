#pragma once
// Ray queries against the scene and robust spawning of new rays.
//
// Hit points are reconstructed from the primitive (barycentric interpolation of the triangle's
// vertices, or reprojection onto the sphere) rather than o + t d, with a conservative bound on their
// floating-point error; new rays start outside that error box along the geometric normal, so they
// can neither re-hit the surface they leave nor skip a nearby one, at any scene scale
// [pbrt-v4, sec. 6.8.4-6.8.6].
#include <cstring>
#include "rendeq/scene/scene.hpp"

namespace rendeq {

// gamma(n) = n u / (1 - n u), u = 2^-24, bounds the relative error of n float operations
// [Higham 2002, "Accuracy and Stability of Numerical Algorithms", sec. 3.1; pbrt-v4, sec. 6.8.1].
constexpr float gamma_f(int n) {
  constexpr float u = 0x1p-24f;
  return (float(n) * u) / (1.f - float(n) * u);
}

struct SurfaceHit {
  Vec3 p{0.f};      // reconstructed hit point
  Vec3 p_err{0.f};  // absolute error bound of p, per axis
  Vec3 ng{0.f};     // unit geometric normal (front-face side)
  Vec3 ns{0.f};     // unit shading normal, on the same side as ng
  Vec3 dpdu{0.f};   // a surface tangent, not unit: dp/du of the shape's parametrisation (the shading frame's x)
  float t = 0.f;
  std::uint32_t material = 0;
  std::int32_t light = -1;
  std::uint32_t geom = 0, prim = 0;
  Vec2 uv{0.f};  // barycentrics (triangles) as Embree reports them
};

bool intersect(const Scene& s, const Ray& r, SurfaceHit& hit);
// The first hits of the active rays of 8, traced as one Embree packet (rtcIntersect8, coherent
// context): for each active lane k, found[k] and hit[k] as intersect(s, r[k], hit[k]) gives them.
void intersect8(const Scene& s, const Ray (&r)[8], const bool (&active)[8], SurfaceHit (&hit)[8], bool (&found)[8]);

// The interpolated vertex normal of triangle `tri` at barycentrics (b0, b1, b2), on the side of ng;
// ng itself when the mesh has no normals or they cancel (zero, NaN) [pbrt-v4, sec. 6.5.3].
inline Vec3 shading_normal(const Mesh& m, std::size_t tri, float b0, float b1, float b2, const Vec3& ng) {
  if (m.n.empty()) return ng;
  const std::uint32_t* ix = &m.idx[3 * tri];
  Vec3 n = b0 * m.n[ix[0]] + b1 * m.n[ix[1]] + b2 * m.n[ix[2]];
  float len = glm::length(n);
  if (!(len > 0.f) || !std::isfinite(len)) return ng;
  n /= len;
  return glm::dot(n, ng) < 0.f ? -n : n;
}

// Shading-normal rule (docs/robustness.md, "Shading normals"): a view direction above the geometric
// surface but at or below the shading horizon would see a black seam, so the shading normal
// is bent towards the geometric one, n' = n + t g with t = (eta - n.wo)/(g.wo), just enough
// that wo lies above its horizon (n'.wo = eta = 1e-2 g.wo > 0); continuous in wo (t = 0 at
// n.wo = eta), and no change at all where n.wo >= eta [after the shading-normal adaptation of
// Keller et al. 2017, "The Iray Light Transport Simulation and Rendering System", arXiv:1705.01263].
inline void bend_shading_normal(SurfaceHit& hit, const Vec3& wo) {
  float side = glm::dot(hit.ng, wo);
  if (side != 0.f && hit.ns != hit.ng) {
    Vec3 g = side > 0.f ? hit.ng : -hit.ng, ns = side > 0.f ? hit.ns : -hit.ns;
    float a = glm::dot(g, wo), b = glm::dot(ns, wo), eta = 1e-2f * a;
    if (b < eta) {
      Vec3 bent = ns + ((eta - b) / a) * g;
      float bl = glm::length(bent);
      if (bl > 0.f && std::isfinite(bl)) hit.ns = (side > 0.f ? 1.f : -1.f) * (bent / bl);
    }
  }
}

// The hit on triangle `prim` of mesh m at Embree's barycentrics uv = (b1, b2), seen along direction d:
// point, error box, normals, tangent, material and light (not t, geom, prim, uv).
void mesh_hit(const Mesh& m, std::uint32_t prim, const Vec2& uv, const Vec3& d, SurfaceHit& hit);
// The same on an instance of a mesh, in world space (src/scene/instance.cpp; docs/meshes.md, "Instances").
void instance_hit(const std::vector<Mesh>& meshes, const Instance& in, std::uint32_t prim, const Vec2& uv,
                  const Vec3& d, SurfaceHit& hit);

// The error box of a point computed from vertices v_k with weights b_k: gamma(7) sum |b_k v_k| per
// axis [pbrt-v4, sec. 6.8.5, eq. 6.26], widened on every axis to gamma(7) times the largest
// coordinate. The widening covers Embree's own single-precision intersection, whose error scales
// with the coordinates' magnitude on all axes (a point exactly on the plane x = 0 has no error in x,
// yet a ray leaving it must not re-hit that plane).
// (The maxima by comparison: glm::max calls libm's fmaxf per component; the inputs are not NaN.)
inline Vec3 interpolation_error(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e = gamma_f(7) * (a + b + c);
  auto mx = [](float x, float y) { return x < y ? y : x; };
  const float m = gamma_f(7) * mx(mx(mx(a.x, b.x), c.x), mx(mx(mx(a.y, b.y), c.y), mx(mx(a.z, b.z), c.z)));
  return Vec3(mx(e.x, m), mx(e.y, m), mx(e.z, m));
}
// True if anything lies on the segment o + t d, t in (0, tmax).
bool occluded(const Scene& s, const Vec3& o, const Vec3& d, float tmax);

// v moved by one float towards +inf (dir > 0) or -inf (dir < 0), by stepping its bit pattern: the
// magnitude grows by one ulp when v has dir's sign and shrinks otherwise, +-0 becomes the smallest
// subnormal of dir's sign, an infinity moving outwards stays [pbrt-v4, sec. 6.8.2, NextFloatUp/Down].
inline float next_float_towards(float v, bool up) {
  if (v == 0.f) return up ? 0x1p-149f : -0x1p-149f;
  const bool outwards = (v > 0.f) == up;
  if (outwards && std::isinf(v)) return v;
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  u = outwards ? u + 1u : u - 1u;
  std::memcpy(&v, &u, 4);
  return v;
}

// Moves p out of its error box, to the side of the surface that w points to [pbrt-v4, sec. 6.8.6].
inline Vec3 offset_ray_origin(const Vec3& p, const Vec3& p_err, const Vec3& ng, const Vec3& w) {
  const float d = glm::dot(glm::abs(ng), p_err);
  const Vec3 offset = glm::dot(w, ng) < 0.f ? -d * ng : d * ng;
  Vec3 po = p + offset;
  for (int i = 0; i < 3; ++i)
    if (offset[i] > 0.f || offset[i] < 0.f) po[i] = next_float_towards(po[i], offset[i] > 0.f);
  return po;
}

// The fraction of a shadow segment that is tested, so the light's own surface is not an occluder
// [pbrt-v4, sec. 6.8.6, ShadowEpsilon].
inline constexpr float kShadowEpsilon = 1e-4f;

}  // namespace rendeq
