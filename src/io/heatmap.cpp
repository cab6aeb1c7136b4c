// The false-colour error map of compare and ladder (include/rendeq/io/heatmap.hpp).
#include "rendeq/io/heatmap.hpp"
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>
#include "rendeq/film/metrics.hpp"
#include "rendeq/io/output.hpp"

namespace rendeq {

namespace {

// A 3x5 pixel font for the colour bar's numbers: one row per 3 bits, top row first.
const std::uint8_t* glyph(char c) {
  static const std::uint8_t digits[10][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7},
                                             {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1},
                                             {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
  static const std::uint8_t dot[5] = {0, 0, 0, 0, 2}, minus[5] = {0, 0, 7, 0, 0}, plus[5] = {0, 2, 7, 2, 0},
                            e[5] = {0, 3, 7, 4, 3}, blank[5] = {0, 0, 0, 0, 0};
  if (c >= '0' && c <= '9') return digits[c - '0'];
  switch (c) {
    case '.': return dot;
    case '-': return minus;
    case '+': return plus;
    case 'e': return e;
    default: return blank;
  }
}

}  // namespace

Vec3 viridis(float t) {
  t = std::clamp(t, 0.f, 1.f);
  // Degree-6 polynomial fit of matplotlib's viridis [M. Zucker 2020, shadertoy.com/view/WlfXRN].
  const Vec3 c0(0.2777273272234177f, 0.005407344544966578f, 0.3340998053353061f);
  const Vec3 c1(0.1050930431085774f, 1.404613529898575f, 1.384590162594685f);
  const Vec3 c2(-0.3308618287255563f, 0.214847559468213f, 0.09509516302823659f);
  const Vec3 c3(-4.634230498983486f, -5.799100973351585f, -19.33244095627987f);
  const Vec3 c4(6.228269936347081f, 14.17993336680509f, 56.69055260068105f);
  const Vec3 c5(4.776384997670288f, -13.74514537774601f, -65.35303263337234f);
  const Vec3 c6(-5.435455855934631f, 4.645852612178535f, 26.3124352495832f);
  Vec3 v = c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * (c5 + t * c6)))));
  return glm::clamp(v, Vec3(0.f), Vec3(1.f));
}

double write_error_heatmap(const std::string& path, const Image& a, const Image& ref, double vmax) {
  Image e = abs_error_image(a, ref);
  const int W = e.width, H = e.height;
  if (!(vmax > 0.0)) {
    std::vector<float> v;
    v.reserve(e.px.size());
    for (const Color& c : e.px)
      if (std::isfinite(c.x)) v.push_back(c.x);
    if (!v.empty()) {
      std::size_t k = std::min(v.size() - 1, std::size_t(0.99 * double(v.size())));
      std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
      vmax = v[k];
      if (!(vmax > 0.0)) vmax = *std::max_element(v.begin(), v.end());
    }
    if (!(vmax > 0.0)) vmax = 1.0;  // identical images: an all-zero map
  }
  char top[32];
  std::snprintf(top, sizeof top, "%.3g", vmax);
  const std::string labels[2] = {top, "0"};
  // Layout: the map, a gap, the colour bar (top = vmax, bottom = 0), a gap, the labels.
  const int sc = std::max(1, H / 96), gap = 3 * sc, bar = 8 * sc, chw = 4 * sc;
  const int lw = int(std::max(labels[0].size(), labels[1].size())) * chw;
  const int CW = W + gap + bar + gap + lw + gap, CH = std::max(H, 12 * sc);
  std::vector<unsigned char> rgb(std::size_t(CW) * CH * 3, 40);
  auto put = [&](int x, int y, Vec3 c) {
    if (x < 0 || y < 0 || x >= CW || y >= CH) return;
    for (int k = 0; k < 3; ++k) rgb[(std::size_t(y) * CW + x) * 3 + k] = (unsigned char)std::lround(255.f * c[k]);
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      float v = e.at(x, y).x;
      put(x, y, std::isfinite(v) ? viridis(float(v / vmax)) : Vec3(1.f, 0.f, 1.f));
    }
  const int bx = W + gap;
  for (int y = 0; y < CH; ++y)
    for (int x = 0; x < bar; ++x) put(bx + x, y, viridis(CH > 1 ? 1.f - float(y) / float(CH - 1) : 1.f));
  auto text = [&](const std::string& s, int x0, int y0) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::uint8_t* g = glyph(s[i]);
      for (int r = 0; r < 5; ++r)
        for (int col = 0; col < 3; ++col)
          if (g[r] & (4 >> col))
            for (int dy = 0; dy < sc; ++dy)
              for (int dx = 0; dx < sc; ++dx) put(x0 + int(i) * chw + col * sc + dx, y0 + r * sc + dy, Vec3(1.f));
    }
  };
  const int lx = bx + bar + gap;
  text(labels[0], lx, 0);
  text(labels[1], lx, CH - 5 * sc);
  write_png_rgb8(path, CW, CH, rgb);
  return vmax;
}

}  // namespace rendeq
