#pragma once
// An environment map: a lat-long (equirectangular) RGB image as the radiance arriving from every
// direction at infinity, sampled by luminance x sin(theta) (docs/lights.md, "Environment maps").
//
// Orientation, in the map's own frame (the world frame unless "rotate" turns it, world = R local):
// the top row faces +Y, the bottom row -Y; the image centre faces -Z; u (the column, left to right)
// increases with phi = atan2(x, -z), so u = 0.25 faces -X, u = 0.5 -Z, u = 0.75 +X and the left and
// right edges +Z. A camera at the centre looking along -Z with up +Y sees the image as drawn.
// Texel (i, j) (j = 0 the top row) covers u in [i/W, (i+1)/W], v in [j/H, (j+1)/H], with
// theta = pi v, phi = 2 pi (u - 1/2). Lookup: nearest texel (piecewise constant, the same function
// the sampling distribution is built from).
#include <string>
#include "rendeq/film/image.hpp"
#include "rendeq/math/piecewise.hpp"

namespace rendeq {

class EnvironmentMap {
 public:
  // `to_world`: the rotation from the map's frame to the world's; `scale` multiplies every texel.
  EnvironmentMap(Image image, float scale, const glm::mat3& to_world, std::string file);

  // Radiance arriving along -w, i.e. seen looking in the unit world direction w.
  Color radiance(const Vec3& w) const;
  // A unit world direction w by the map's distribution, its radiance and solid-angle density; false
  // when the map is black or the sample falls on a pole (sin theta = 0).
  bool sample(Vec2 u, Vec3& w, Color& L, float& pdf) const;
  // The solid-angle density of sample() at w: pdf_uv / (2 pi^2 sin theta) [pbrt-v4, sec. 12.5.2].
  float pdf(const Vec3& w) const;

  // The mean radiance over the sphere of directions (each texel weighted by its solid angle), times
  // scale: the light's power per area (light selection) and the local models' ambient l_a.
  Color mean() const { return mean_; }
  const std::string& file() const { return file_; }
  int width() const { return image_.width; }
  int height() const { return image_.height; }
  double build_seconds() const { return build_seconds_; }

  // The map's (u, v) of a unit direction in its own frame, and back.
  static Vec2 direction_to_uv(const Vec3& local);
  static Vec3 uv_to_direction(Vec2 uv);

 private:
  void texel_of(const Vec2& uv, int& col, int& row) const;
  Image image_;  // scaled
  glm::mat3 to_world_, to_local_;
  PiecewiseConstant2D dist_;
  Color mean_{0.f};
  std::string file_;
  double build_seconds_ = 0.0;
};

}  // namespace rendeq
