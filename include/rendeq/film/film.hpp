#pragma once
// Per-pixel accumulation of samples in exact fixed point.
//
// Each sample's RGB value and its square are added to 128-bit integer accumulators (value with 64
// fractional bits, square with 32), converted exactly from the float's bits (truncating below the
// resolution). Integer addition is associative, so a pixel's sums are the same whatever the split of
// its samples into passes, threads, processes or partial renders: the image is bit-identical for any
// thread count, pass schedule, MPI rank count or merge of sample ranges (docs/distributed.md, "Determinism").
// Resolution: 2^-64 (5e-20) for values, 2^-32 for squares; samples above 2^35 (3.4e10) are clamped.
#include <cstdint>
#include <cstring>
#include <vector>
#include "rendeq/film/image.hpp"

namespace rendeq {

using u128 = unsigned __int128;

// Exact conversion of a finite non-negative double to fixed point with frac_bits fractional bits,
// truncating: the value is m 2^(E-1075) for mantissa m and biased exponent E [IEEE 754-2008, 3.4].
inline u128 to_fixed(double x, int frac_bits) {
  std::uint64_t b;
  std::memcpy(&b, &x, 8);
  int E = int((b >> 52) & 0x7FF);
  if (E == 0) return 0;  // zero or subnormal: below the resolution
  std::uint64_t m = (b & ((1ull << 52) - 1)) | (1ull << 52);
  int sh = E - 1075 + frac_bits;
  if (sh >= 0) return u128(m) << sh;
  if (sh <= -64) return 0;
  return u128(m >> (-sh));
}
inline double from_fixed(u128 v, int frac_bits) { return std::ldexp(double(v), -frac_bits); }

struct PixelSums {
  u128 s[3] = {0, 0, 0};   // sum of values, 2^-64 units
  u128 s2[3] = {0, 0, 0};  // sum of squares, 2^-32 units
  u128 odd[3] = {0, 0, 0};  // sum of the values of the odd-numbered samples (the second replica)
};

class Film {
 public:
  static constexpr int kValueBits = 64, kSquareBits = 32;
  static constexpr float kMaxSample = 0x1p35f;

  Film() = default;
  Film(int w, int h) : width_(w), height_(h), px_(std::size_t(w) * std::size_t(h)) {}
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t size() const { return px_.size(); }

  // Adds one sample (finite, non-negative; clamped to kMaxSample) of sample index `sample`.
  // Returns true if it was clamped.
  bool add(std::size_t pixel, const Color& L, std::uint64_t sample) {
    PixelSums& p = px_[pixel];
    bool clamped = false;
    const bool odd = sample & 1u;
    for (int c = 0; c < 3; ++c) {
      float v = L[c];
      if (v > kMaxSample) v = kMaxSample, clamped = true;
      double d = double(v);
      u128 f = to_fixed(d, kValueBits);
      p.s[c] += f;
      if (odd) p.odd[c] += f;
      p.s2[c] += to_fixed(d * d, kSquareBits);  // exact: a float's square fits a double
    }
    return clamped;
  }
  void add_sums(const Film& o) {
    for (std::size_t i = 0; i < px_.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        px_[i].s[c] += o.px_[i].s[c];
        px_[i].s2[c] += o.px_[i].s2[c];
        px_[i].odd[c] += o.px_[i].odd[c];
      }
  }
  PixelSums& sums(std::size_t pixel) { return px_[pixel]; }
  const PixelSums& sums(std::size_t pixel) const { return px_[pixel]; }

  // Mean and variance of the mean per pixel after n samples each (indices [0, n)), from the
  // per-sample variance: the error of independent samples.
  Image mean(std::uint64_t n) const;
  Image variance(std::uint64_t n) const;
  // Variance of the mean per pixel from the two replicas (even and odd sample indices of [0, n)),
  // for samples that are correlated within a replica (QMC) but independent between them:
  // (A - B)^2 / 4 for replica means A and B [Owen, "Monte Carlo theory, methods and examples",
  // ch. 17; L'Ecuyer & Lemieux 2002]. One degree of freedom per pixel: unbiased, noisy per pixel.
  Image replica_variance(std::uint64_t n) const;
  // The same with a sample count per pixel (adaptive sampling: pixel i has indices [0, n[i])).
  Image mean(const std::vector<std::uint32_t>& n) const;
  Image variance(const std::vector<std::uint32_t>& n) const;
  Image replica_variance(const std::vector<std::uint32_t>& n) const;

 private:
  template <class Count> Image mean_of(Count n) const;
  template <class Count> Image variance_of(Count n) const;
  template <class Count> Image replica_variance_of(Count n) const;
  int width_ = 0, height_ = 0;
  std::vector<PixelSums> px_;
};

// Estimated relative RMSE of an image against the truth from its per-pixel variance of the mean:
// sqrt(mean over pixels and channels of var) / mean of the image (docs/local-models.md, "Comparing images").
double estimated_relative_rmse(const Image& mean, const Image& variance);

}  // namespace rendeq
