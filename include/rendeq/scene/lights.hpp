#pragma once
// Sampling lights from a shading point (next-event estimation) and the matching densities for MIS.
#include "rendeq/scene/intersect.hpp"

namespace rendeq {

struct LightSample {
  Vec3 wi{0.f};      // unit direction from the shading point to the light
  Color Li{0.f};     // incident radiance (delta lights: irradiance-like I/d^2 or E)
  float pdf = 0.f;   // solid-angle density of wi given this light (1 for delta lights)
  bool delta = false;
  bool infinite = false;  // directional/environment: the shadow ray runs to infinity
  Vec3 p{0.f}, p_err{0.f}, n{0.f};  // the point on the light, its error bound and normal
};

// Samples light `li` as seen from p_ref; false when it cannot contribute.
bool sample_light(const Scene& s, int li, const Vec3& p_ref, Vec2 u, LightSample& ls);

// Solid-angle density with which sample_light(li, p_ref) produces the direction to the point
// `hit` on the light, hit at distance `dist` along unit direction `wi` (not including the pmf).
float light_pdf(const Scene& s, int li, const Vec3& p_ref, const Vec3& wi, float dist, const Vec3& n_light);

// The environment's radiance seen looking along the unit direction w (0 without an environment): the
// constant one's, or its map's (docs/lights.md, "Environment maps"). light_pdf of the environment
// needs only wi (dist and n_light are unused).
Color environment_radiance(const Scene& s, const Vec3& w);

// The light on triangle (a, b, c), front face counter-clockwise; false if it has no area.
bool make_triangle_light(const Vec3& a, const Vec3& b, const Vec3& c, const Emission& em, Light& l);

// One kQuad light for the quad (v0, v1, v2, v3) (triangles (v0,v1,v2), (v0,v2,v3)) when it is a
// rectangle: edges v1 - v0 and v3 - v0 orthogonal and v2 = v1 + v3 - v0 (so planar), both to a
// relative kRectangleTol of the edge lengths; false otherwise (it is then two triangle lights).
inline constexpr double kRectangleTol = 1e-5;
bool make_quad_light(const Vec3 (&v)[4], const Emission& em, Light& l);

// The solid angle (sr) a triangle or quad light subtends at p_ref.
double light_solid_angle(const Light& l, const Vec3& p_ref);

// Where sampling a triangle or quad light uniformly in solid angle pays (docs/path-tracer.md, "Light
// sampling"), by a rule of a few float operations: the point is near the light (closer to its
// centroid c than kNearRadii times the light's radius about c), or the light's first-order solid
// angle A |cos theta_c| / d_c^2 [Veach 1997, eq. 8.10] is at least kSolidAngleRule. Elsewhere the
// light looks small and every point of it is at least d_c / 2 away, so area sampling's density
// d^2 / (A |cos|) varies little and boundedly over it, and the exact warps cost more than the variance
// they save (measured: docs/path-tracer.md). The near test keeps points beside a light, where
// its first-order solid angle is small but area sampling has 1/d^2 spikes, on solid angle.
inline constexpr float kSolidAngleRule = 0.1f;
inline constexpr float kNearRadii = 2.f;
float approx_solid_angle(const Light& l, const Vec3& p_ref);
bool solid_angle_pays(const Light& l, const Vec3& p_ref);
// The rule of sample_light and light_pdf at p_ref: the solid angle when the light is sampled
// uniformly in it (solid_angle_pays, and spherical::use_solid_angle of the exact one), else 0 (by area).
double sampled_solid_angle(const Light& l, const Vec3& p_ref);

// The centroid of a triangle or quad light.
DVec3 light_centroid(const Light& l);

// Radiance an area light emits from a point with geometric normal ng towards direction w.
inline Color area_emission(const Light& l, const Vec3& ng, const Vec3& w) {
  float c = glm::dot(ng, w);
  return (c > 0.f || (l.two_sided && c < 0.f)) ? l.value : Color(0.f);
}

}  // namespace rendeq
