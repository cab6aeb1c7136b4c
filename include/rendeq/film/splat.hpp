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
                            sums_(std::make_unique<Word[]>(n_ * kWordsPerPixel)) {}
  int width() const { return width_; }
  int height() const { return height_; }

  // Adds a splat (finite, non-negative: the caller checks) of sample index `sample` to a pixel;
  // clamped to Film::kMaxSample like a sample. Returns true if it was clamped.
  bool add(std::size_t pixel, const Color& L, std::uint64_t sample) {
    bool clamped = false;
    Word* w = &sums_[pixel * kWordsPerPixel];
    for (int c = 0; c < 3; ++c) {
      float v = L[c];
      if (v > Film::kMaxSample) v = Film::kMaxSample, clamped = true;
      const u128 f = to_fixed(double(v), Film::kValueBits);
      if (f == 0) continue;
      add128(w[2 * c], f);
      if (sample & 1u) add128(w[6 + 2 * c], f);
    }
    return clamped;
  }
  // Adds the splat sums to the film's value sums (s, and odd for odd sample indices) and clears
  // them. Splats have no per-sample square: the film's s2 holds the camera samples' only, so the
  // error of a render with splats is estimated from the replicas (film.hpp, replica_variance).
  void fold_into(Film& film) {
    for (std::size_t i = 0; i < n_; ++i) {
      Word* w = &sums_[i * kWordsPerPixel];
      PixelSums& p = film.sums(i);
      for (int c = 0; c < 3; ++c) {
        p.s[c] += take(w[2 * c]);
        p.odd[c] += take(w[6 + 2 * c]);
      }
    }
  }
  void clear() {
    for (std::size_t i = 0; i < n_ * kWordsPerPixel; ++i) take(sums_[i]);
  }
  std::size_t bytes() const { return n_ * kWordsPerPixel * sizeof(Word); }

 private:
  struct Word {
    std::atomic<std::uint64_t> lo{0}, hi{0};
  };
  static constexpr std::size_t kWordsPerPixel = 12;  // value sums of 3 channels, then their odd parts
  // a += v modulo 2^128: the fetch_add that wraps the low word is the one that carries.
  static void add128(Word& a, u128 v) {
    const std::uint64_t lo = std::uint64_t(v);
    std::uint64_t hi = std::uint64_t(v >> 64);
    const std::uint64_t old = a.lo.fetch_add(lo, std::memory_order_relaxed);
    if (old + lo < old) ++hi;
    if (hi) a.hi.fetch_add(hi, std::memory_order_relaxed);
  }
  static u128 take(Word& a) {
    const std::uint64_t lo = a.lo.exchange(0, std::memory_order_relaxed);
    const std::uint64_t hi = a.hi.exchange(0, std::memory_order_relaxed);
    return (u128(hi) << 64) | lo;
  }
  int width_ = 0, height_ = 0;
  std::size_t n_ = 0;
  std::unique_ptr<Word[]> sums_;
};

}  // namespace rendeq
