#pragma once
// Spherical geometry for sampling area lights by solid angle: the solid angle a triangle or a
// rectangle subtends at a point, and uniform maps from the unit square onto those solid angles.
// Everything is in double precision and relative to the reference point (the origin here): the
// formulas take differences of nearly equal angles when the solid angle is small.
#include <algorithm>
#include "rendeq/math/vec.hpp"

namespace rendeq::spherical {

using DVec2 = glm::dvec2;

inline constexpr double kPiD = 3.14159265358979323846;

// Solid angles below kMinSolidAngle or above kMaxSolidAngle (sr) are sampled by area instead: the
// thresholds of pbrt-v4's Triangle::Sample [pbrt-v4, sec. 6.5.4, MinSphericalSampleArea/MaxSphericalSampleArea].
inline constexpr double kMinSolidAngle = 3e-4;
inline constexpr double kMaxSolidAngle = 6.22;
inline bool use_solid_angle(double omega) { return omega >= kMinSolidAngle && omega <= kMaxSolidAngle; }

// The triple product [a b c] of a triangle's vertices relative to the viewpoint, as a.(e1 x e2) with
// its edges e1 = b - a, e2 = c - a: no cancellation for distant triangles, as a.(b x c) would have.
inline double triple_product(const DVec3& a, const DVec3& e1, const DVec3& e2) {
  return glm::dot(a, glm::cross(e1, e2));
}

// Solid angle of the triangle with vertices a, b, c relative to the viewpoint, triple = [a b c]:
// tan(omega/2) = [a b c] / (|a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|)
// [Van Oosterom & Strackee 1983, "The Solid Angle of a Plane Triangle", IEEE TBME 30(2)].
inline double triangle_solid_angle(const DVec3& a, const DVec3& b, const DVec3& c, double triple) {
  double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
  double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
  double omega = 2.0 * std::atan2(std::fabs(triple), den);  // den < 0: over a hemisphere; atan2 keeps it
  return std::isfinite(omega) ? omega : 0.0;
}

// A spherical triangle ready for sampling: unit vertex directions, the angle at A and the area.
struct Triangle {
  DVec3 A{0.0}, B{0.0}, C{0.0};
  DVec3 tC{0.0};  // unit tangent at A towards C (the great circle A-C)
  double cos_alpha = 1.0, sin_alpha = 0.0, cos_c = 1.0, area = 0.0;
};

// false if the triangle is degenerate as seen from the origin. `area` is its solid angle (from
// triangle_solid_angle, so that sampler and pdf agree on it); `triple` is a.(e1 x e2).
inline bool make_triangle(const DVec3& a, const DVec3& b, const DVec3& c, double triple, double area,
                          Triangle& t) {
  double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
  if (!(la > 0.0 && lb > 0.0 && lc > 0.0) || !(area > 0.0)) return false;
  t.A = a / la, t.B = b / lb, t.C = c / lc;
  // Tangents at A towards B and C: X - (X.A) A, from X - A so that small triangles keep precision.
  DVec3 dB = t.B - t.A, dC = t.C - t.A;
  DVec3 tB = dB - glm::dot(dB, t.A) * t.A, tC = dC - glm::dot(dC, t.A) * t.A;
  double lB = glm::length(tB), lC = glm::length(tC);
  if (!(lB > 0.0 && lC > 0.0)) return false;
  t.tC = tC / lC;
  // The angle at A is the angle between the normals A x B and A x C of the great circles through A
  // [pbrt-v4, sec. 6.5.4]: (A x B).(A x C) = tB.tC (Binet-Cauchy), |(A x B) x (A x C)| = |[A B C]|.
  double sin_part = std::fabs(triple) / (la * lb * lc), cos_part = glm::dot(tB, tC);
  double r = std::hypot(sin_part, cos_part);
  if (!(r > 0.0)) return false;
  t.cos_alpha = cos_part / r, t.sin_alpha = sin_part / r;
  t.cos_c = glm::dot(t.A, t.B);
  t.area = area;
  return t.sin_alpha > 0.0;
}

// Uniform direction in the spherical triangle from u in [0,1)^2: u.x picks the sub-triangle
// A B C' of area u.x * area (C' on the arc A-C), u.y the point on the arc B-C' by its cosine
// [Arvo 1995, "Stratified Sampling of Spherical Triangles", SIGGRAPH; pbrt-v4, sec. 6.5.4].
inline DVec3 sample_triangle(const Triangle& t, Vec2 u) {
  double area_hat = double(u.x) * t.area;
  // s, c = sin, cos(area_hat - alpha) by the angle-difference formulas.
  double sa = std::sin(area_hat), ca = std::cos(area_hat);
  double s = sa * t.cos_alpha - ca * t.sin_alpha, c = ca * t.cos_alpha + sa * t.sin_alpha;
  double uu = c - t.cos_alpha, vv = s + t.sin_alpha * t.cos_c;
  // q = cos of the arc A-C' [Arvo 1995, the sampling algorithm's expression for q].
  double num = (vv * c - uu * s) * t.cos_alpha - vv, den = (vv * s + uu * c) * t.sin_alpha;
  double q = den != 0.0 ? num / den : 1.0;
  q = std::isfinite(q) ? std::clamp(q, -1.0, 1.0) : 1.0;
  DVec3 Cp = q * t.A + std::sqrt(std::max(0.0, (1.0 - q) * (1.0 + q))) * t.tC;
  // z = cos of the arc B-P, uniform in [C'.B, 1]; 1 - C'.B = |C' - B|^2 / 2 keeps short arcs exact.
  DVec3 dB = Cp - t.B;
  double one_minus_z = double(u.y) * 0.5 * glm::dot(dB, dB);
  DVec3 tan = dB - glm::dot(dB, t.B) * t.B;  // tangent at B towards C'
  double lt = glm::length(tan);
  if (!(lt > 0.0)) return t.B;
  double sin_t = std::sqrt(std::max(0.0, one_minus_z * (2.0 - one_minus_z)));
  return (1.0 - one_minus_z) * t.B + sin_t * (tan / lt);
}

// A rectangle seen from the origin, in the frame of its edges: corner (x0, y0, z0), opposite corner
// (x1, y1, z0), z0 < 0 (the frame's z is flipped to point away from the origin's side)
// [Urena, Fajardo & King 2013, "An Area-Preserving Parametrization for Spherical Rectangles", EGSR].
struct Rectangle {
  double x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0;
  double b0 = 0, b1 = 0, k = 0, area = 0;
};

// Solid angle of the rectangle with corner a (relative to the viewpoint) and edges e0, e1, as its
// triangles (a, a+e0, a+e0+e1) and (a, a+e0+e1, a+e1) [Van Oosterom & Strackee 1983], whose triple
// products are both a.(e0 x e1): stable at any distance, where sum(gamma_i) - 2 pi cancels.
inline double rectangle_solid_angle(const DVec3& a, const DVec3& e0, const DVec3& e1) {
  double triple = triple_product(a, e0, e1);
  DVec3 b = a + e0, c = b + e1, d = a + e1;
  return triangle_solid_angle(a, b, c, triple) + triangle_solid_angle(a, c, d, triple);
}

// d: corner relative to the origin; ex, ey: unit edge directions (orthogonal); ez = ex x ey;
// lx, ly: edge lengths; area: its solid angle (rectangle_solid_angle, so that sampler and pdf agree).
inline Rectangle make_rectangle(const DVec3& d, const DVec3& ex, const DVec3& ey, const DVec3& ez, double lx,
                                double ly, double area) {
  Rectangle r;
  r.x0 = glm::dot(d, ex), r.y0 = glm::dot(d, ey), r.z0 = -std::fabs(glm::dot(d, ez));
  r.x1 = r.x0 + lx, r.y1 = r.y0 + ly;
  double z0 = r.z0, z2 = z0 * z0;
  if (!(z0 < 0.0)) return r;  // in the plane: no solid angle
  // The interior angles gamma_2, gamma_3 between the planes through the origin and the edges; with
  // the edge normals n_i in closed form [Urena et al. 2013], angle(-n2, n3) = atan2(|z0| |v01|, x0 y1)
  // and angle(-n3, n0) = atan2(|z0| |v00|, -x0 y0). The solid angle is sum(gamma_i) - 2 pi (Girard).
  auto len = [&](double x, double y) { return std::sqrt(x * x + y * y + z2); };
  double az = std::fabs(z0);
  double g2 = std::atan2(az * len(r.x0, r.y1), r.x0 * r.y1);
  double g3 = std::atan2(az * len(r.x0, r.y0), -r.x0 * r.y0);
  // n0.z and n2.z [Urena et al. 2013].
  r.b0 = -r.y0 / std::sqrt(r.y0 * r.y0 + z2);
  r.b1 = r.y1 / std::sqrt(r.y1 * r.y1 + z2);
  r.k = 2.0 * kPiD - g2 - g3;
  r.area = area;
  return r;
}

// Uniform point (x, y) of the rectangle's plane z = z0 in its solid angle, from u in [0,1)^2: u.x
// fixes the sub-rectangle's area, hence x, u.y the height y by h = y / sqrt(x^2 + y^2 + z0^2)
// [Urena et al. 2013, the sampling algorithm; pbrt-v4's SampleSphericalRectangle].
inline DVec2 sample_rectangle(const Rectangle& r, Vec2 u) {
  double au = double(u.x) * r.area + r.k;
  double sa = std::sin(au), ca = std::cos(au);
  double fu = (ca * r.b0 - r.b1) / sa;
  double cu = std::copysign(1.0, fu) / std::sqrt(fu * fu + r.b0 * r.b0);  // fu = +-inf gives cu = 0
  if (!std::isfinite(cu)) cu = 0.0;
  cu = std::clamp(cu, -1.0 + 1e-15, 1.0 - 1e-15);
  double xu = std::clamp(-(cu * r.z0) / std::sqrt((1.0 - cu) * (1.0 + cu)), r.x0, r.x1);
  double dd = std::sqrt(xu * xu + r.z0 * r.z0);
  double h0 = r.y0 / std::sqrt(dd * dd + r.y0 * r.y0), h1 = r.y1 / std::sqrt(dd * dd + r.y1 * r.y1);
  double hv = h0 + double(u.y) * (h1 - h0), hv2 = hv * hv;
  double yv = hv2 < 1.0 ? hv * dd / std::sqrt(1.0 - hv2) : r.y1;
  return DVec2(xu, std::isfinite(yv) ? std::clamp(yv, r.y0, r.y1) : r.y1);
}

}  // namespace rendeq::spherical
