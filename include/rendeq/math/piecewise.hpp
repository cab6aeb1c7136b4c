#pragma once
// Piecewise-constant distributions on [0,1] and [0,1]^2, sampled by inverting their CDFs
// [pbrt-v4, sec. A.4.1 (PiecewiseConstant1D) and A.5 (PiecewiseConstant2D: a marginal over rows,
// one conditional per row)]. The stored float CDF defines the distribution: a bin's probability is
// its CDF difference, so sample() and pdf() agree exactly (a bin too small for a float CDF step is
// never sampled and has pdf 0).
#include <cstdint>
#include <functional>
#include <vector>
#include "rendeq/math/vec.hpp"

namespace rendeq {

class PiecewiseConstant1D {
 public:
  PiecewiseConstant1D() = default;
  // f: n >= 1 non-negative finite values. All zero: uniform (integral() then says 0).
  explicit PiecewiseConstant1D(const double* f, int n);
  int size() const { return n_; }
  double integral() const { return integral_; }  // of the function over [0,1]: sum f / n
  // The bin's probability times n: the density on [0,1] within bin i.
  float pdf_bin(int i) const { return (cdf_[std::size_t(i) + 1] - cdf_[std::size_t(i)]) * float(n_); }
  // x in [0,1) for u in [0,1): bin `bin`, density pdf.
  float sample(float u, float& pdf, int& bin) const;

 private:
  int n_ = 0;
  double integral_ = 0.0;
  std::vector<float> cdf_;  // n + 1 entries, 0 ... 1
};

class PiecewiseConstant2D {
 public:
  PiecewiseConstant2D() = default;
  // f(x, y) for columns x < nx and rows y < ny, rows built in parallel (oneTBB).
  PiecewiseConstant2D(int nx, int ny, const std::function<double(int x, int y)>& f);
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double integral() const { return marginal_.integral(); }
  // (x, y) in [0,1)^2 from u (u.y picks the row, u.x the column); pdf the density on [0,1]^2 and the
  // bin's column and row. False when the function is zero everywhere.
  bool sample(Vec2 u, Vec2& p, float& pdf, int& col, int& row) const;
  // The density on [0,1]^2 in bin (col, row).
  float pdf(int col, int row) const;

 private:
  int nx_ = 0, ny_ = 0;
  std::vector<PiecewiseConstant1D> rows_;
  PiecewiseConstant1D marginal_;
};

}  // namespace rendeq
