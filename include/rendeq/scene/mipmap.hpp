#pragma once
// Mip-mapping of image textures (docs/textures.md, "Mip-mapping"): a pyramid of box-filtered levels
// per image, built at load, and the trilinear lookup over it for a footprint (the classic
// rasterizer's GL_LINEAR_MIPMAP_LINEAR [OpenGL 4.6 core profile spec, sec. 8.14]; pbrt-v4, sec.
// 10.4.3, "MIPMap", trilinear filtering).
#include "rendeq/scene/texture.hpp"

namespace rendeq {

// Builds im.mips: level l + 1 is max(1, floor(w_l / 2)) x max(1, floor(h_l / 2)) texels down to
// 1 x 1, each texel the area-weighted mean of the level-l texels it covers (a box filter: for even
// sizes the mean of its 2 x 2 children; for an odd size a coarse texel covers w_l / w_(l+1) fine
// texels, the one it shares with its neighbour by the fraction it covers), so every level has the
// image's mean. Levels are computed in float from the previous level's float values; an 8-bit image
// stores each level as the code nearest its value in the image's decode table (half a code step at
// most), float images store floats.
void build_mip_levels(TextureImage& im);

// The bytes of an image's texels: its own (level 0) and its mip levels.
std::size_t texel_bytes(const TextureImage& im);
std::size_t mip_bytes(const TextureImage& im);

// The level of detail of a lookup with footprint fp on an image of w x h texels [OpenGL 4.6 core profile
// spec, sec. 8.14.1]: rho = max(|(w ds/dx, h dt/dx)|, |(w ds/dy, h dt/dy)|), the footprint's
// larger side in level-0 texels, lambda = log2(rho) + bias (bias: the spec's texture LOD bias; the
// tests use 1 as a broken variant).
float mip_lambda(const TextureImage& im, const TexFootprint& fp, float bias = 0.f);

// The two levels a trilinear lookup blends and the weight of the coarser one [OpenGL 4.6 core, sec.
// 8.14.3, LINEAR_MIPMAP_LINEAR]: lambda <= 0 (magnification, or a zero or NaN footprint): level 0 alone;
// lambda >= the coarsest level (an infinite footprint too): the coarsest alone; else floor(lambda) and
// the next, weight lambda - floor(lambda).
struct MipBlend {
  int level = 0;
  float t = 0.f;  // weight of level + 1
};
MipBlend mip_blend(const TextureImage& im, float lambda);

// Trilinear lookup: (1 - t) bilinear(level) + t bilinear(level + 1) at st (texel centres of each level
// as in bilinear(), scene/texture.hpp).
Color trilinear(const TextureImage& im, Vec2 st, const TexFootprint& fp, TextureWrap wrap, float bias = 0.f);

}  // namespace rendeq
