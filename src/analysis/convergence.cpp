#include "rendeq/analysis/convergence.hpp"
#include "rendeq/film/metrics.hpp"
#include <algorithm>
#include <cmath>

namespace rendeq {

std::string estimator_misses(const Scene& scene, Estimator e) {
  bool delta = false, specular = false;
  for (const Light& l : scene.lights) delta |= l.is_delta();
  for (const Material& m : scene.materials)
    specular |= (std::visit([](const auto& b) { return unsigned(b.flags()); }, m.bsdf) & kSpecular) != 0;
  std::string miss;
  if (e == Estimator::kBsdf && delta) miss = "light from point and directional lights (BSDF sampling never hits them)";
  else if (delta && specular)
    miss = "caustics of point/directional lights: their light reflected by a mirror onto another surface";
  return miss;
}

ConvergencePoint measure_error(const Image& img, const Image& ref, const Image& ref_variance) {
  // The metrics of compare (film/metrics.hpp), with the reference's own noise removed: E[(a-b)^2]
  // = (a - truth)^2 + var_b for an independent reference, so var_b is subtracted from each term.
  ImageMetrics m = compare_images(img, ref);
  ConvergencePoint p;
  double vref = 0, vrel = 0;
  if (ref_variance.px.size() == ref.px.size())
    for (std::size_t i = 0; i < ref.px.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        double b = ref.px[i][c], v = ref_variance.px[i][c];
        vref += v;
        vrel += v / (b * b + kRelMseEpsilon);
      }
  const double n = double(std::max<std::uint64_t>(1, m.overall.count));
  double mse = std::max(0.0, m.overall.mse - vref / n);
  p.rmse = std::sqrt(mse);
  p.relmse = std::max(0.0, m.overall.relmse - vrel / n);
  p.rel_rmse = m.overall.mean_ref > 0 ? p.rmse / m.overall.mean_ref : 0.0;
  return p;
}

EstimatorSummary summarize(const std::string& estimator, const std::vector<ConvergencePoint>& pts,
                           const std::string& misses) {
  EstimatorSummary s;
  s.estimator = estimator;
  s.biased = !misses.empty();
  s.misses = misses;
  // Least-squares fit of log error against log time over the points with a positive error.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  std::vector<double> eff;
  for (const auto& p : pts) {
    if (!(p.rel_rmse > 0) || !(p.seconds > 0)) continue;
    double x = std::log(p.seconds), y = std::log(p.rel_rmse);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
    eff.push_back(1.0 / (p.rmse * p.rmse * p.seconds));
  }
  if (n >= 2 && n * sxx - sx * sx > 0) s.slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), s.fitted = n;
  if (!eff.empty()) {
    std::sort(eff.begin(), eff.end());
    s.efficiency = eff[eff.size() / 2];
  }
  const double targets[4] = {0.10, 0.05, 0.02, 0.01};
  for (int k = 0; k < 4; ++k)
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (pts[i].rel_rmse <= targets[k]) {
        // Interpolated on the log-log segment from the previous point.
        if (i > 0 && pts[i - 1].rel_rmse > targets[k] && pts[i].rel_rmse > 0) {
          double x0 = std::log(pts[i - 1].seconds), x1 = std::log(pts[i].seconds);
          double y0 = std::log(pts[i - 1].rel_rmse), y1 = std::log(pts[i].rel_rmse);
          double t = (std::log(targets[k]) - y0) / (y1 - y0);
          s.time_to[k] = std::exp(x0 + t * (x1 - x0));
        } else {
          s.time_to[k] = pts[i].seconds;
        }
        break;
      }
  return s;
}

}  // namespace rendeq
