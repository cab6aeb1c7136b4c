#pragma once
// Orthonormal shading frame: z is the normal; local directions have z = cos(theta).
#include <cmath>
#include "rendeq/math/vec.hpp"

namespace rendeq {

struct Frame {
  Vec3 x, y, z;

  // Branchless orthonormal basis from a unit vector [Duff et al. 2017, "Building an Orthonormal
  // Basis, Revisited", JCGT 6(1), listing 3].
  static Frame from_z(const Vec3& n) {
    float sign = std::copysign(1.f, n.z);
    float a = -1.f / (sign + n.z);
    float b = n.x * n.y * a;
    return Frame{Vec3(1.f + sign * n.x * n.x * a, sign * b, -sign * n.x),
                 Vec3(b, sign + n.y * n.y * a, -n.y), n};
  }
  // The frame with z = n and x along the tangent t projected onto the plane of n (Gram-Schmidt), so
  // that a tangent-space quantity (an anisotropic lobe's axes, a texture's u) keeps its direction
  // over a surface [pbrt-v4, sec. 3.8.3 and 10.1.1: the shading frame from n and dp/du]. Without a
  // usable tangent (zero, not finite, or within ~1e-3 rad of n) it is from_z(n).
  static Frame from_z_tangent(const Vec3& n, const Vec3& t) {
    const Vec3 tp = t - glm::dot(n, t) * n;
    const float len2 = glm::dot(tp, tp), t2 = glm::dot(t, t);
    if (!(len2 > 1e-6f * t2) || !std::isfinite(len2)) return from_z(n);
    const Vec3 x = tp / std::sqrt(len2);
    return Frame{x, glm::cross(n, x), n};
  }
  Vec3 to_local(const Vec3& v) const { return Vec3(glm::dot(v, x), glm::dot(v, y), glm::dot(v, z)); }
  Vec3 to_world(const Vec3& v) const { return v.x * x + v.y * y + v.z * z; }
};

}  // namespace rendeq
