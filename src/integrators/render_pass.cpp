// One pass of the render loop (render_pass.hpp). Samples are added to exact fixed-point sums
// (film.hpp), so the image is bit-identical for any thread count and pass schedule.
#include "render_pass.hpp"
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include "rendeq/math/rng.hpp"

namespace rendeq::detail {

namespace {
constexpr int kTile = 16;
}  // namespace

bool render_pass(const Scene& scene, PathKernel kernel, const KernelParams& kp, bool debug_nan, Film& film,
                 int s0, int s1, Totals& totals, const std::atomic<bool>* cut, const SampleMap* map) {
  const Camera& cam = scene.camera;
  const int W = cam.width, H = cam.height;
  const int tx = (W + kTile - 1) / kTile, ty = (H + kTile - 1) / kTile;
  std::atomic<bool> skipped{false};
  tbb::parallel_for(tbb::blocked_range<int>(0, tx * ty, 1), [&](const tbb::blocked_range<int>& r) {
    for (int tile = r.begin(); tile != r.end(); ++tile) {
      if (cut && cut->load(std::memory_order_relaxed)) {
        skipped = true;
        return;
      }
      PathCounters counters;
      std::uint64_t nans = 0, clamped = 0;
      const int x0 = (tile % tx) * kTile, y0 = (tile / tx) * kTile;
      for (int y = y0; y < std::min(y0 + kTile, H); ++y) {
        for (int x = x0; x < std::min(x0 + kTile, W); ++x) {
          const std::uint64_t pixel = std::uint64_t(y) * W + x;
          const int a = map ? int(map->count(pixel, std::uint64_t(s0))) : s0;
          const int b = map ? int(map->count(pixel, std::uint64_t(s1))) : s1;
          for (int s = a; s < b; ++s) {
            BounceSampler film_rng(kp.sampler, kp.seed, pixel, std::uint64_t(s), 0);
            // Box filter: a uniform position inside the pixel (docs/path-tracer.md, "Pixel reconstruction").
            const Vec2 j = film_rng.get2(kDimFilmX);
            Ray ray = cam.generate(float(x) + j.x, float(y) + j.y);
            counters.nan_vertex = -1;
            Color L = kernel(scene, kp, pixel, std::uint64_t(s), ray, counters);
            if (!is_finite(L) || L.x < 0.f || L.y < 0.f || L.z < 0.f) {
              ++nans;  // dropped: counts as a zero sample (docs/robustness.md, "Numerical guards")
              if (debug_nan) {
                std::lock_guard lock(totals.nan_mutex);
                NanReport& f = totals.first_nan;
                // The first in (pixel, sample) order, whatever the thread schedule.
                std::uint64_t key = pixel, fkey = std::uint64_t(f.y) * W + f.x;
                if (!f.found || key < fkey || (key == fkey && std::uint64_t(s) < f.sample))
                  f = NanReport{true, x, y, std::uint64_t(s), counters.nan_vertex};
              }
              continue;
            }
            clamped += film.add(pixel, L, std::uint64_t(s));
          }
        }
      }
      totals.ext += counters.extension_rays;
      totals.shadow += counters.shadow_rays;
      totals.nans += nans + counters.dropped_splats;
      totals.clamped += clamped + counters.clamped_splats;
    }
  });
  // Splats (bdpt's connections to the camera) land in any pixel: added once the pass is done, as
  // exact integer sums, so the order of the threads does not matter (film/splat.hpp).
  if (kp.splats) kp.splats->fold_into(film);
  return !skipped.load();
}

}  // namespace rendeq::detail
