// Mip-mapping (docs/textures.md, "Mip-mapping"): the pyramid's levels (each texel the mean of its
// children, odd sizes by area, down to 1 x 1), the level of detail and the trilinear weights against
// hand-computed cases, a level off by one caught, and the ray-differential footprint of camera hits
// against the analytic one.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include "cli_support.hpp"
#include "rendeq/scene/footprint.hpp"
#include "rendeq/scene/loader.hpp"
#include "rendeq/scene/mipmap.hpp"
#include "rendeq/scene/texcoord.hpp"

using namespace rendeq;
using rendeq::testing::TempDir;

namespace {

// A float image with texel (x, y) = f(x, y), and its pyramid.
template <class F> TextureImage float_image(int w, int h, F f) {
  TextureImage im;
  im.width = w, im.height = h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) im.linear.push_back(f(x, y));
  build_mip_levels(im);
  return im;
}

TextureImage random_image(int w, int h, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> U(0.f, 1.f);
  return float_image(w, h, [&](int, int) { return Color(U(gen), U(gen), U(gen)); });
}

bool close(const Color& a, const Color& b, float tol) { return glm::all(glm::lessThanEqual(glm::abs(a - b), Color(tol))); }

}  // namespace

TEST_CASE("mip pyramid: each texel the mean of its 4 children, odd sizes by area, a 1x1 top", "[texture][mipmap]") {
  const TextureImage im = random_image(8, 4, 1);
  REQUIRE(im.levels() == 4);  // 8x4, 4x2, 2x1, 1x1
  for (int l = 1; l < im.levels(); ++l) {
    const TextureImage &c = im.level(l), &f = im.level(l - 1);
    CHECK(c.width == std::max(1, f.width / 2));
    CHECK(c.height == std::max(1, f.height / 2));
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x) {
        // children along an axis of size > 1: 2x and 2x + 1; an axis already 1 texel wide keeps its one texel
        const int x0 = f.width > 1 ? 2 * x : x, x1 = f.width > 1 ? 2 * x + 1 : x;
        const int y0 = f.height > 1 ? 2 * y : y, y1 = f.height > 1 ? 2 * y + 1 : y;
        const Color mean = 0.25f * (f.at(x0, y0) + f.at(x1, y0) + f.at(x0, y1) + f.at(x1, y1));
        INFO("level " << l << " texel " << x << ", " << y);
        CHECK(close(c.at(x, y), mean, 1e-6f));
      }
  }
  Color all(0.f);
  for (const Color& c : im.linear) all += c;
  CHECK(close(im.level(3).at(0, 0), all / 32.f, 1e-6f));  // the top is the image's mean

  // Odd sizes: 5 x 3 texels of value x + 10 y. Level 1 is 2 x 1; coarse texel 0 covers fine x in
  // [0, 2.5): weights 0.4, 0.4, 0.2, all three rows 1/3 each: 0.4 * 0 + 0.4 * 1 + 0.2 * 2 + 10 = 10.8;
  // texel 1 covers [2.5, 5): 0.2 * 2 + 0.4 * 3 + 0.4 * 4 + 10 = 13.2; level 2 (1 x 1) their mean 12,
  // the image's mean (2 + 10 * 1).
  const TextureImage odd = float_image(5, 3, [](int x, int y) { return Color(float(x + 10 * y)); });
  REQUIRE(odd.levels() == 3);
  CHECK(odd.level(1).width == 2);
  CHECK(odd.level(1).height == 1);
  CHECK(close(odd.level(1).at(0, 0), Color(10.8f), 1e-5f));
  CHECK(close(odd.level(1).at(1, 0), Color(13.2f), 1e-5f));
  CHECK(close(odd.level(2).at(0, 0), Color(12.f), 1e-5f));
  // 1 x 7: 1 x 3 (weights 3/7... of [0, 7/3)), then 1 x 1 = the mean 3 of 0..6.
  const TextureImage tall = float_image(1, 7, [](int, int y) { return Color(float(y)); });
  REQUIRE(tall.levels() == 3);
  CHECK(close(tall.level(1).at(0, 0), Color((0.f + 1.f + 1.f / 3.f * 2.f) / (7.f / 3.f)), 1e-5f));
  CHECK(close(tall.level(2).at(0, 0), Color(3.f), 1e-5f));
  // A 1 x 1 image is its own top.
  CHECK(float_image(1, 1, [](int, int) { return Color(0.5f); }).levels() == 1);
}

TEST_CASE("mip pyramid of an 8-bit image: each level stores the code nearest its mean", "[texture][mipmap]") {
  TextureImage im;
  im.width = 4, im.height = 4;
  for (int c = 0; c < 256; ++c) im.lut[std::size_t(c)] = srgb_to_linear(float(c) / 255.f);
  std::mt19937 gen(2);
  for (int i = 0; i < 48; ++i) im.codes.push_back(std::uint8_t(gen() % 256));
  build_mip_levels(im);
  REQUIRE(im.levels() == 3);
  CHECK(!im.level(1).codes.empty());  // the same 3-byte texels
  CHECK(mip_bytes(im) == 3 * (4 + 1));
  Color mean(0.f);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) mean += im.at(x, y) / 16.f;
  // The top's code is the one nearest the image's mean (level 1 keeps its exact float means for the
  // next level; only the stored texels are rounded to codes).
  for (int c = 0; c < 3; ++c) {
    const float got = std::fabs(im.lut[im.level(2).codes[std::size_t(c)]] - mean[c]);
    for (float v : im.lut) CHECK(got <= std::fabs(v - mean[c]) + 1e-6f);
  }
}

TEST_CASE("trilinear lookup: level of detail and weights against hand-computed cases", "[texture][mipmap]") {
  const TextureImage im = random_image(16, 16, 3);
  REQUIRE(im.levels() == 5);
  const Vec2 st(0.3f, 0.55f);
  const auto wrap = TextureWrap::kRepeat;
  auto level = [&](int l) { return bilinear(im.level(l), st, wrap); };
  auto fp = [](Vec2 dx, Vec2 dy) { return TexFootprint{dx, dy}; };
  // rho = 2 texels: lambda 1, level 1 alone.
  CHECK(mip_lambda(im, fp({2.f / 16, 0}, {0, 1.f / 16})) == Approx(1.0));
  CHECK(close(trilinear(im, st, fp({2.f / 16, 0}, {0, 1.f / 16}), wrap), level(1), 1e-6f));
  // rho = 2^1.25: 0.75 level 1 + 0.25 level 2.
  const float r = std::pow(2.f, 1.25f) / 16;
  const MipBlend b = mip_blend(im, mip_lambda(im, fp({r, 0}, {0, 0})));
  CHECK(b.level == 1);
  CHECK(b.t == Approx(0.25).margin(1e-5));
  CHECK(close(trilinear(im, st, fp({r, 0}, {0, 0}), wrap), 0.75f * level(1) + 0.25f * level(2), 1e-5f));
  // The larger side counts, diagonal lengths too: dy = (3, 4)/16 texels long 5: lambda log2 5.
  CHECK(mip_lambda(im, fp({1.f / 16, 0}, {3.f / 16, 4.f / 16})) == Approx(std::log2(5.0)));
  // A non-square image measures each axis in its own texels: 16 x 4, dt = 1/2 is 2 texels.
  const TextureImage wide = random_image(16, 4, 4);
  CHECK(mip_lambda(wide, fp({0, 0.5f}, {0, 0})) == Approx(1.0));
  // Magnification, a zero and a NaN footprint: level 0; an infinite one: the 1 x 1 top, the mean.
  CHECK(close(trilinear(im, st, fp({0.5f / 16, 0}, {0, 0}), wrap), level(0), 0.f));
  CHECK(close(trilinear(im, st, fp({0, 0}, {0, 0}), wrap), level(0), 0.f));
  CHECK(close(trilinear(im, st, fp({std::nanf(""), 0}, {0, 0}), wrap), level(0), 0.f));
  CHECK(close(trilinear(im, st, fp({kHugeFootprint, 0}, {0, 0}), wrap), im.level(4).at(0, 0), 0.f));
  CHECK(mip_blend(im, 7.5f).level == 4);
  // The broken variant: log2 of the footprint off by one (bias +1 or -1) reads the wrong level, which
  // the hand-computed case above catches.
  for (float bias : {1.f, -1.f}) {
    INFO("bias " << bias);
    CHECK_FALSE(close(trilinear(im, st, fp({2.f / 16, 0}, {0, 1.f / 16}), wrap, bias), level(1), 1e-3f));
  }
}

namespace {

std::string quad_scene(const std::string& camera, const std::string& extra_shape = "") {
  return R"({"camera": )" + camera + R"(,
    "materials": {"tex": {"type": "lambert", "albedo": {"checker": {"a": 0.2, "b": 0.8}}}},
    "shapes": [{"type": "quad", "material": "tex", "vertices": [[-2,-2,0],[2,-2,0],[2,2,0],[-2,2,0]]})" +
         extra_shape + R"(],
    "lights": [{"type": "directional", "direction": [0,0,-1], "irradiance": 1}]})";
}

// The footprint at the hit of the camera ray through film point (fx, fy).
TexFootprint footprint_at(const Scene& s, float fx, float fy, SurfaceHit& hit) {
  const Ray r = s.camera.generate(fx, fy);
  REQUIRE(intersect(s, r, hit));
  return camera_footprint(s, hit, r, hit_st(s, hit));
}

}  // namespace

TEST_CASE("ray differentials: the footprint of camera hits against the analytic one", "[texture][mipmap]") {
  TempDir d("mipmap-footprint");
  // Orthographic, looking down -z at the 4 x 4 quad (st over [0, 1]^2), 2 units over 32 pixels: one
  // pixel is 1/16 unit, 1/64 in st; image x is world +x, image y (down) world -y.
  auto ortho = load_scene_from_string(quad_scene(R"({"type": "orthographic", "position": [0,0,5], "look_at": [0,0,0],
                                                     "height": 2, "resolution": [32, 32]})"), d.path("o.json"));
  SurfaceHit hit;
  TexFootprint fp = footprint_at(*ortho, 7.3f, 20.6f, hit);
  CHECK(fp.dst_dx.x == Approx(1.0 / 64).epsilon(1e-5));
  CHECK(fp.dst_dx.y == Approx(0.0).margin(1e-7));
  CHECK(fp.dst_dy.x == Approx(0.0).margin(1e-7));
  CHECK(fp.dst_dy.y == Approx(-1.0 / 64).epsilon(1e-5));
  // Pinhole at distance 4, fov 90 (half height tan 45 = 1), 40 x 40: one pixel at the centre is 2 * 4 / 40
  // = 0.2 units, 0.05 in st. The centre ray's neighbours meet the plane 0.2 away exactly.
  auto pin = load_scene_from_string(quad_scene(R"({"position": [0,0,4], "look_at": [0,0,0], "fov": 90,
                                                   "resolution": [40, 40]})"), d.path("p.json"));
  fp = footprint_at(*pin, 20.f, 20.f, hit);
  CHECK(fp.dst_dx.x == Approx(0.05).epsilon(1e-4));
  CHECK(fp.dst_dy.y == Approx(-0.05).epsilon(1e-4));
  // Off-centre, film x 28 (sx = 0.4, the hit at x = 4 sx = 1.6): the neighbour at sx = 0.45, 0.2 further
  // on this plane facing the camera, so dst/dx is 0.05 again.
  fp = footprint_at(*pin, 28.f, 20.f, hit);
  CHECK(fp.dst_dx.x == Approx(0.05).epsilon(1e-3));
  // A tilted view: the plane seen at 60 degrees from its normal stretches the footprint along the tilt.
  auto tilt = load_scene_from_string(quad_scene(R"({"position": [0, -3.4641016, 2], "look_at": [0,0,0], "fov": 90,
                                                    "resolution": [40, 40]})"), d.path("t.json"));
  fp = footprint_at(*tilt, 20.f, 20.f, hit);  // distance 4: across 0.2, along the tilt 0.2 / cos 60 = 0.4 (to first order)
  CHECK(std::fabs(fp.dst_dx.x) == Approx(0.05).epsilon(1e-3));
  CHECK(std::fabs(fp.dst_dy.y) == Approx(0.1).epsilon(0.1));
  CHECK(std::fabs(fp.dst_dy.y) > 0.09f);
  // A sphere of radius 1 at the origin, seen from +y by an orthographic camera 4 units high over 64 pixels.
  auto sph = load_scene_from_string(
      R"({"camera": {"type": "orthographic", "position": [0,4,0], "look_at": [0,0,0], "up": [0,0,1], "height": 4, "resolution": [64, 64]},
          "materials": {"tex": {"type": "lambert", "albedo": {"checker": {"a": 0.2, "b": 0.8}}}},
          "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "tex"}],
          "lights": [{"type": "directional", "direction": [0,-1,0], "irradiance": 1}]})",
      d.path("s.json"));
  // Looking down -y at the equator's point (0, 1, 0): one pixel is 4/64 = 1/16 along world x and z; s =
  // phi / 2pi changes by (1/16) / (2 pi) per pixel along x, t = 1 - theta / pi by (1/16) / pi along z.
  fp = footprint_at(*sph, 32.f, 32.f, hit);
  CHECK(std::fabs(fp.dst_dx.x) == Approx(1.0 / (16 * 2 * M_PI)).epsilon(1e-2));
  CHECK(std::fabs(fp.dst_dy.y) == Approx(1.0 / (16 * M_PI)).epsilon(1e-2));
  // A ray that grazes parallel to the plane: an infinite footprint, the coarsest level.
  Vec3 px, py;
  Ray r{Vec3(0, 0, 1), Vec3(0, 0, -1)};
  CHECK_FALSE(camera_offset_points(ortho->camera, r, Vec3(0), Vec3(1, 0, 0), px, py));
}
