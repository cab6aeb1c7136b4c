#pragma once
// Splats: contributions that a sample of one pixel makes to other pixels (bidirectional path tracing's
// light-tracing connections, t = 1). Any thread may splat into any pixel, so the sums are shared:
// each 128-bit fixed-point sum (the film's units, film.hpp) is two 64-bit atomics, the low word
// added first and its carry into the high word. Integer addition modulo 2^128 is associative and
// commutative, so the sums, and the image, do not depend on the order of the splats, the thread
// count or the pass split (docs/bdpt.md, "Splats and determinism").
#include <atomic>
#include <cstdint>
#include <memory>
#include "rendeq/film/film.hpp"

namespace rendeq {

class SplatFilm {
 public:
  SplatFilm() = default;
  SplatFilm(int w, int h) : width_(w), height_(h), n_(std::size_t(w) * std::size_t(h)),
                            lo_(std::make_unique<Lo[]>(n_)), hi_(std::make_unique<Hi[]>(n_)) {}
  int width() const { return width_; }
  int height() const { return height_; }

  // Adds a splat (finite, non-negative: the caller checks) of sample index `sample` to a pixel;
  // clamped to Film::kMaxSample like a sample. Returns true if it was clamped.
  bool add(std::size_t pixel, const Color& L, std::uint64_t sample) {
    bool clamped = false;
    Lo& lo = lo_[pixel];
    Hi& hi = hi_[pixel];
    for (int c = 0; c < 3; ++c) {
      float v = L[c];
      if (v > Film::kMaxSample) v = Film::kMaxSample, clamped = true;
      const u128 f = to_fixed(double(v), Film::kValueBits);
      if (f == 0) continue;
      add128(lo.w[c], hi.w[c], f);
      if (sample & 1u) add128(lo.w[3 + c], hi.w[3 + c], f);
    }
    return clamped;
  }
  // Adds the splat sums to the film's value sums (s, and odd for odd sample indices) and clears
  // them. Splats have no per-sample square: the film's s2 holds the camera samples' only, so the
  // error of a render with splats is estimated from the replicas (film.hpp, replica_variance).
  void fold_into(Film& film) {
    for (std::size_t i = 0; i < n_; ++i) {
      PixelSums& p = film.sums(i);
      for (int c = 0; c < 3; ++c) {
        p.s[c] += take(lo_[i].w[c], hi_[i].w[c]);
        p.odd[c] += take(lo_[i].w[3 + c], hi_[i].w[3 + c]);
      }
    }
  }
  void clear() {
    for (std::size_t i = 0; i < n_; ++i)
      for (int k = 0; k < 6; ++k) take(lo_[i].w[k], hi_[i].w[k]);
  }
  std::size_t bytes() const { return n_ * (sizeof(Lo) + sizeof(Hi)); }

 private:
  using Word = std::atomic<std::uint64_t>;
  // Per pixel the low words of its six sums (3 channels, then their odd parts) share one cache line,
  // which a splat touches (a splat lands in a random pixel: one cache miss, not four); the high
  // words, touched only by carries and large values, are apart.
  struct alignas(64) Lo {
    Word w[8]{};
  };
  struct Hi {
    Word w[6]{};
  };
  // a += v modulo 2^128 (low word lo, high word hi): the fetch_add that wraps the low word is the one that carries.
  static void add128(Word& lo, Word& hi, u128 v) {
    const std::uint64_t l = std::uint64_t(v);
    std::uint64_t h = std::uint64_t(v >> 64);
    const std::uint64_t old = lo.fetch_add(l, std::memory_order_relaxed);
    if (old + l < old) ++h;
    if (h) hi.fetch_add(h, std::memory_order_relaxed);
  }
  static u128 take(Word& lo, Word& hi) {
    const std::uint64_t l = lo.exchange(0, std::memory_order_relaxed);
    const std::uint64_t h = hi.exchange(0, std::memory_order_relaxed);
    return (u128(h) << 64) | l;
  }
  int width_ = 0, height_ = 0;
  std::size_t n_ = 0;
  std::unique_ptr<Lo[]> lo_;
  std::unique_ptr<Hi[]> hi_;
};

}  // namespace rendeq
