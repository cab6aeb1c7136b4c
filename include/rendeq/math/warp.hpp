#pragma once
// Sampling warps from the unit square to directions and points, with their densities.
#include "rendeq/math/vec.hpp"

namespace rendeq::warp {

// (cos x, sin x) for |x| <= pi/4 by the single-precision minimax polynomials of the Cephes library
// [Moshier, Cephes Math Library, sinf.c / cosf.c]: within 2 ulp there, no call, the same bits on every CPU.
inline Vec2 cos_sin_quarter(float x) {
  const float z = x * x;
  const float s = ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * x + x;
  const float c = (((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z) - 0.5f * z + 1.f;
  return Vec2(c, s);
}

// Cosine-weighted hemisphere via Malley's method on a concentric disk [pbrt-v4, sec. A.5.3]; the
// angle pi/2 - x of the second wedge as (sin x, cos x).
inline Vec2 concentric_disk(Vec2 u) {
  Vec2 o = 2.f * u - Vec2(1.f);
  if (o.x == 0.f && o.y == 0.f) return Vec2(0.f);
  if (std::fabs(o.x) > std::fabs(o.y)) return o.x * cos_sin_quarter((kPi / 4.f) * (o.y / o.x));
  const Vec2 cs = cos_sin_quarter((kPi / 4.f) * (o.x / o.y));
  return o.y * Vec2(cs.y, cs.x);
}
inline Vec3 cosine_hemisphere(Vec2 u) {
  Vec2 d = concentric_disk(u);
  return Vec3(d.x, d.y, safe_sqrt(1.f - d.x * d.x - d.y * d.y));
}
inline float cosine_hemisphere_pdf(float cos_theta) { return cos_theta > 0.f ? cos_theta * kInvPi : 0.f; }

// Uniform sphere [pbrt-v4, sec. A.5.2].
inline Vec3 uniform_sphere(Vec2 u) {
  float z = 1.f - 2.f * u.x;
  float r = safe_sqrt(1.f - z * z);
  float phi = 2.f * kPi * u.y;
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}
inline constexpr float uniform_sphere_pdf() { return kInv4Pi; }

// Uniform cone of directions around +z with cos(theta) >= cos_max [pbrt-v4, sec. A.5.4].
// one_minus_cos_max is passed separately so that tiny cones keep their precision.
inline Vec3 uniform_cone(Vec2 u, float one_minus_cos_max) {
  float one_minus_cos = u.x * one_minus_cos_max;
  float cos_t = 1.f - one_minus_cos;
  float sin_t = safe_sqrt(one_minus_cos * (2.f - one_minus_cos));
  float phi = 2.f * kPi * u.y;
  return Vec3(sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t);
}
inline float uniform_cone_pdf(float one_minus_cos_max) { return 1.f / (2.f * kPi * one_minus_cos_max); }

// Uniform point on a triangle, barycentrics (b0, b1) [Heitz 2019, "A Low-Distortion Map Between
// Triangle and Square", as used in pbrt-v4 sec. A.5.5].
inline Vec2 uniform_triangle(Vec2 u) {
  float b0, b1;
  if (u.x < u.y) {
    b0 = u.x / 2.f;
    b1 = u.y - b0;
  } else {
    b1 = u.y / 2.f;
    b0 = u.x - b1;
  }
  return Vec2(b0, b1);
}

// A lobe of cos^n(alpha) around +z, sampled with pdf (n+1)/(2pi) cos^n(alpha)
// [Lafortune & Willems 1994, sec. 4]. 1 - cos(alpha) is computed as -expm1(log(u)/(n+1)) so that
// exponents up to 1e6 keep directions distinct from the axis in single precision.
inline Vec3 power_cosine(Vec2 u, float n) {
  double one_minus_cos = -std::expm1(std::log(std::max(double(u.x), 1e-300)) / (double(n) + 1.0));
  double cos_a = 1.0 - one_minus_cos;
  double sin_a = std::sqrt(std::max(0.0, one_minus_cos * (2.0 - one_minus_cos)));
  double phi = 2.0 * M_PI * double(u.y);
  return Vec3(float(sin_a * std::cos(phi)), float(sin_a * std::sin(phi)), float(cos_a));
}
// cos^n(alpha) from one_minus_cos = 1 - cos(alpha), stable for large n and small angles.
inline float pow_cos_from_one_minus(double one_minus_cos, float n) {
  if (one_minus_cos >= 1.0) return 0.f;
  return float(std::exp(double(n) * std::log1p(-one_minus_cos)));
}
// 1 - (a.b) for unit vectors, computed as |a-b|^2/2 (exact near a == b, where 1 - a.b cancels).
inline double one_minus_dot(const Vec3& a, const Vec3& b) {
  double dx = double(a.x) - b.x, dy = double(a.y) - b.y, dz = double(a.z) - b.z;
  return 0.5 * (dx * dx + dy * dy + dz * dz);
}
inline float power_cosine_pdf(double one_minus_cos, float n) {
  return float((double(n) + 1.0) * (0.5 / M_PI)) * pow_cos_from_one_minus(one_minus_cos, n);
}

// Power heuristic with beta = 2 [Veach 1997, sec. 9.2.4, eq. 9.12].
inline float power_heuristic(float pa, float pb) {
  if (std::isinf(pa)) return 1.f;
  float a = pa * pa, b = pb * pb;
  return a + b > 0.f ? a / (a + b) : 0.f;
}

}  // namespace rendeq::warp
