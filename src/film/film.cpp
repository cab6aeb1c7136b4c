#include "rendeq/film/film.hpp"
#include <cmath>

namespace rendeq {

// `n(i)` is the sample count of pixel i (the same for every pixel, or adaptive).
template <class Count>
Image Film::mean_of(Count n) const {
  Image img(width_, height_);
  for (std::size_t i = 0; i < px_.size(); ++i) {
    const double dn = double(n(i));
    if (dn == 0) continue;
    for (int c = 0; c < 3; ++c) img.px[i][c] = float(from_fixed(px_[i].s[c], kValueBits) / dn);
  }
  return img;
}

template <class Count>
Image Film::variance_of(Count n) const {
  Image img(width_, height_);
  for (std::size_t i = 0; i < px_.size(); ++i) {
    const double dn = double(n(i));
    if (dn < 2) continue;
    for (int c = 0; c < 3; ++c) {
      double m = from_fixed(px_[i].s[c], kValueBits) / dn;
      double m2 = from_fixed(px_[i].s2[c], kSquareBits) / dn;
      // Unbiased sample variance, divided by n for the variance of the mean.
      double var = std::max(0.0, (m2 - m * m) * dn / (dn - 1.0)) / dn;
      img.px[i][c] = float(var);
    }
  }
  return img;
}

template <class Count>
Image Film::replica_variance_of(Count n) const {
  Image img(width_, height_);
  for (std::size_t i = 0; i < px_.size(); ++i) {
    const std::uint64_t ni = n(i);
    if (ni < 2) continue;
    const double n_odd = double(ni / 2), n_even = double(ni - ni / 2);
    for (int c = 0; c < 3; ++c) {
      double odd = from_fixed(px_[i].odd[c], kValueBits);
      double even = from_fixed(px_[i].s[c] - px_[i].odd[c], kValueBits);
      double d = even / n_even - odd / n_odd;
      img.px[i][c] = float(0.25 * d * d);
    }
  }
  return img;
}

Image Film::mean(std::uint64_t n) const { return mean_of([n](std::size_t) { return n; }); }
Image Film::variance(std::uint64_t n) const { return variance_of([n](std::size_t) { return n; }); }
Image Film::replica_variance(std::uint64_t n) const { return replica_variance_of([n](std::size_t) { return n; }); }
Image Film::mean(const std::vector<std::uint32_t>& n) const {
  return mean_of([&n](std::size_t i) { return std::uint64_t(n[i]); });
}
Image Film::variance(const std::vector<std::uint32_t>& n) const {
  return variance_of([&n](std::size_t i) { return std::uint64_t(n[i]); });
}
Image Film::replica_variance(const std::vector<std::uint32_t>& n) const {
  return replica_variance_of([&n](std::size_t i) { return std::uint64_t(n[i]); });
}

double estimated_relative_rmse(const Image& mean, const Image& variance) {
  double v = 0, m = 0;
  for (std::size_t i = 0; i < mean.px.size(); ++i)
    for (int c = 0; c < 3; ++c) v += variance.px[i][c], m += mean.px[i][c];
  const double n = 3.0 * double(mean.px.size());
  if (!(m > 0)) return 0.0;
  return std::sqrt(v / n) / (m / n);
}

}  // namespace rendeq
