#include "rendeq/film/film.hpp"
#include <cmath>

namespace rendeq {

Image Film::mean(std::uint64_t n) const {
  Image img(width_, height_);
  if (n == 0) return img;
  for (std::size_t i = 0; i < px_.size(); ++i)
    for (int c = 0; c < 3; ++c) img.px[i][c] = float(from_fixed(px_[i].s[c], kValueBits) / double(n));
  return img;
}

Image Film::variance(std::uint64_t n) const {
  Image img(width_, height_);
  if (n < 2) return img;
  const double dn = double(n);
  for (std::size_t i = 0; i < px_.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      double m = from_fixed(px_[i].s[c], kValueBits) / dn;
      double m2 = from_fixed(px_[i].s2[c], kSquareBits) / dn;
      // Unbiased sample variance, divided by n for the variance of the mean.
      double var = std::max(0.0, (m2 - m * m) * dn / (dn - 1.0)) / dn;
      img.px[i][c] = float(var);
    }
  return img;
}

Image Film::replica_variance(std::uint64_t n) const {
  Image img(width_, height_);
  if (n < 2) return img;
  const double n_odd = double(n / 2), n_even = double(n - n / 2);
  for (std::size_t i = 0; i < px_.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      double odd = from_fixed(px_[i].odd[c], kValueBits);
      double even = from_fixed(px_[i].s[c] - px_[i].odd[c], kValueBits);
      double d = even / n_even - odd / n_odd;
      img.px[i][c] = float(0.25 * d * d);
    }
  return img;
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
