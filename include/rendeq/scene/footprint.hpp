#pragma once
// The texture footprint of a camera ray's hit from ray differentials (docs/textures.md,
// "Mip-mapping"; pbrt-v4, sec. 10.1.1, "Camera ray differentials", and 10.1.2, "Ray Differentials at
// Surface Intersections"): the rays through the film points one pixel right and one pixel down are
// intersected with the hit's tangent plane, and the texture coordinates at those two points, less the
// hit's, are the footprint's dst/dx and dst/dy. One pixel whatever the samples per pixel: the film's
// sample count is not known before a render with a time budget ends, and a footprint that depended on
// it would make merged partial renders differ from one render of all their samples.
#include "rendeq/scene/intersect.hpp"
#include "rendeq/scene/texture.hpp"

namespace rendeq {

inline constexpr float kHugeFootprint = 1e8f;  // as pbrt-v4 clamps its texture derivatives (sec. 10.1.2)

// The points where the camera rays one pixel right (px) and one pixel down (py) of camera ray r meet the
// plane through p with normal n [pbrt-v4, sec. 10.1.2: t = (n.p - n.o) / (n.d)]. False where a ray is
// parallel to the plane or a point is not finite (an infinite footprint).
bool camera_offset_points(const Camera& cam, const Ray& r, const Vec3& p, const Vec3& n, Vec3& px, Vec3& py);

// The change of the texture coordinates of the hit's triangle for a displacement dp within its plane:
// the triangle's affine interpolation of its corners' uv extended over its plane, dst = db1 (uv1 - uv0)
// + db2 (uv2 - uv0) with db1, db2 solving dp = db1 (P1 - P0) + db2 (P2 - P0) in least squares
// [Ericson 2005, "Real-Time Collision Detection", sec. 3.4]. For a mesh (or an instance of one) with
// texture coordinates; (0, 0) without.
Vec2 mesh_st_delta(const Scene& s, const SurfaceHit& hit, const Vec3& dp);

// The difference of two sphere texture coordinates, s taken across its seam (into [-1/2, 1/2]).
Vec2 sphere_st_difference(Vec2 a, Vec2 b);

// The footprint of camera ray r's hit on sphere sp with texture coordinates st: sphere_st at the offset
// points' directions from its centre, less st (also for the local models' tessellated spheres, which
// take the exact sphere's texture coordinates).
TexFootprint sphere_footprint(const Camera& cam, const Ray& r, const SurfaceHit& hit, const Sphere& sp, Vec2 st);

// The footprint of the hit of camera ray r whose texture coordinates are st (hit_st): meshes by
// mesh_st_delta, spheres by sphere_footprint. Where the footprint is infinite (camera_offset_points
// false): kHugeFootprint on both axes, the coarsest level.
TexFootprint camera_footprint(const Scene& s, const SurfaceHit& hit, const Ray& r, Vec2 st);

}  // namespace rendeq
