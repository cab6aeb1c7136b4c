// One pass of the render loop (render_pass.hpp). Samples are added to exact fixed-point sums
// (film.hpp), so the image is bit-identical for any thread count and pass schedule.
#include "render_pass.hpp"
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include "rendeq/math/rng.hpp"
#include "rendeq/scene/intersect.hpp"

namespace rendeq::detail {

namespace {
constexpr int kTile = 16;

// The samples [s0, s1) of one tile's pixels (with a sample map: each pixel's share of them), and its
// counters, added to the pass's totals at the end.
class TileWork {
 public:
  TileWork(const Scene& scene, PathKernel kernel, const KernelParams& kp, bool debug_nan, Film& film, int s0, int s1,
           const SampleMap* map)
      : scene_(scene), kernel_(kernel), kp_(kp), debug_nan_(debug_nan), film_(film), s0_(s0), s1_(s1), map_(map) {}

  void run(int x0, int y0, int x1, int y1, Totals& totals) {
    if (kp_.first_hit) {
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; x += 8) packet_row(x, y, std::min(8, x1 - x), totals);
    } else {
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const std::uint64_t pixel = pixel_of(x, y);
          for (int s = first(pixel); s < end(pixel); ++s) {
            const Ray ray = camera_ray(x, y, s);
            counters_.nan_vertex = -1;
            accumulate(x, y, s, kernel_(scene_, kp_, pixel, std::uint64_t(s), ray, counters_), totals);
          }
        }
    }
    totals.ext += counters_.extension_rays;
    totals.shadow += counters_.shadow_rays;
    totals.nans += nans_ + counters_.dropped_splats;
    totals.clamped += clamped_ + counters_.clamped_splats;
  }

 private:
  std::uint64_t pixel_of(int x, int y) const { return std::uint64_t(y) * std::uint64_t(scene_.camera.width) + x; }
  int first(std::uint64_t pixel) const { return map_ ? int(map_->count(pixel, std::uint64_t(s0_))) : s0_; }
  int end(std::uint64_t pixel) const { return map_ ? int(map_->count(pixel, std::uint64_t(s1_))) : s1_; }

  // Box filter: a uniform position inside the pixel (docs/path-tracer.md, "Pixel reconstruction").
  Ray camera_ray(int x, int y, int s) const {
    BounceSampler film_rng(kp_.sampler, kp_.seed, pixel_of(x, y), std::uint64_t(s), 0);
    const Vec2 j = film_rng.get2(kDimFilmX);
    return scene_.camera.generate(float(x) + j.x, float(y) + j.y);
  }

  // Camera rays as packets (docs/speed.md, "Camera-ray packets"): n <= 8 neighbouring pixels of a tile
  // row at one sample index, one rtcIntersect8 each. A packet's rays are fixed by the tile layout, the
  // sample index and the sample map, never by the pass split or the threads, so a sample's first hit
  // is the same in every render of it.
  void packet_row(int x, int y, int n, Totals& totals) {
    int lo[8], hi[8], s_min = 1 << 30, s_max = 0;
    for (int k = 0; k < n; ++k) {
      lo[k] = first(pixel_of(x + k, y)), hi[k] = end(pixel_of(x + k, y));
      s_min = std::min(s_min, lo[k]), s_max = std::max(s_max, hi[k]);
    }
    for (int s = s_min; s < s_max; ++s) {
      Ray rays[8]{};
      SurfaceHit hits[8];
      bool active[8], found[8];
      for (int k = 0; k < 8; ++k) {
        active[k] = k < n && lo[k] <= s && s < hi[k];
        if (active[k]) rays[k] = camera_ray(x + k, y, s);
      }
      intersect8(scene_, rays, active, hits, found);
      for (int k = 0; k < n; ++k) {
        if (!active[k]) continue;
        counters_.nan_vertex = -1;
        const Color L = kp_.first_hit(scene_, kp_, pixel_of(x + k, y), std::uint64_t(s), rays[k],
                                      found[k] ? &hits[k] : nullptr, counters_);
        accumulate(x + k, y, s, L, totals);
      }
    }
  }

  // A sample's radiance into the film; NaN, Inf or negative ones are dropped and count as zero
  // (docs/robustness.md, "Numerical guards").
  void accumulate(int x, int y, int s, const Color& L, Totals& totals) {
    const std::uint64_t pixel = pixel_of(x, y);
    if (is_finite(L) && L.x >= 0.f && L.y >= 0.f && L.z >= 0.f) {
      clamped_ += film_.add(pixel, L, std::uint64_t(s));
      return;
    }
    ++nans_;
    if (!debug_nan_) return;
    std::lock_guard lock(totals.nan_mutex);
    NanReport& f = totals.first_nan;
    // The first in (pixel, sample) order, whatever the thread schedule.
    const std::uint64_t fkey = pixel_of(f.x, f.y);
    if (!f.found || pixel < fkey || (pixel == fkey && std::uint64_t(s) < f.sample))
      f = NanReport{true, x, y, std::uint64_t(s), counters_.nan_vertex};
  }

  const Scene& scene_;
  PathKernel kernel_;
  const KernelParams& kp_;
  bool debug_nan_;
  Film& film_;
  int s0_, s1_;
  const SampleMap* map_;
  PathCounters counters_;
  std::uint64_t nans_ = 0, clamped_ = 0;
};
}  // namespace

bool render_pass(const Scene& scene, PathKernel kernel, const KernelParams& kp, bool debug_nan, Film& film,
                 int s0, int s1, Totals& totals, const std::atomic<bool>* cut, const SampleMap* map) {
  const int W = scene.camera.width, H = scene.camera.height;
  const int tx = (W + kTile - 1) / kTile, ty = (H + kTile - 1) / kTile;
  std::atomic<bool> skipped{false};
  tbb::parallel_for(tbb::blocked_range<int>(0, tx * ty, 1), [&](const tbb::blocked_range<int>& r) {
    for (int tile = r.begin(); tile != r.end(); ++tile) {
      if (cut && cut->load(std::memory_order_relaxed)) {
        skipped = true;
        return;
      }
      const int x0 = (tile % tx) * kTile, y0 = (tile / tx) * kTile;
      TileWork(scene, kernel, kp, debug_nan, film, s0, s1, map)
          .run(x0, y0, std::min(x0 + kTile, W), std::min(y0 + kTile, H), totals);
    }
  });
  // Splats (bdpt's connections to the camera) land in any pixel: added once the pass is done, as
  // exact integer sums, so the order of the threads does not matter (film/splat.hpp).
  if (kp.splats) kp.splats->fold_into(film);
  return !skipped.load();
}

}  // namespace rendeq::detail
