#pragma once
// The directional albedo of single-scattering GGX with F = 1, E(mu, alpha), and its cosine-weighted
// mean E_avg(alpha) = 2 int_0^1 E(mu) mu dmu: the tables of Kulla-Conty energy compensation [Kulla &
// Conty 2017, "Revisiting Physically Based Shading at Imageworks", SIGGRAPH course, slides 16-18]
// (Ggx's `multiscatter`, bsdf/ggx.hpp). Computed once, on first use, by quadrature over the visible
// normals: E = int G2 / G1(wo) dD_wo(h) over the h whose reflection lies above the horizon [Heitz
// 2018, eq. 17: f cos_i / p = F G2 / G1(wo)], at 64 x 64 cell centres of (u1, u2) per node.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include "rendeq/bsdf/ggx_microfacet.hpp"

namespace rendeq {

class GgxEnergy {
 public:
  // Nodes: alpha_j = j / (kNodes - 1); mu_i = (i / (kNodes - 1))^2, denser at grazing, where E(mu)
  // falls like 1 - mu ln(1 / mu) (GGX at alpha = 1) and a uniform grid is off by 6e-3.
  static constexpr int kNodes = 32;
  static constexpr int kCells = 64;    // quadrature cells per node in each of u1, u2
  static constexpr double kMin = 1e-3;  // the first node of mu and of alpha (0 itself is singular)

  static const GgxEnergy& get() {
    static const GgxEnergy table;
    return table;
  }
  // E(mu, alpha), bilinear between the nodes; mu and alpha clamped to [0, 1].
  double albedo(double mu, double alpha) const {
    auto [i, fi] = cell(mu, true);
    auto [j, fj] = cell(alpha, false);
    const double a = e_[i][j] + fi * (e_[i + 1][j] - e_[i][j]);
    const double b = e_[i][j + 1] + fi * (e_[i + 1][j + 1] - e_[i][j + 1]);
    return a + fj * (b - a);
  }
  // E_avg(alpha) of the bilinear E (so that the compensation lobe integrates to what it should).
  double average(double alpha) const {
    auto [j, fj] = cell(alpha, false);
    return avg_[j] + fj * (avg_[j + 1] - avg_[j]);
  }

 private:
  GgxEnergy();  // the quadrature (src/bsdf/ggx_energy.cpp)
  static double node(int i, bool mu) {
    const double t = double(i) / double(kNodes - 1);
    return std::max(kMin, mu ? t * t : t);
  }
  // The interval [node(i), node(i+1)] holding x and the fraction along it (below the first node: 0).
  static std::pair<int, double> cell(double x, bool mu) {
    x = std::clamp(x, 0.0, 1.0);
    const double t = (mu ? std::sqrt(x) : x) * double(kNodes - 1);
    const int i = std::min(kNodes - 2, int(t));
    const double lo = node(i, mu), hi = node(i + 1, mu);
    return {i, std::clamp((x - lo) / (hi - lo), 0.0, 1.0)};
  }
  std::array<std::array<double, kNodes>, kNodes> e_{};
  std::array<double, kNodes> avg_{};
};

}  // namespace rendeq
