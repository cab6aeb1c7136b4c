// Image error metrics (definitions in include/rendeq/film/metrics.hpp).
#include "rendeq/film/metrics.hpp"
#include <algorithm>
#include <cmath>
#include <limits>

namespace rendeq {

namespace {

struct Acc {
  double se = 0.0, se_clamped = 0.0, rel = 0.0, ae = 0.0, sum = 0.0, sum_ref = 0.0, max_abs = 0.0;
  std::uint64_t n = 0;
  void add(double a, double b) {
    double d = a - b;
    se += d * d;
    rel += d * d / (b * b + kRelMseEpsilon);
    ae += std::fabs(d);
    double dc = std::clamp(a, 0.0, 1.0) - std::clamp(b, 0.0, 1.0);
    se_clamped += dc * dc;
    sum += a;
    sum_ref += b;
    max_abs = std::max(max_abs, std::fabs(d));
    ++n;
  }
  void merge(const Acc& o) {
    se += o.se, se_clamped += o.se_clamped, rel += o.rel, ae += o.ae, sum += o.sum, sum_ref += o.sum_ref;
    max_abs = std::max(max_abs, o.max_abs);
    n += o.n;
  }
  ErrorStats stats() const {
    ErrorStats s;
    s.count = n;
    if (n == 0) return s;
    const double N = double(n);
    s.mse = se / N;
    s.rmse = std::sqrt(s.mse);
    s.mean = sum / N;
    s.mean_ref = sum_ref / N;
    s.rel_rmse = s.mean_ref != 0.0 ? s.rmse / s.mean_ref : (s.rmse == 0.0 ? 0.0 : std::numeric_limits<double>::infinity());
    s.relmse = rel / N;
    s.mae = ae / N;
    double mc = se_clamped / N;
    // Peak signal-to-noise ratio with peak 1 [Huynh-Thu & Ghanbari 2008, "Scope of validity of PSNR", Electron. Lett. 44(13)].
    s.psnr = mc > 0.0 ? 10.0 * std::log10(1.0 / mc) : std::numeric_limits<double>::infinity();
    s.max_abs = max_abs;
    return s;
  }
};

nlohmann::json stats_to_json(const ErrorStats& s) {
  // JSON has no infinity: an infinite PSNR (identical images) or relative RMSE (black reference) is null.
  auto num = [](double v) -> nlohmann::json { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"mse", num(s.mse)},   {"rmse", num(s.rmse)}, {"rel_rmse", num(s.rel_rmse)}, {"relmse", num(s.relmse)},
          {"mae", num(s.mae)},   {"psnr", num(s.psnr)}, {"mean", num(s.mean)},         {"mean_ref", num(s.mean_ref)},
          {"max_abs", num(s.max_abs)}, {"count", s.count}};
}

void check_sizes(const Image& a, const Image& ref) {
  if (a.width != ref.width || a.height != ref.height)
    throw SizeMismatch("images of different sizes: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                       " and reference " + std::to_string(ref.width) + "x" + std::to_string(ref.height));
}

}  // namespace

ImageMetrics compare_images(const Image& a, const Image& ref) {
  check_sizes(a, ref);
  ImageMetrics m;
  m.width = a.width;
  m.height = a.height;
  Acc ch[3], all;
  for (std::size_t i = 0; i < a.px.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      double va = a.px[i][c], vb = ref.px[i][c];
      if (!std::isfinite(va) || !std::isfinite(vb)) {
        ++m.nonfinite;
        continue;
      }
      ch[c].add(va, vb);
    }
  for (int c = 0; c < 3; ++c) {
    m.channel[c] = ch[c].stats();
    all.merge(ch[c]);
  }
  m.overall = all.stats();
  return m;
}

nlohmann::json metrics_json(const ImageMetrics& m) {
  nlohmann::json j;
  j["width"] = m.width;
  j["height"] = m.height;
  j["overall"] = stats_to_json(m.overall);
  j["channels"] = {{"R", stats_to_json(m.channel[0])}, {"G", stats_to_json(m.channel[1])}, {"B", stats_to_json(m.channel[2])}};
  j["nonfinite"] = m.nonfinite;
  j["definitions"] = {{"rmse", "sqrt(mean((a-b)^2))"},
                      {"rel_rmse", "rmse / mean(b)"},
                      {"relmse", "mean((a-b)^2 / (b^2 + 0.01))"},
                      {"mae", "mean(|a-b|)"},
                      {"psnr", "10 log10(1 / mean((clamp(a,0,1) - clamp(b,0,1))^2)); null if infinite"},
                      {"b", "the reference (second image)"}};
  return j;
}

Image abs_error_image(const Image& a, const Image& ref) {
  check_sizes(a, ref);
  Image e(a.width, a.height);
  for (std::size_t i = 0; i < a.px.size(); ++i) {
    Vec3 d = glm::abs(a.px[i] - ref.px[i]);
    e.px[i] = Color((d.x + d.y + d.z) / 3.f);
  }
  return e;
}

}  // namespace rendeq
