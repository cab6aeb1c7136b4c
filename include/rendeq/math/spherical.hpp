#pragma once
// Spherical geometry for sampling area lights by solid angle: the solid angle a triangle or a
// rectangle subtends at a point, and uniform maps from the unit square onto those solid angles.
// Everything is in double precision and relative to the reference point (the origin here): the
// formulas take differences of nearly equal angles when the solid angle is small.
#include <algorithm>
#include "rendeq/math/vec.hpp"

namespace rendeq::spherical {

using DVec2 = glm::dvec2;

// Solid angles below kMinSolidAngle or above kMaxSolidAngle (sr) are sampled by area instead: the
// thresholds of pbrt-v4's Triangle::Sample [pbrt-v4, sec. 6.5.4, MinSphericalSampleArea/MaxSphericalSampleArea].
inline constexpr double kMinSolidAngle = 3e-4;
inline constexpr double kMaxSolidAngle = 6.22;
inline bool use_solid_angle(double omega) { return omega >= kMinSolidAngle && omega <= kMaxSolidAngle; }

// 2 atan2(y, x) for y >= 0, through atan (half the cost of atan2 in glibc): in [0, 2 pi], 0 for NaN.
inline double twice_atan2(double y, double x) {
  constexpr double kPi = 3.14159265358979323846;
  if (x > 0.0) return 2.0 * std::atan(y / x);
  if (x < 0.0) return 2.0 * (kPi - std::atan(y / -x));
  return x == 0.0 && y > 0.0 ? kPi : 0.0;
}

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
  double omega = twice_atan2(std::fabs(triple), den);  // den < 0: over a hemisphere, kept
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
  t.A = a * (1.0 / la), t.B = b * (1.0 / lb), t.C = c * (1.0 / lc);
  // Tangents at A towards B and C: X - (X.A) A, from X - A so that small triangles keep precision.
  DVec3 dB = t.B - t.A, dC = t.C - t.A;
  DVec3 tB = dB - glm::dot(dB, t.A) * t.A, tC = dC - glm::dot(dC, t.A) * t.A;
  double lB = glm::length(tB), lC = glm::length(tC);
  if (!(lB > 0.0 && lC > 0.0)) return false;
  t.tC = tC * (1.0 / lC);
  // The angle at A is the angle between the normals A x B and A x C of the great circles through A
  // [pbrt-v4, sec. 6.5.4]: (A x B).(A x C) = tB.tC (Binet-Cauchy), |(A x B) x (A x C)| = |[A B C]|.
  double sin_part = std::fabs(triple) / (la * lb * lc), cos_part = glm::dot(tB, tC);
  double r = std::sqrt(sin_part * sin_part + cos_part * cos_part);
  if (!(r > 0.0)) return false;
  t.cos_alpha = cos_part * (1.0 / r), t.sin_alpha = sin_part * (1.0 / r);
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
  return (1.0 - one_minus_z) * t.B + (sin_t / lt) * tan;
}

// A rectangle seen from the origin, in the frame of its edges: corners (x0|x1, y0|y1, z0), z0 <= 0
// (the frame's z flipped to point away from the origin's side), their distances l00 = |(x0, y0, z0)|,
// l10, l11, l01; then (make_rectangle) the constants of the sampling algorithm
// [Urena, Fajardo & King 2013, "An Area-Preserving Parametrization for Spherical Rectangles", EGSR].
struct Rectangle {
  double x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0;
  double l00 = 0, l10 = 0, l11 = 0, l01 = 0;
  double b0 = 0, b1 = 0, one_minus_b0_sq = 0, area = 0;
  double cos_k = 1, sin_k = 0;  // k = 2 pi - gamma_2 - gamma_3
};

// The rectangle with corner d (relative to the origin), unit edge directions ex, ey and ez = ex x ey,
// edge lengths lx, ly.
inline Rectangle rectangle_in_frame(const DVec3& d, const DVec3& ex, const DVec3& ey, const DVec3& ez, double lx,
                                    double ly) {
  Rectangle r;
  r.x0 = glm::dot(d, ex), r.y0 = glm::dot(d, ey), r.z0 = -std::fabs(glm::dot(d, ez));
  r.x1 = r.x0 + lx, r.y1 = r.y0 + ly;
  const double z2 = r.z0 * r.z0, xx0 = r.x0 * r.x0, xx1 = r.x1 * r.x1, yy0 = r.y0 * r.y0, yy1 = r.y1 * r.y1;
  r.l00 = std::sqrt(xx0 + yy0 + z2), r.l10 = std::sqrt(xx1 + yy0 + z2);
  r.l11 = std::sqrt(xx1 + yy1 + z2), r.l01 = std::sqrt(xx0 + yy1 + z2);
  return r;
}

// Its solid angle as its triangles (v00, v10, v11) and (v00, v11, v01) [Van Oosterom & Strackee
// 1983], both of triple product |z0| lx ly: stable at any distance (where sum(gamma_i) - 2 pi
// cancels). The two half-angles atan2(N, D1), atan2(N, D2) are summed by the tangent addition
// formula: one atan2 (the sum is at most pi, the rectangle lying in a hemisphere).
inline double solid_angle(const Rectangle& r) {
  const double z2 = r.z0 * r.z0, n = std::fabs(r.z0) * (r.x1 - r.x0) * (r.y1 - r.y0);
  const double ab = r.x0 * r.x1 + r.y0 * r.y0 + z2, ac = r.x0 * r.x1 + r.y0 * r.y1 + z2;
  const double bc = r.x1 * r.x1 + r.y0 * r.y1 + z2, ad = r.x0 * r.x0 + r.y0 * r.y1 + z2;
  const double cd = r.x0 * r.x1 + r.y1 * r.y1 + z2;
  const double d1 = r.l00 * r.l10 * r.l11 + ab * r.l11 + ac * r.l10 + bc * r.l00;
  const double d2 = r.l00 * r.l11 * r.l01 + ac * r.l01 + ad * r.l11 + cd * r.l00;
  const double omega = twice_atan2(n * (d1 + d2), d1 * d2 - n * n);
  return std::isfinite(omega) ? omega : 0.0;
}

// Prepares r for sample_rectangle; area: its solid angle (solid_angle(r), so that sampler and pdf agree).
inline void make_rectangle(Rectangle& r, double area) {
  const double x0 = r.x0, y0 = r.y0, y1 = r.y1, z2 = r.z0 * r.z0, az = std::fabs(r.z0);
  r.area = area;
  if (!(az > 0.0)) return;  // in the plane: no solid angle
  // The interior angles gamma_2 = angle(-n2, n3), gamma_3 = angle(-n3, n0) at the corners (x0, y1),
  // (x0, y0), with the edge normals n_i in closed form [Urena et al. 2013]:
  // (cos, sin) gamma_2 = (x0 y1, |z0| l01) / (q_x0 q_y1), gamma_3 = (-x0 y0, |z0| l00) / (q_x0 q_y0),
  // q_x0 = sqrt(x0^2 + z0^2) etc.; k = 2 pi - gamma_2 - gamma_3 by the angle-addition formulas.
  const double iqy0 = 1.0 / std::sqrt(y0 * y0 + z2), iqy1 = 1.0 / std::sqrt(y1 * y1 + z2);
  const double inv = iqy0 * iqy1 / (x0 * x0 + z2);
  r.cos_k = (-x0 * x0 * y0 * y1 - z2 * r.l00 * r.l01) * inv;
  r.sin_k = az * x0 * (y0 * r.l01 - y1 * r.l00) * inv;
  // n0.z and n2.z [Urena et al. 2013]; 1 - b0^2 without cancellation.
  r.b0 = -y0 * iqy0, r.b1 = y1 * iqy1;
  r.one_minus_b0_sq = z2 * iqy0 * iqy0;
}

// Uniform point (x, y) of the rectangle's plane z = z0 in its solid angle, from u in [0,1)^2: u.x
// fixes the sub-rectangle's area, hence x, u.y the height y by h = y / sqrt(x^2 + y^2 + z0^2)
// [Urena et al. 2013, the sampling algorithm; pbrt-v4's SampleSphericalRectangle].
inline DVec2 sample_rectangle(const Rectangle& r, Vec2 u) {
  // au = u.x area + k, its sine and cosine by the angle-addition formulas.
  const double t = double(u.x) * r.area, st = std::sin(t), ct = std::cos(t);
  const double sa = st * r.cos_k + ct * r.sin_k, ca = ct * r.cos_k - st * r.sin_k;
  // xu = -cu z0 / sqrt(1 - cu^2), cu = sign(fu) / sqrt(fu^2 + b0^2), fu = (cos(au) b0 - b1) / sin(au)
  // [Urena et al. 2013], multiplied through by sin(au): xu = -sign(N) sin(au) z0 / sqrt(N^2 -
  // (1 - b0^2) sin^2(au)), N = cos(au) b0 - b1 (no division by sin(au), which vanishes at xu = 0).
  const double n = ca * r.b0 - r.b1, den2 = n * n - r.one_minus_b0_sq * sa * sa;
  const double num = -std::copysign(1.0, n) * sa * r.z0;
  double xu = den2 > 0.0 ? num / std::sqrt(den2) : (num > 0.0 ? r.x1 : num < 0.0 ? r.x0 : 0.0);
  xu = xu >= r.x0 ? std::min(xu, r.x1) : r.x0;  // also NaN -> x0
  // h = y / sqrt(x^2 + y^2 + z0^2) interpolated between the edges y0 and y1, and y from it.
  const double dd2 = xu * xu + r.z0 * r.z0;
  const double h0 = r.y0 / std::sqrt(dd2 + r.y0 * r.y0), h1 = r.y1 / std::sqrt(dd2 + r.y1 * r.y1);
  const double hv = h0 + double(u.y) * (h1 - h0), one_minus_hv2 = (1.0 - hv) * (1.0 + hv);
  double yv = one_minus_hv2 > 0.0 ? hv * std::sqrt(dd2 / one_minus_hv2) : r.y1;
  yv = yv >= r.y0 ? std::min(yv, r.y1) : r.y0;
  return DVec2(xu, yv);
}

}  // namespace rendeq::spherical
