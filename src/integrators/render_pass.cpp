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
      // A sample's radiance into the film; NaN, Inf or negative ones are dropped and count as zero.
      auto accumulate = [&](int x, int y, std::uint64_t pixel, int s, const Color& L) {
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
          return;
        }
        clamped += film.add(pixel, L, std::uint64_t(s));
      };
      // Box filter: a uniform position inside the pixel (docs/path-tracer.md, "Pixel reconstruction").
      auto camera_ray = [&](int x, int y, std::uint64_t pixel, int s) {
        BounceSampler film_rng(kp.sampler, kp.seed, pixel, std::uint64_t(s), 0);
        const Vec2 j = film_rng.get2(kDimFilmX);
        return cam.generate(float(x) + j.x, float(y) + j.y);
      };
      // Camera rays as packets (docs/speed.md, "Camera-ray packets"): n <= 8 neighbouring pixels of a
      // tile row at one sample index, one rtcIntersect8 each. A packet's rays are fixed by the tile
      // layout and the sample index (and the sample map), never by the pass split or the threads, so
      // a sample's first hit is the same in every render of it.
      auto packet_row = [&](int x, int y, int n) {
        int lo[8], hi[8], s_min = 1 << 30, s_max = 0;
        for (int k = 0; k < n; ++k) {
          const std::uint64_t pixel = std::uint64_t(y) * W + (x + k);
          lo[k] = map ? int(map->count(pixel, std::uint64_t(s0))) : s0;
          hi[k] = map ? int(map->count(pixel, std::uint64_t(s1))) : s1;
          s_min = std::min(s_min, lo[k]), s_max = std::max(s_max, hi[k]);
        }
        for (int s = s_min; s < s_max; ++s) {
          Ray rays[8]{};
          SurfaceHit hits[8];
          bool active[8], found[8];
          for (int k = 0; k < 8; ++k) {
            active[k] = k < n && lo[k] <= s && s < hi[k];
            if (active[k]) rays[k] = camera_ray(x + k, y, std::uint64_t(y) * W + (x + k), s);
          }
          intersect8(scene, rays, active, hits, found);
          for (int k = 0; k < n; ++k) {
            if (!active[k]) continue;
            const std::uint64_t pixel = std::uint64_t(y) * W + (x + k);
            counters.nan_vertex = -1;
            accumulate(x + k, y, pixel, s,
                       kp.first_hit(scene, kp, pixel, std::uint64_t(s), rays[k], found[k] ? &hits[k] : nullptr, counters));
          }
        }
      };
      const int x1 = std::min(x0 + kTile, W), y1 = std::min(y0 + kTile, H);
      if (kp.first_hit) {
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; x += 8) packet_row(x, y, std::min(8, x1 - x));
      } else {
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) {
            const std::uint64_t pixel = std::uint64_t(y) * W + x;
            const int a = map ? int(map->count(pixel, std::uint64_t(s0))) : s0;
            const int b = map ? int(map->count(pixel, std::uint64_t(s1))) : s1;
            for (int s = a; s < b; ++s) {
              const Ray ray = camera_ray(x, y, pixel, s);
              counters.nan_vertex = -1;
              accumulate(x, y, pixel, s, kernel(scene, kp, pixel, std::uint64_t(s), ray, counters));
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
