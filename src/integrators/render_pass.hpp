#pragma once
// One pass of the render loop (render.cpp): samples [s0, s1) of every pixel, tiles in parallel.
#include <atomic>
#include <cstdint>
#include <mutex>
#include "rendeq/integrators/render.hpp"
#include "rendeq/integrators/adaptive.hpp"

namespace rendeq::detail {

// Counts over a render, summed by the tiles of its passes.
struct Totals {
  std::atomic<std::uint64_t> ext{0}, shadow{0}, nans{0}, clamped{0};
  std::mutex nan_mutex;
  NanReport first_nan;
};

// Renders samples [s0, s1) of every pixel into the film (with a sample map: samples
// [map.count(s0), map.count(s1)) of each pixel). If `cut` is set while it runs, the tiles not yet
// started are skipped and it returns false (the film then holds an incomplete pass).
bool render_pass(const Scene& scene, PathKernel kernel, const KernelParams& kp, bool debug_nan, Film& film,
                 int s0, int s1, Totals& totals, const std::atomic<bool>* cut, const SampleMap* map);

}  // namespace rendeq::detail
