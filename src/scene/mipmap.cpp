// Mip pyramids and trilinear lookup (include/rendeq/scene/mipmap.hpp; docs/textures.md, "Mip-mapping").
#include "rendeq/scene/mipmap.hpp"
#include <algorithm>
#include <cmath>

namespace rendeq {

namespace {

// One coarse texel's share of the fine texels along one axis: fine texel `first + k` with weight w[k].
struct AxisWeights {
  int first = 0;
  std::vector<float> w;
};

// The box filter from n fine texels to m coarse ones: coarse texel i covers [i r, (i + 1) r) of the
// fine axis, r = n / m; each fine texel [k, k + 1) weighs its overlap with it divided by r (the area
// mean), so the weights sum to 1 and every fine texel is shared out whole.
std::vector<AxisWeights> axis_weights(int n, int m) {
  std::vector<AxisWeights> out(static_cast<std::size_t>(m));
  const double r = double(n) / double(m);
  for (int i = 0; i < m; ++i) {
    const double a = i * r, b = (i + 1) * r;
    AxisWeights& aw = out[std::size_t(i)];
    aw.first = int(std::floor(a));
    for (int k = aw.first; k < n && double(k) < b; ++k) {
      const double overlap = std::min(double(k + 1), b) - std::max(double(k), a);
      if (overlap > 0.0) aw.w.push_back(float(overlap / r));
      else if (aw.w.empty()) ++aw.first;  // a rounding edge: starts at the next texel
    }
  }
  return out;
}

// One level from the texels of the previous one, fine(k) the k-th row-major from the top-left: the
// float texels of a coarser level, or level 0 read in place (a float copy of an 8-bit level 0 took
// 12 bytes per texel: 1.45 GB of the 2.1 GB an 11000^2 PNG needed).
template <class Fine> std::vector<Color> downsample(const Fine& fine, int w, int h, int cw, int ch) {
  const std::vector<AxisWeights> wx = axis_weights(w, cw), wy = axis_weights(h, ch);
  std::vector<Color> out(std::size_t(cw) * std::size_t(ch));
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x) {
      const AxisWeights &ax = wx[std::size_t(x)], &ay = wy[std::size_t(y)];
      Color sum(0.f);
      for (std::size_t j = 0; j < ay.w.size(); ++j) {
        Color row(0.f);
        const std::size_t base = std::size_t(ay.first + int(j)) * std::size_t(w);
        for (std::size_t i = 0; i < ax.w.size(); ++i) row += ax.w[i] * fine(base + std::size_t(ax.first) + i);
        sum += ay.w[j] * row;
      }
      out[std::size_t(y) * std::size_t(cw) + std::size_t(x)] = sum;
    }
  return out;
}

// The code whose decoded value (the monotone table lut) is nearest v.
std::uint8_t nearest_code(const std::array<float, 256>& lut, float v) {
  const auto it = std::lower_bound(lut.begin(), lut.end(), v);
  if (it == lut.begin()) return 0;
  if (it == lut.end()) return 255;
  const auto lo = it - 1;
  return std::uint8_t((v - *lo <= *it - v ? lo : it) - lut.begin());
}

}  // namespace

void build_mip_levels(TextureImage& im) {
  im.mips.clear();
  if (im.width <= 0 || im.height <= 0) return;
  std::vector<Color> cur;
  const std::size_t W = std::size_t(im.width);
  int w = im.width, h = im.height;
  const bool codes = !im.codes.empty();
  while (w > 1 || h > 1) {
    const int cw = std::max(1, w / 2), ch = std::max(1, h / 2);
    if (im.mips.empty()) cur = downsample([&](std::size_t k) { return im.at(int(k % W), int(k / W)); }, w, h, cw, ch);
    else cur = downsample([&](std::size_t k) { return cur[k]; }, w, h, cw, ch);
    TextureImage lv;
    lv.width = cw, lv.height = ch;
    if (codes) {
      lv.lut = im.lut;
      lv.codes.resize(3 * cur.size());
      for (std::size_t i = 0; i < cur.size(); ++i)
        for (int c = 0; c < 3; ++c) lv.codes[3 * i + std::size_t(c)] = nearest_code(im.lut, cur[i][c]);
    } else {
      lv.linear = cur;
    }
    im.mips.push_back(std::move(lv));
    w = cw, h = ch;
  }
}

std::size_t texel_bytes(const TextureImage& im) { return im.codes.size() + im.linear.size() * sizeof(Color); }

std::size_t mip_bytes(const TextureImage& im) {
  std::size_t b = 0;
  for (const TextureImage& lv : im.mips) b += texel_bytes(lv);
  return b;
}

float mip_lambda(const TextureImage& im, const TexFootprint& fp, float bias) {
  // OpenGL 4.6 core profile spec, sec. 8.14.1: rho = max of the two scale factors in texels, lambda = log2 rho + bias.
  const Vec2 size(float(im.width), float(im.height));
  const float rho = std::max(glm::length(fp.dst_dx * size), glm::length(fp.dst_dy * size));
  return std::log2(rho) + bias;
}

MipBlend mip_blend(const TextureImage& im, float lambda) {
  const int top = im.levels() - 1;
  if (!(lambda > 0.f)) return {0, 0.f};  // magnification, zero footprint, NaN
  if (lambda >= float(top)) return {top, 0.f};
  const float l0 = std::floor(lambda);
  return {int(l0), lambda - l0};
}

Color trilinear(const TextureImage& im, Vec2 st, const TexFootprint& fp, TextureWrap wrap, float bias) {
  const MipBlend b = mip_blend(im, mip_lambda(im, fp, bias));
  const Color c0 = bilinear(im.level(b.level), st, wrap);
  if (b.t == 0.f) return c0;
  // OpenGL 4.6 core profile spec, sec. 8.14.3: (1 - frac(lambda)) tau_1 + frac(lambda) tau_2.
  return (1.f - b.t) * c0 + b.t * bilinear(im.level(b.level + 1), st, wrap);
}

Color Texture::eval(Vec2 st, const TexFootprint& fp) const {
  if (!image) return eval(st);  // the checkerboard: point-sampled, its edges exact
  return factor * trilinear(*image, st * scale, {fp.dst_dx * scale, fp.dst_dy * scale}, wrap);
}

}  // namespace rendeq
