#pragma once
// The reports of rendeq converge (docs/accuracy.md, "The convergence study"): the CSV of every point, the
// markdown table and summary.json, made from the finished study.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include "rendeq/analysis/convergence.hpp"
#include "cli/text_blocks.hpp"
#include "rendeq/integrators/render.hpp"

namespace rendeq::cli {

// One curve of the study: an estimator with a sampler.
struct Series {
  std::string name, estimator, sampler;
  Estimator est = Estimator::kMis;
  IntegratorKind integrator = IntegratorKind::kPath;  // bdpt, lighttrace: one series each (--integrators)
  SamplerKind kind = SamplerKind::kSobol;
  std::uint64_t index = 0;  // seeds: independent per point and series
  std::vector<ConvergencePoint> pts;
  double total = 0;
  bool done = false;
};

struct Study {
  std::string scene, origin;  // the scene file; where the reference came from
  int width = 0, height = 0;
  double ref_err = 0;         // the reference's own estimated relative RMSE
  std::vector<std::string> estimators, samplers;
  double max_time = 0;
  int max_spp = 0;
  std::uint64_t seed = 0;
  int local_spp = 0;
  std::vector<Series> series;
  std::vector<EstimatorSummary> sums;          // one per series, in the same order
  std::vector<ConvergencePoint> local_pts;     // the local models' single points
};

// "series,estimator,sampler,spp,seconds,rmse,relmse,rel_rmse", one row per point.
std::string study_csv(const Study& st);
// The table per series, the sobol/independent ratios when both ran, the local models' points: the
// blocks of convergence.md (study_markdown) and of summary.json's "blocks".
std::vector<TextBlock> study_blocks(const Study& st);
std::string study_markdown(const Study& st);
// Per series; a target not reached is null, as is the slope of fewer than two points.
nlohmann::json study_json(const Study& st);

}  // namespace rendeq::cli
