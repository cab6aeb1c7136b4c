#pragma once
// Vector and colour types used throughout rendeq (GLM, single precision).
#include <glm/glm.hpp>
#include <cmath>
#include <limits>

namespace rendeq {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using DVec3 = glm::dvec3;
using Color = glm::vec3;  // linear Rec.709 RGB

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 0.31830988618379067154f;
inline constexpr float kInv2Pi = 0.15915494309189533577f;
inline constexpr float kInv4Pi = 0.07957747154594766788f;
inline constexpr float kInf = std::numeric_limits<float>::infinity();

// Rec.709 luminance weights [ITU-R BT.709-6, item 3.3].
inline float luminance(const Color& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }
inline float max_component(const Color& c) {
  float m = c.x > c.y ? c.x : c.y;
  return m > c.z ? m : c.z;
}
inline bool is_black(const Color& c) { return c.x == 0.f && c.y == 0.f && c.z == 0.f; }
inline bool is_finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
inline float safe_sqrt(float x) { return std::sqrt(std::fmax(0.f, x)); }

// Mirror reflection of w about the unit normal n: 2(n.w)n - w [pbrt-v4, sec. 9.4].
inline Vec3 reflect(const Vec3& w, const Vec3& n) { return 2.f * glm::dot(n, w) * n - w; }

}  // namespace rendeq
