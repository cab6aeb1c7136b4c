// The tables of GgxEnergy (include/rendeq/bsdf/ggx_energy.hpp), computed once on first use.
#include "rendeq/bsdf/ggx_energy.hpp"

namespace rendeq {

GgxEnergy::GgxEnergy() {
  for (int j = 0; j < kNodes; ++j) {
    const double alpha = node(j, false);
    const GgxMicrofacets m{alpha, alpha};
    for (int i = 0; i < kNodes; ++i) {
      const double mu = node(i, true);
      const DVec3 wo(std::sqrt(std::max(0.0, 1.0 - mu * mu)), 0.0, mu);
      const double lo = m.lambda(wo);
      double sum = 0.0;
      for (int a = 0; a < kCells; ++a)
        for (int b = 0; b < kCells; ++b) {
          const Vec2 u(float((a + 0.5) / kCells), float((b + 0.5) / kCells));
          const DVec3 h = m.sample_visible_normal(wo, u);
          const DVec3 wi = 2.0 * glm::dot(wo, h) * h - wo;
          if (wi.z > 0.0) sum += (1.0 + lo) / (1.0 + lo + m.lambda(wi));
        }
      e_[i][j] = std::min(1.0, sum / double(kCells * kCells));
    }
  }
  // E_avg = 2 int E mu dmu of the interpolated E at each alpha node (midpoint rule, 4096 points).
  for (int j = 0; j < kNodes; ++j) {
    constexpr int kM = 4096;
    double sum = 0.0;
    for (int i = 0; i < kM; ++i) {
      const double mu = (i + 0.5) / kM;
      sum += albedo(mu, node(j, false)) * mu;
    }
    avg_[j] = std::min(1.0, 2.0 * sum / kM);
  }
}

}  // namespace rendeq
