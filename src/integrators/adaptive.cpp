#include "rendeq/integrators/adaptive.hpp"
#include <algorithm>
#include <cmath>

namespace rendeq {

std::vector<std::uint32_t> SampleMap::counts(std::uint64_t v) const {
  std::vector<std::uint32_t> n(rate_.size());
  for (std::size_t i = 0; i < n.size(); ++i) n[i] = count(i, v);
  return n;
}

namespace {
// Per pixel, the standard deviation of one sample (the mean over the channels of the variance).
std::vector<double> sample_sigma(const Film& pilot, int spp) {
  const Image var = pilot.variance(std::uint64_t(spp));  // of the mean: times n per sample
  std::vector<double> sigma(pilot.size());
  for (std::size_t i = 0; i < sigma.size(); ++i) {
    const Color& v = var.px[i];
    sigma[i] = std::sqrt(double(spp) * (double(v.x) + double(v.y) + double(v.z)) / 3.0);
  }
  return sigma;
}
}  // namespace

SampleMap allocate_samples(const Film& pilot_a, const Film& pilot_b, int pilot_spp) {
  const int W = pilot_a.width(), H = pilot_a.height();
  std::vector<double> sigma = sample_sigma(pilot_a, pilot_spp);
  const std::vector<double> sigma_b = sample_sigma(pilot_b, pilot_spp);
  for (std::size_t i = 0; i < sigma.size(); ++i) sigma[i] = std::min(sigma[i], sigma_b[i]);
  std::vector<double> wide(sigma.size());
  double sum = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double m = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < W && yy < H) m = std::max(m, sigma[std::size_t(yy) * W + xx]);
        }
      wide[std::size_t(y) * W + x] = m;
      sum += m;
    }
  const double mean = sum / double(std::max<std::size_t>(1, wide.size()));
  std::vector<std::uint32_t> rate(wide.size());
  for (std::size_t i = 0; i < rate.size(); ++i) {
    double r = 1.0;
    if (mean > 0 && std::isfinite(mean)) r = kUniformShare + (1.0 - kUniformShare) * wide[i] / mean;
    r = std::min(r, kMaxRate);
    rate[i] = std::uint32_t(std::lround(r * double(SampleMap::kOne)));
  }
  return SampleMap(std::move(rate));
}

}  // namespace rendeq
