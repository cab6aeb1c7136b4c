#pragma once
// Helpers shared by the integrator tests: render a scene given as JSON text, and compare images
// with tolerances derived from their own per-pixel variance.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>
#include "rendeq/bsdf/test_stats.hpp"
#include "rendeq/integrators/render.hpp"
#include "rendeq/scene/loader.hpp"

namespace rendeq::test {

inline std::string source_path(const std::string& rel) { return std::string(RENDEQ_SOURCE_DIR) + "/" + rel; }

// A path in the temporary directory that no other process running the suite uses: `name` with this
// process's id before its extension (two runs of the suite at once, two clones or two users, must not
// remove or overwrite each other's files).
inline std::filesystem::path test_temp_path(const std::string& name) {
  const std::filesystem::path n(name);
  return std::filesystem::temp_directory_path() /
         (n.stem().string() + "-" + std::to_string(::getpid()) + n.extension().string());
}

inline RenderResult render_json(const std::string& json, const RenderSettings& st) {
  auto scene = load_scene_from_string(json, "test-scene.json");
  return render(*scene, st);
}

// For block z-tests under QMC: R renders with independent seeds, spp/R samples each, so 2R
// independent randomizations (each render's two replicas, math/rng.hpp); the image is their mean and
// the variance of the mean the sample variance of the 2R replica means / 2R, with 2R - 1 degrees of
// freedom per pixel instead of the single one of Film::replica_variance [Owen, "Monte Carlo theory,
// methods and examples", ch. 17]. Independent samples render once, as render() does.
inline RenderResult render_randomized(const Scene& scene, RenderSettings st, int R) {
  if (st.sampler == SamplerKind::kIndependent) return render(scene, st);
  const int spp = st.spp / R;
  const std::uint64_t seed = st.seed;
  std::vector<std::vector<DVec3>> reps;  // 2R replica means per pixel
  RenderResult out;
  for (int r = 0; r < R; ++r) {
    st.spp = spp;
    st.seed = seed + 0x9E3779B97F4A7C15ULL * std::uint64_t(r);
    RenderResult one = render(scene, st);
    std::vector<DVec3> a(one.film.size()), b(one.film.size());
    for (std::size_t i = 0; i < one.film.size(); ++i) {
      const int n = one.pixel_spp.empty() ? spp : int(one.pixel_spp[i]);  // adaptive: the pixel's own
      for (int c = 0; c < 3; ++c) {
        const PixelSums& p = one.film.sums(i);
        a[i][c] = from_fixed(p.s[c] - p.odd[c], Film::kValueBits) / double(n - n / 2);
        b[i][c] = from_fixed(p.odd[c], Film::kValueBits) / double(n / 2);
      }
    }
    reps.push_back(std::move(a));
    reps.push_back(std::move(b));
    if (r == 0) out = std::move(one);
  }
  const double k = double(reps.size());
  for (std::size_t i = 0; i < out.image.px.size(); ++i) {
    DVec3 m(0.0), v(0.0);
    for (const auto& rep : reps) m += rep[i];
    m /= k;
    for (const auto& rep : reps) v += (rep[i] - m) * (rep[i] - m);
    out.image.px[i] = Color(m);
    out.variance.px[i] = Color(v / (k - 1.0) / k);
  }
  return out;
}

// Mean and standard error of the mean of one channel over a pixel rectangle, from the
// per-pixel variance of the mean (pixels are independent): se^2 = sum var_i / n^2.
struct RegionStat {
  double mean = 0, se = 0;
};
inline RegionStat region(const RenderResult& r, int x0, int y0, int x1, int y1, int c) {
  double s = 0, v = 0;
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      s += r.image.at(x, y)[c];
      v += r.variance.at(x, y)[c];
      ++n;
    }
  return {s / n, std::sqrt(v) / n};
}

// Two renders of the same image compared block by block (block x block pixels; the last row and
// column of blocks may be smaller), from their per-pixel variances of the mean: per block and
// channel z = (mean_a - mean_b) / sqrt(se_a^2 + se_b^2), the two-sample z statistic of independent
// means, with se^2 = sum var_i / k^2 over the block's k pixels. A block with se = 0 counts as z = 0
// if the means agree, else 1e30.
struct BlockZ {
  double z = 0;               // the largest |z|
  int bx = 0, by = 0, c = 0;  // its block and channel
  double chi2_per_dof = 0;    // mean z^2 over the blocks with se > 0
};
inline BlockZ block_z(const Image& a, const Image& var_a, const Image& b, const Image& var_b, int block) {
  BlockZ w;
  double chi2 = 0;
  int n = 0;
  for (int by = 0; by * block < a.height; ++by)
    for (int bx = 0; bx * block < a.width; ++bx)
      for (int c = 0; c < 3; ++c) {
        double sa = 0, va = 0, sb = 0, vb = 0;
        int k = 0;
        for (int y = by * block; y < std::min(a.height, (by + 1) * block); ++y)
          for (int x = bx * block; x < std::min(a.width, (bx + 1) * block); ++x, ++k) {
            sa += a.at(x, y)[c], va += var_a.at(x, y)[c];
            sb += b.at(x, y)[c], vb += var_b.at(x, y)[c];
          }
        const double se = std::sqrt(va + vb) / k, d = std::fabs(sa - sb) / k;
        double z = 0;
        if (se > 0) {
          z = d / se;
          chi2 += z * z;
          ++n;
        } else if (d > 0) {
          z = 1e30;
        }
        if (z > w.z) w = {z, bx, by, c, 0};
      }
  w.chi2_per_dof = n ? chi2 / n : 0.0;
  return w;
}
inline BlockZ block_z(const RenderResult& a, const RenderResult& b, int block) {
  return block_z(a.image, a.variance, b.image, b.variance, block);
}

// Two-sided normal quantile for a per-test level: |z| below it passes (the statistics of the BRDF
// tester, bsdf/test_stats.hpp).
inline double z_threshold(double alpha_per_test) { return bsdftest::normal_two_sided_quantile(alpha_per_test); }
// Sidak correction: per-test level for a family of T tests at overall level alpha [Sidak 1967].
inline double sidak(double alpha, double T) { return bsdftest::sidak_level(alpha, std::size_t(T)); }

}  // namespace rendeq::test
