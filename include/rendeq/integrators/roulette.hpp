#pragma once
// Russian roulette's survival probability, one rule for the path tracer and bdpt's two subpaths
// (docs/path-tracer.md, "Russian roulette"; docs/bdpt.md, "The estimator"): a scale times the
// max-channel throughput, capped at kRouletteMaxSurvival so that even albedo-1 paths end; the caller
// divides by it, which keeps the estimator unbiased [Arvo & Kirk 1990; pbrt-v4, sec. 13.4.4]. A scale
// above 1 keeps paths whose expected contribution is still worth their cost [Rath et al. 2022, "EARS:
// Efficiency-Aware Russian Roulette and Splitting", sec. 3]; each integrator's scale is measured.
#include <algorithm>

namespace rendeq {

inline constexpr float kRouletteMaxSurvival = 0.95f;

// q = min(scale * throughput, kRouletteMaxSurvival); throughput: its max channel, without the eta^2
// radiance scaling of refraction (which the caller undoes).
inline float roulette_survival(float throughput, float scale) {
  return std::min(scale * throughput, kRouletteMaxSurvival);
}

}  // namespace rendeq
