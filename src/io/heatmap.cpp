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

// A 5x7 pixel font for the colour bar's numbers and its label: one row per 5 bits (bit 4 the left
// column), top row first. The characters the bar writes; any other is blank.
const std::uint8_t* glyph(char c) {
  struct G {
    char c;
    std::uint8_t rows[7];
  };
  static const G font[] = {
      {'0', {14, 17, 19, 21, 25, 17, 14}}, {'1', {4, 12, 4, 4, 4, 4, 14}},     {'2', {14, 17, 1, 2, 4, 8, 31}},
      {'3', {31, 2, 4, 2, 1, 17, 14}},     {'4', {2, 6, 10, 18, 31, 2, 2}},    {'5', {31, 16, 30, 1, 1, 17, 14}},
      {'6', {6, 8, 16, 30, 17, 17, 14}},   {'7', {31, 1, 2, 4, 8, 8, 8}},      {'8', {14, 17, 17, 14, 17, 17, 14}},
      {'9', {14, 17, 17, 15, 1, 2, 12}},   {'.', {0, 0, 0, 0, 0, 12, 12}},     {',', {0, 0, 0, 0, 12, 4, 8}},
      {'-', {0, 0, 0, 31, 0, 0, 0}},       {'+', {0, 4, 4, 31, 4, 4, 0}},      {'e', {0, 0, 14, 17, 31, 16, 14}},
      {'|', {4, 4, 4, 4, 4, 4, 4}},        {'A', {14, 17, 17, 31, 17, 17, 17}}, {'B', {30, 17, 17, 30, 17, 17, 30}},
      {'E', {31, 16, 16, 30, 16, 16, 31}}, {'G', {14, 17, 16, 23, 17, 17, 15}}, {'M', {17, 27, 21, 21, 17, 17, 17}},
      {'N', {17, 17, 25, 21, 19, 17, 17}}, {'O', {14, 17, 17, 17, 17, 17, 14}}, {'R', {30, 17, 17, 30, 20, 18, 17}},
      {'V', {17, 17, 17, 17, 17, 10, 4}},
  };
  static const std::uint8_t blank[7] = {0, 0, 0, 0, 0, 0, 0};
  for (const G& g : font)
    if (g.c == c) return g.rows;
  return blank;
}

constexpr int kGlyphW = 5, kGlyphH = 7, kAdvance = 6;  // in font pixels

// A tick's label with the step's decimals (0.05, 0.10, 0.15), %g outside [1e-4, 1e6).
std::string tick_label(double v, double step) {
  char buf[32];
  if (step < 1e-4 || step >= 1e6)
    std::snprintf(buf, sizeof buf, "%.2g", v);
  else
    std::snprintf(buf, sizeof buf, "%.*f", std::max(0, -int(std::floor(std::log10(step) + 1e-9))), v);
  return buf;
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

std::vector<double> colour_bar_ticks(double vmax, int max_intervals) {
  if (!(vmax > 0.0) || !std::isfinite(vmax) || max_intervals < 1) return {0.0};
  // The smallest step of 1, 2 or 5 times a power of ten with at most max_intervals steps up to vmax.
  const double raw = vmax / max_intervals, p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * p;
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw * (1.0 - 1e-9)) {
      step = m * p;
      break;
    }
  std::vector<double> t;
  for (int k = 0; k * step <= vmax * (1.0 + 1e-9); ++k) t.push_back(k * step);
  return t;
}

namespace {

// The scale's top when none is given: the 99th percentile of the finite errors (one firefly must
// not wash the map out), else their maximum, else 1 (identical images: an all-zero map).
double default_vmax(const Image& e) {
  std::vector<float> v;
  v.reserve(e.px.size());
  for (const Color& c : e.px)
    if (std::isfinite(c.x)) v.push_back(c.x);
  double vmax = 0.0;
  if (!v.empty()) {
    std::size_t k = std::min(v.size() - 1, std::size_t(0.99 * double(v.size())));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
    vmax = v[k];
    if (!(vmax > 0.0)) vmax = *std::max_element(v.begin(), v.end());
  }
  return vmax > 0.0 ? vmax : 1.0;
}

// An 8-bit RGB canvas (background grey 40) with filled blocks and the 5x7 font scaled by sc.
struct Canvas {
  int w, h, sc;
  std::vector<unsigned char> rgb;
  Canvas(int w_, int h_, int sc_) : w(w_), h(h_), sc(sc_), rgb(std::size_t(w_) * h_ * 3, 40) {}
  void put(int x, int y, Vec3 c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    for (int k = 0; k < 3; ++k) rgb[(std::size_t(y) * w + x) * 3 + k] = (unsigned char)std::lround(255.f * c[k]);
  }
  void block(int x0, int y0, int bw, int bh, Vec3 c) {
    for (int y = y0; y < y0 + bh; ++y)
      for (int x = x0; x < x0 + bw; ++x) put(x, y, c);
  }
  int text_w(const std::string& s) const { return s.empty() ? 0 : (int(s.size()) * kAdvance - 1) * sc; }
  // upright: left to right from (x0, y0) at the top left; else upwards from (x0, y0) at the bottom
  // left, the glyphs' tops to the left.
  void text(const std::string& s, int x0, int y0, bool upright) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::uint8_t* g = glyph(s[i]);
      for (int r = 0; r < kGlyphH; ++r)
        for (int col = 0; col < kGlyphW; ++col) {
          if (!(g[r] & (16 >> col))) continue;
          const int along = (int(i) * kAdvance + col) * sc, across = r * sc;
          if (upright)
            block(x0 + along, y0 + across, sc, sc, Vec3(1.f));
          else
            block(x0 + across, y0 - along - sc + 1, sc, sc, Vec3(1.f));
        }
    }
  }
};

// The colour bar's ticks and their labels: at least 1.7 label heights apart, at most 6 steps; a bar
// too short for two ticks labels 0 and vmax.
void bar_ticks(double vmax, int bar_h, int text_h, std::vector<double>& ticks, std::vector<std::string>& labels) {
  ticks = colour_bar_ticks(vmax, std::min(6, (bar_h - 1) * 10 / (17 * text_h)));
  if (ticks.size() < 2) {
    char top[32];
    std::snprintf(top, sizeof top, "%.3g", vmax);
    ticks = {0.0, vmax};
    labels = {"0", top};
  } else {
    for (double t : ticks) labels.push_back(tick_label(t, ticks[1]));
  }
}

}  // namespace

double write_error_heatmap(const std::string& path, const Image& a, const Image& ref, double vmax) {
  const Image e = abs_error_image(a, ref);
  const int W = e.width, H = e.height;
  if (!(vmax > 0.0)) vmax = default_vmax(e);
  // Layout, left to right: the map, a gap, the colour bar (top = vmax, bottom = 0, as tall as the
  // canvas) with tick marks on its right, the tick labels, a gap, the quantity written upwards. The
  // map stays at the top left (plot_ladder.py cuts it out by the image's size).
  const int sc = std::max(1, int(std::lround(H / 128.0)));  // font pixel size: 7 px text up to 191 rows
  const int gap = 3 * sc, bar = 8 * sc, tick = 2 * sc, text_h = kGlyphH * sc;
  const Canvas measure(0, 0, sc);
  // The quantity: the longest wording that fits beside the map, else the shortest (the canvas grows).
  std::string quantity;
  for (const char* q : {"MEAN |A-B| OVER RGB", "MEAN |A-B|", "|A-B|"}) {
    quantity = q;
    if (measure.text_w(quantity) <= H - 2 * gap) break;
  }
  const int CH = std::max({H, measure.text_w(quantity) + 2 * gap, 3 * text_h});
  std::vector<double> ticks;
  std::vector<std::string> labels;
  bar_ticks(vmax, CH, text_h, ticks, labels);
  int lw = 0;
  for (const std::string& l : labels) lw = std::max(lw, measure.text_w(l));
  const int bx = W + gap, lx = bx + bar + tick + 2 * sc, qx = lx + lw + gap;  // a tick, a space, its label
  Canvas c(qx + text_h + gap, CH, sc);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float v = e.at(x, y).x;
      c.put(x, y, std::isfinite(v) ? viridis(float(v / vmax)) : Vec3(1.f, 0.f, 1.f));
    }
  for (int y = 0; y < CH; ++y) c.block(bx, y, bar, 1, viridis(CH > 1 ? 1.f - float(y) / float(CH - 1) : 1.f));
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    const int y = int(std::lround((CH - 1) * (1.0 - ticks[i] / vmax)));
    c.block(bx + bar, std::clamp(y - sc / 2, 0, CH - sc), tick, sc, Vec3(0.7f));  // grey: not a minus sign
    c.text(labels[i], lx, std::clamp(y - text_h / 2, 0, CH - text_h), true);
  }
  c.text(quantity, qx, CH / 2 + c.text_w(quantity) / 2, false);
  write_png_rgb8(path, c.w, c.h, c.rgb);
  return vmax;
}

}  // namespace rendeq
