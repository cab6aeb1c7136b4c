#pragma once
// Adaptive sample allocation (docs/path-tracer.md, "Adaptive sampling"): a pilot render with its own,
// independent randomization measures how hard each pixel is; the render then gives pixel i about m_i
// samples per nominal sample per pixel (mean of m_i = 1), and only these samples make the image. The
// allocation depends on the pilot alone, never on the samples it weights, so every pixel's mean stays
// unbiased.
#include <cstdint>
#include <vector>
#include "rendeq/film/film.hpp"

namespace rendeq {

class SampleMap {
 public:
  // Rates in 1/kOne units: pixel i has count(i, v) = max(1, floor(rate_i v / kOne)) samples (0 if v = 0)
  // after v nominal samples per pixel. Monotone in v, so a split of [0, v) into passes, ranks or
  // threads renders each pixel's samples exactly once whatever the split.
  static constexpr std::uint64_t kOne = 256;
  SampleMap() = default;
  explicit SampleMap(std::vector<std::uint32_t> rate) : rate_(std::move(rate)) {}
  std::uint32_t count(std::size_t pixel, std::uint64_t v) const {
    if (v == 0) return 0;
    const std::uint64_t n = (std::uint64_t(rate_[pixel]) * v) / kOne;
    return std::uint32_t(n < 1 ? 1 : n);
  }
  std::vector<std::uint32_t> counts(std::uint64_t v) const;
  std::size_t size() const { return rate_.size(); }
  double rate(std::size_t pixel) const { return double(rate_[pixel]) / kOne; }

 private:
  std::vector<std::uint32_t> rate_;
};

// Samples per pixel of the pilot, and the share of the samples spread uniformly (a floor that keeps
// every pixel sampled where the pilot saw nothing); the largest rate.
inline constexpr int kPilotSpp = 8;
inline constexpr double kUniformShare = 0.7, kMaxRate = 16.0;

// The allocation from a pilot film of pilot_spp samples per pixel: rate_i proportional to the pilot's
// per-sample standard deviation (the allocation that minimises the summed per-pixel variance
// sigma_i^2 / n_i under a fixed total [Cochran 1977, "Sampling Techniques", sec. 5.5, Neyman
// allocation]), its 3x3 maximum so that an edge the pilot missed in a pixel is caught by a
// neighbour, mixed with kUniformShare of uniform samples.
SampleMap allocate_samples(const Film& pilot_a, const Film& pilot_b, int pilot_spp);

}  // namespace rendeq
