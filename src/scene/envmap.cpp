// The lat-long environment map (include/rendeq/scene/envmap.hpp).
#include "rendeq/scene/envmap.hpp"
#include <algorithm>
#include <chrono>

namespace rendeq {

namespace {
constexpr double kPiD = 3.14159265358979323846;
}

Vec2 EnvironmentMap::direction_to_uv(const Vec3& d) {
  // theta from +Y, phi = atan2(x, -z): the inverse of uv_to_direction [pbrt-v4, sec. 3.8.2, spherical coordinates].
  const float theta = std::acos(std::clamp(d.y, -1.f, 1.f));
  const float phi = std::atan2(d.x, -d.z);
  float u = 0.5f + phi * kInv2Pi;
  u = u < 0.f ? 0.f : u >= 1.f ? 0.f : u;  // phi = +-pi both map to the seam
  return Vec2(u, std::clamp(theta * kInvPi, 0.f, 1.f));
}

Vec3 EnvironmentMap::uv_to_direction(Vec2 uv) {
  const float theta = kPi * uv.y, phi = 2.f * kPi * (uv.x - 0.5f);
  const float s = std::sin(theta);
  return Vec3(s * std::sin(phi), std::cos(theta), -s * std::cos(phi));
}

EnvironmentMap::EnvironmentMap(Image image, float scale, const glm::mat3& to_world, std::string file)
    : image_(std::move(image)), to_world_(to_world), to_local_(glm::transpose(to_world)), file_(std::move(file)) {
  const auto t0 = std::chrono::steady_clock::now();
  const int W = image_.width, H = image_.height;
  for (Color& c : image_.px) c *= scale;
  // Sampling function: luminance times sin(theta) at the row's centre, the Jacobian of the lat-long
  // map up to 2 pi^2 [pbrt-v4, sec. 12.5.2 (ImageInfiniteLight) and A.5].
  std::vector<double> sin_row(static_cast<std::size_t>(H)), solid_angle_row(static_cast<std::size_t>(H));
  for (int j = 0; j < H; ++j) {
    sin_row[std::size_t(j)] = std::sin(kPiD * (j + 0.5) / H);
    // The exact solid angle of a texel of row j: (2 pi / W) (cos theta_0 - cos theta_1).
    solid_angle_row[std::size_t(j)] = 2.0 * kPiD / W * (std::cos(kPiD * j / H) - std::cos(kPiD * (j + 1) / H));
  }
  dist_ = PiecewiseConstant2D(W, H, [&](int x, int y) { return double(luminance(image_.at(x, y))) * sin_row[std::size_t(y)]; });
  // Mean radiance = (1 / 4 pi) sum_texels L dOmega (the nearest lookup's exact integral).
  glm::dvec3 sum(0.0);
  for (int j = 0; j < H; ++j) {
    glm::dvec3 row(0.0);
    for (int i = 0; i < W; ++i) row += glm::dvec3(image_.at(i, j));
    sum += row * solid_angle_row[std::size_t(j)];
  }
  mean_ = Color(sum / (4.0 * kPiD));
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void EnvironmentMap::texel_of(const Vec2& uv, int& col, int& row) const {
  col = std::min(int(uv.x * float(image_.width)), image_.width - 1);
  row = std::min(int(uv.y * float(image_.height)), image_.height - 1);
}

Color EnvironmentMap::radiance(const Vec3& w) const {
  int col, row;
  texel_of(direction_to_uv(to_local_ * w), col, row);
  return image_.at(col, row);
}

bool EnvironmentMap::sample(Vec2 u, Vec3& w, Color& L, float& pdf) const {
  Vec2 uv;
  float pdf_uv;
  int col, row;
  if (!dist_.sample(u, uv, pdf_uv, col, row)) return false;
  const float sin_theta = std::sin(kPi * uv.y);
  if (!(sin_theta > 0.f)) return false;
  // p(w) = p(u, v) / (2 pi^2 sin theta) [pbrt-v4, sec. 12.5.2].
  pdf = pdf_uv / (2.f * kPi * kPi * sin_theta);
  w = glm::normalize(to_world_ * uv_to_direction(uv));
  L = image_.at(col, row);
  return pdf > 0.f && std::isfinite(pdf);
}

float EnvironmentMap::pdf(const Vec3& w) const {
  const Vec3 d = to_local_ * w;
  const float sin_theta = std::sqrt(std::max(0.f, d.x * d.x + d.z * d.z));
  if (!(sin_theta > 0.f)) return 0.f;
  int col, row;
  texel_of(direction_to_uv(d), col, row);
  const float p = dist_.pdf(col, row) / (2.f * kPi * kPi * sin_theta);
  return std::isfinite(p) ? p : 0.f;
}

}  // namespace rendeq
