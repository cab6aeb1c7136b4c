#pragma once
// Textures of BRDF parameters (docs/scene-format.md, "Textures"; filtering: docs/textures.md):
// an image (bilinear, repeat or clamp wrap) or a procedural checkerboard, looked up at a hit's
// texture coordinates st, and a material's bindings of textures to its BRDF's parameters.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>
#include "rendeq/bsdf/list.hpp"
#include "rendeq/film/image.hpp"

namespace rendeq {

// sRGB to linear, the exact piecewise curve of IEC 61966-2-1:1999, sec. 5.2 (eq. for R'sRGB <= 0.04045:
// R = R'/12.92, else ((R' + 0.055)/1.055)^2.4), for a code value c/255.
float srgb_to_linear(float v);

enum class TextureWrap { kRepeat, kClamp };

// The texels of an image texture: 8-bit images keep their codes (3 bytes a texel) and decode them
// through a 256-entry table at lookup, a quarter of the memory of float texels, which keeps a
// 512 x 512 texture in a core's L2 cache (docs/textures.md, "Speed"); HDR, EXR and 16-bit images
// keep float texels.
struct TextureImage {
  int width = 0, height = 0;
  std::vector<Color> linear;        // float texels, row-major from the top-left (empty for 8 bits)
  std::vector<std::uint8_t> codes;  // 8-bit texels, R G B per texel, decoded by lut
  std::array<float, 256> lut{};
  // The mip pyramid's coarser levels 1, 2, ... down to 1 x 1 (this image is level 0), built at load,
  // box-filtered, in the same texel format (scene/mipmap.hpp; docs/textures.md, "Mip-mapping").
  std::vector<TextureImage> mips;
  const TextureImage& level(int l) const { return l <= 0 ? *this : mips[std::size_t(l - 1)]; }
  int levels() const { return 1 + int(mips.size()); }
  Color at(int x, int y) const {
    const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
    if (codes.empty()) return linear[i];
    const std::uint8_t* c = &codes[3 * i];
    return Color(lut[c[0]], lut[c[1]], lut[c[2]]);
  }
};

// The footprint of a lookup: the change of the texture coordinates st per pixel step along the image's
// x and y (from ray differentials at a camera hit, scene/footprint.hpp).
struct TexFootprint {
  Vec2 dst_dx{0.f}, dst_dy{0.f};
};

// One use of a texture: the image (shared by every use of the same file) or a checkerboard, the
// st scale, the wrap mode and a factor the value is multiplied by (MTL: map_Kd times Kd).
struct Texture {
  std::shared_ptr<const TextureImage> image;  // null: the checkerboard
  Color check_a{0.f}, check_b{1.f};    // checkerboard: a where floor(s) + floor(t) is even, else b
  Vec2 scale{1.f};                     // st is multiplied by this before the lookup
  TextureWrap wrap = TextureWrap::kRepeat;
  Color factor{1.f};
  std::string source;  // the file as opened, or "checker" (for messages)

  Color eval(Vec2 st) const;
  // Trilinear over the mip pyramid for the footprint fp (an image; the checkerboard is point-sampled):
  // scene/mipmap.cpp.
  Color eval(Vec2 st, const TexFootprint& fp) const;
  // The smallest and largest value eval can return, per channel (over the texels times factor).
  void range(Color& lo, Color& hi) const;
};

// Bilinear interpolation of image texels at (s, t) [pbrt-v4, sec. 10.4.3, "Image Texture Evaluation"]:
// texel (i, j) (column, row from the top) has its centre at s = (i + 0.5)/w, t = 1 - (j + 0.5)/h
// (t = 0 is the bottom edge, as OBJ's vt), weights (1 - fx, fx) x (1 - fy, fy).
Color bilinear(const TextureImage& im, Vec2 st, TextureWrap wrap);
Color bilinear(const Image& im, Vec2 st, TextureWrap wrap);

// A texture bound to a parameter of a material's BRDF.
struct TextureBinding {
  std::size_t slot = 0;  // the parameter's index in the BRDF's kParams
  bool scalar = false;   // a scalar parameter takes the mean of the texture's three channels
  Texture tex;
  Color lo{0.f}, hi{3e38f};  // looked-up values are clamped to [lo, hi] (chosen at load: texture_checks)
};

// The textured parameters of a material: the values of every parameter of its BRDF in kParams
// order, the bindings, and the BRDF's from_params through a Params view (no allocation per hit).
struct MaterialTextures {
  std::vector<Color> base;
  std::vector<TextureBinding> bindings;
  Bsdf (*build)(const Color* values) = nullptr;
  Bsdf fallback;  // the untextured BRDF, returned if build refuses a value (not expected after the checks)
  bool needs_uv = true;

  // The BRDF at texture coordinates st: bilinear lookups, or trilinear ones over footprint fp.
  Bsdf at(Vec2 st, const TexFootprint* fp = nullptr) const;
};

template <class T> Bsdf build_bsdf_from_values(const Color* v) { return T::from_params(Params::view(T::kParams, v)); }

// Reads an image texture: PNG, JPEG, BMP, TGA (8 or 16 bits) and Radiance HDR by stb_image, OpenEXR by
// io/exr_read.hpp. 8-bit and 16-bit images are decoded from sRGB to linear unless `srgb` is false
// (then code / max code); HDR and EXR are linear. Throws ImageInputError (io/exr_read.hpp) naming
// the problem: missing or unreadable file, not an image, truncated, 0x0, non-finite texel.
std::shared_ptr<const TextureImage> read_texture_image(const std::string& path, bool srgb);

}  // namespace rendeq
