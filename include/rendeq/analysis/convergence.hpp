#pragma once
// The convergence study: error against time for each (estimator, sampler) series at doubling sample
// counts (docs/accuracy.md, "What accuracy costs").
#include <string>
#include <vector>
#include "rendeq/film/image.hpp"
#include "rendeq/integrators/render.hpp"

namespace rendeq {

struct ConvergencePoint {
  std::string estimator;  // "mis", "nee", "bsdf", or a local model's name
  std::string sampler;    // "sobol" or "independent" (math/rng.hpp, sampler_name)
  int spp = 0;
  double seconds = 0, rmse = 0, relmse = 0, rel_rmse = 0;
};

// The summary of one series (one estimator with one sampler).
struct EstimatorSummary {
  std::string estimator;      // the series' name ("mis", or "mis/sobol" when several samplers are compared)
  std::string sampler;
  bool biased = false;
  std::string misses;         // what a biased estimator cannot reach
  double slope = 0;           // least-squares slope of log(rel RMSE) against log(seconds)
  int fitted = 0;             // points in that fit (the slope is meaningful only with 2 or more)
  double time_to[4] = {-1, -1, -1, -1};  // seconds to reach 10%, 5%, 2%, 1% relative RMSE (-1: not reached)
  double efficiency = 0;      // 1 / (MSE * seconds), median over the points
};

// Which light transport an estimator cannot reach in this scene ("" if it is unbiased here).
std::string estimator_misses(const Scene& scene, Estimator e);

// Errors of an image against a reference whose own per-pixel variance (may be empty) is removed
// from the MSE, so the reference's noise does not count as error.
ConvergencePoint measure_error(const Image& img, const Image& ref, const Image& ref_variance);

EstimatorSummary summarize(const std::string& estimator, const std::vector<ConvergencePoint>& pts,
                           const std::string& misses);

}  // namespace rendeq
