#pragma once
// Image error metrics (docs/local-models.md, "Comparing images"); the false-colour error map is
// io/heatmap.hpp.
// One set of definitions for compare, converge and --target-error. With a = the test image,
// b = the reference, over the N finite values of a channel (or all three channels pooled):
//   MSE = mean (a-b)^2,  RMSE = sqrt(MSE),  relative RMSE = RMSE / mean(b),
//   relMSE = mean (a-b)^2 / (b^2 + 0.01),  MAE = mean |a-b|,
//   PSNR = 10 log10(1 / MSE') with MSE' the MSE of both images clamped to [0, 1] (peak 1).
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <nlohmann/json.hpp>
#include "rendeq/film/image.hpp"

namespace rendeq {

struct ErrorStats {
  double mse = 0.0, rmse = 0.0, rel_rmse = 0.0, relmse = 0.0, mae = 0.0;
  double psnr = 0.0;  // +inf when the clamped images are equal
  double mean = 0.0, mean_ref = 0.0, max_abs = 0.0;
  std::uint64_t count = 0;  // values used
};

struct ImageMetrics {
  int width = 0, height = 0;
  std::array<ErrorStats, 3> channel;  // R, G, B
  ErrorStats overall;                 // the three channels pooled
  std::uint64_t nonfinite = 0;        // values skipped because a or b is NaN/Inf (per channel value)
};

// The images differ in size: what() names both sizes.
struct SizeMismatch : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Relative-MSE denominator offset: (a-b)^2 / (b^2 + kRelMseEpsilon) [Rousselle, Knaus & Zwicker
// 2011, "Adaptive Sampling and Reconstruction using Greedy Error Minimization", ACM TOG 30(6)].
inline constexpr double kRelMseEpsilon = 0.01;

// Throws SizeMismatch for images of different sizes.
ImageMetrics compare_images(const Image& a, const Image& ref);
nlohmann::json metrics_json(const ImageMetrics& m);

// The per-pixel error the heatmap shows: mean over the channels of |a - b|.
Image abs_error_image(const Image& a, const Image& ref);

}  // namespace rendeq
