// Piecewise-constant 1D and 2D distributions (include/rendeq/math/piecewise.hpp).
#include "rendeq/math/piecewise.hpp"
#include <tbb/parallel_for.h>
#include <algorithm>

namespace rendeq {

PiecewiseConstant1D::PiecewiseConstant1D(const double* f, int n) : n_(n), cdf_(std::size_t(n) + 1) {
  // Running sum in double, normalised [pbrt-v4, sec. A.4.1]; a zero function becomes uniform.
  std::vector<double> c(std::size_t(n) + 1, 0.0);
  for (int i = 0; i < n; ++i) c[std::size_t(i) + 1] = c[std::size_t(i)] + f[i];
  const double total = c[std::size_t(n)];
  integral_ = total / n;
  for (int i = 0; i <= n; ++i) cdf_[std::size_t(i)] = total > 0.0 ? float(c[std::size_t(i)] / total) : float(i) / float(n);
  cdf_[0] = 0.f;
  cdf_[std::size_t(n)] = 1.f;
}

float PiecewiseConstant1D::sample(float u, float& pdf, int& bin) const {
  // The bin with cdf[bin] <= u < cdf[bin + 1] (bins of zero width are skipped), then linear within it.
  const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u);
  bin = std::clamp(int(it - cdf_.begin()) - 1, 0, n_ - 1);
  const float lo = cdf_[std::size_t(bin)], width = cdf_[std::size_t(bin) + 1] - lo;
  const float du = width > 0.f ? std::clamp((u - lo) / width, 0.f, 1.f) : 0.5f;
  pdf = pdf_bin(bin);
  return std::min((float(bin) + du) / float(n_), 0x1.fffffep-1f);
}

PiecewiseConstant2D::PiecewiseConstant2D(int nx, int ny, const std::function<double(int, int)>& f)
    : nx_(nx), ny_(ny), rows_(std::size_t(ny)) {
  std::vector<double> row_sum(static_cast<std::size_t>(ny));
  tbb::parallel_for(0, ny, [&](int y) {
    std::vector<double> v(static_cast<std::size_t>(nx));
    for (int x = 0; x < nx; ++x) v[std::size_t(x)] = f(x, y);
    rows_[std::size_t(y)] = PiecewiseConstant1D(v.data(), nx);
    row_sum[std::size_t(y)] = rows_[std::size_t(y)].integral();
  });
  // Marginal over rows: each row's integral [pbrt-v4, sec. A.5, PiecewiseConstant2D].
  marginal_ = PiecewiseConstant1D(row_sum.data(), ny);
}

bool PiecewiseConstant2D::sample(Vec2 u, Vec2& p, float& pdf, int& col, int& row) const {
  if (!(marginal_.integral() > 0.0)) return false;
  float pdf_row = 0.f, pdf_col = 0.f;
  p.y = marginal_.sample(u.y, pdf_row, row);
  p.x = rows_[std::size_t(row)].sample(u.x, pdf_col, col);
  pdf = pdf_row * pdf_col;  // p(x, y) = p(y) p(x | y)
  return pdf > 0.f;
}

float PiecewiseConstant2D::pdf(int col, int row) const {
  if (!(marginal_.integral() > 0.0)) return 0.f;
  return marginal_.pdf_bin(row) * rows_[std::size_t(row)].pdf_bin(col);
}

}  // namespace rendeq
