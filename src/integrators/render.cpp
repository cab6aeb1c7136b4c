// The render loop: progressive passes over the whole image; within a pass, tiles in parallel
// (oneTBB). Samples are added to exact fixed-point sums (film.hpp), so the image is bit-identical
// for any thread count and pass schedule.
#include <tbb/global_control.h>
#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include "rendeq/integrators/render.hpp"
#include "rendeq/integrators/adaptive.hpp"
#include "rendeq/integrators/bdpt.hpp"
#include "rendeq/integrators/local.hpp"
#include "rendeq/math/rng.hpp"
#include "render_pass.hpp"

namespace rendeq {

namespace {
using detail::render_pass;
using detail::Totals;
// Passes are sized to take about this long, so Ctrl-C, --time and --target-error act promptly.
constexpr double kPassSeconds = 0.5;

using Clock = std::chrono::steady_clock;

class ProgressBar {
 public:
  explicit ProgressBar(bool on) : on_(on && isatty(2)) {}
  // frac in [0,1]; eta < 0: unknown
  void show(double frac, double elapsed, double eta, int spp) {
    if (!on_) return;
    int bars = int(std::clamp(frac, 0.0, 1.0) * 40);
    std::fprintf(stderr, "\r[%-40.*s] %5.1f%%  %5d spp  %7.1fs  ETA %7.1fs ", bars,
                 "========================================", 100.0 * frac, spp, elapsed, std::max(0.0, eta));
    std::fflush(stderr);
  }
  void done() {
    if (on_) std::fprintf(stderr, "\n");
  }

 private:
  bool on_;
};

// One process rendering everything.
class SoloShare final : public SampleShare {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  int broadcast(int v) override { return v; }
  bool any(bool v) override { return v; }
  void reduce_film(Film&) override {}
  void reduce_sum(std::uint64_t*, int) override {}
  std::vector<double> gather(double v) override { return {v}; }
};

}  // namespace

// The render's depth limit: st.max_depth (--max-depth and --effects max-depth=D, combined by the
// caller), and at most 1 for the direct integrator.
int depth_limit(const RenderSettings& st) {
  return st.integrator == IntegratorKind::kDirect ? min_depth(1, st.max_depth) : st.max_depth;
}

std::vector<std::string> integrator_warnings(const Scene& scene, IntegratorKind k) {
  if (k == IntegratorKind::kLocal) return local_warnings(scene);
  if (k == IntegratorKind::kLightTrace) return light_trace_warnings(scene);
  return {};
}

EffectPlan render_plan(const Scene& scene, const RenderSettings& st) {
  return plan_effects(scene, st.estimator, depth_limit(st), st.effects);
}

Image error_variance(const Film& film, std::uint64_t n, SamplerKind sampler) {
  return sampler == SamplerKind::kSobol ? film.replica_variance(n) : film.variance(n);
}
Image error_variance(const Film& film, const std::vector<std::uint32_t>& n, SamplerKind sampler) {
  return sampler == SamplerKind::kSobol ? film.replica_variance(n) : film.variance(n);
}

namespace {

struct Setup {
  EffectPlan plan;
  PathKernel kernel = nullptr;
  KernelParams kp;
  const SampleMap* map = nullptr;  // adaptive sampling
  double pilot_seconds = 0;
  std::unique_ptr<SplatFilm> splats;  // bdpt
  std::unique_ptr<std::vector<std::uint8_t>> split_mask;  // bdpt: where its splits run (bdpt_split_mask)
  // The film's error estimate: bdpt's splats have no per-sample squares, so its error comes from
  // the replicas (even and odd samples) whatever the sampler (film/splat.hpp).
  bool replica_error = false;
};

// The mean image and its error variance of a film after `done` samples per pixel (adaptive: per the map).
void image_of(const Film& film, int done, const Setup& su, SamplerKind sampler, Image& mean, Image& var) {
  if (su.replica_error) sampler = SamplerKind::kSobol;
  if (su.map) {
    const std::vector<std::uint32_t> n = su.map->counts(std::uint64_t(done));
    mean = film.mean(n);
    var = error_variance(film, n, sampler);
  } else {
    mean = film.mean(std::uint64_t(done));
    var = error_variance(film, std::uint64_t(done), sampler);
  }
}

// Bidirectional path tracing: its kernel over the whole depth (no effect restrictions: it refuses
// them), with a splat film for its connections to the camera.
Setup make_bdpt_setup(const Scene& scene, const RenderSettings& st, PathKernel bdpt, Setup su) {
  check_bdpt_settings(scene, st);
  if (st.texture_filter == TextureFilter::kTrilinear)
    throw std::invalid_argument("render(): bdpt and lighttrace have no camera-ray footprint: the trilinear texture filter "
                                "is for the path tracer and the local models (docs/textures.md, \"Mip-mapping\")");
  su.kp.light_only = st.integrator == IntegratorKind::kLightTrace;
  su.kernel = bdpt ? bdpt : bdpt_kernel;
  su.kp.seed = st.seed;
  su.kp.sampler = st.sampler;
  su.kp.debug_nan = st.debug_nan;
  su.kp.max_depth = depth_limit(st);
  su.splats = std::make_unique<SplatFilm>(scene.camera.width, scene.camera.height);
  su.kp.splats = su.splats.get();
  if (!su.kp.light_only) {
    su.split_mask = std::make_unique<std::vector<std::uint8_t>>(bdpt_split_mask(scene));
    su.kp.split_mask = su.split_mask->data();
  }
  su.replica_error = true;
  return su;
}

// The plan and the kernel it selects, decided once per render. `local`: the local model of a kLocal
// render (its kernel shades camera rays; no plan).
Setup make_setup(const Scene& scene, const RenderSettings& st, const LocalModel* local, PathKernel bdpt) {
  if (local) {
    Setup su;
    su.kernel = local_kernel();
    su.kp.seed = st.seed;
    su.kp.sampler = st.sampler;
    su.kp.local = local;
    su.kp.texture_footprint = texture_filter(st) == TextureFilter::kTrilinear;
    return su;
  }
  const EffectLimits& limits = st.effects;
  Setup su;
  su.plan = render_plan(scene, st);
  if (st.integrator == IntegratorKind::kBdpt || st.integrator == IntegratorKind::kLightTrace)
    return make_bdpt_setup(scene, st, bdpt, std::move(su));
  su.kp.seed = st.seed;
  su.kp.sampler = st.sampler;
  su.kp.texture_footprint = texture_filter(st) == TextureFilter::kTrilinear;
  su.kp.continue_lobes = su.plan.continue_lobes;
  su.kp.debug_nan = st.debug_nan;
  if (st.general_kernel) {
    // Everything on that the estimator defines; only the user's restrictions apply.
    const bool nee = st.estimator != Estimator::kBsdf;
    su.kernel = select_path_kernel(nee, st.estimator == Estimator::kMis, limits.shadows);
    su.kp.first_hit = select_first_hit_kernel(nee, st.estimator == Estimator::kMis, limits.shadows);
    su.kp.max_depth = depth_limit(st);
  } else {
    su.kernel = select_path_kernel(su.plan.nee, su.plan.mis, su.plan.shadows);
    su.kp.first_hit = select_first_hit_kernel(su.plan.nee, su.plan.mis, su.plan.shadows);
    su.kp.max_depth = su.plan.max_depth;
  }
  return su;
}

// Samples per pixel of the next pass: one first (to time it), then about kPassSeconds worth, never
// past the time budget (0: stop), and at most doubling the samples so far (so the error is checked
// often enough). `fresh`: samples rendered by this run (not resumed); `done`: all so far.
// `spent`: the part of `elapsed` that went into those samples (not the adaptive pilot).
int next_pass_size(const RenderSettings& st, double elapsed, double spent, int fresh, int done) {
  if (fresh == 0) return 1;
  const double per_spp = spent / fresh;
  if (st.time_budget > 0 && elapsed + per_spp > st.time_budget) return 0;
  double want = kPassSeconds;
  if (st.time_budget > 0) want = std::min(want, st.time_budget - elapsed);
  return int(std::clamp(want / std::max(per_spp, 1e-9), 1.0, double(std::max(1, done))));
}

// Adaptive sampling: the pilot (kPilotSpp samples per pixel with their own randomization, a seed
// derived from the render's) and the allocation from it. Every rank renders the same pilot, so
// they agree on the map. False if interrupted.
bool run_pilot(const Scene& scene, const RenderSettings& st, const Setup& su, Totals& totals, SampleMap& map,
               RenderStats& stats) {
  if (st.sample_begin != 0 || st.resume || st.checkpoint)  // a partial holds one count for every pixel
    throw std::invalid_argument("render(): adaptive sampling allocates the whole range [0, spp): no sample ranges, "
                                "checkpoints or resume");
  const auto p0 = Clock::now();
  KernelParams pk = su.kp;
  pk.seed = mix64(st.seed ^ 0x5bd1e9955bd1e995ULL);
  Film a(scene.camera.width, scene.camera.height), b = a;
  if (!render_pass(scene, su.kernel, pk, false, a, 0, kPilotSpp / 2, totals, st.interrupt, nullptr)) return false;
  pk.seed = mix64(pk.seed);
  if (!render_pass(scene, su.kernel, pk, false, b, 0, kPilotSpp / 2, totals, st.interrupt, nullptr)) return false;
  map = allocate_samples(a, b, kPilotSpp / 2);
  stats.pilot_spp = kPilotSpp;
  stats.pilot_seconds = std::chrono::duration<double>(Clock::now() - p0).count();
  return true;
}

// The progressive pass loop. `film` and `done` hold the resumed state on entry and the result on exit.
struct LoopResult {
  int passes = 0;
  double busy = 0;  // this process's time in render_pass
  std::string reason = "spp";
};
// `base`: the film this process started from (the resumed one, or nullptr: empty).
// `t0`: the start of the render (the time budget counts from there, the pilot included).
LoopResult run_passes(const Scene& scene, const RenderSettings& st, const Setup& su, SampleShare& share,
                      const Film* base, Film& film, int& done, Totals& totals, Clock::time_point t0) {
  const int rank = share.rank(), ranks = share.size();
  ProgressBar bar(st.progress && rank == 0);
  const bool open_ended = st.time_budget > 0 || st.target_error > 0;
  const int max_spp = st.spp > 0 ? st.spp : (open_ended ? (1 << 24) : 16);
  const int done0 = done;
  double last_checkpoint = 0;
  LoopResult lr;
  enum Stop { kGo = 0, kTime, kError, kInterrupt };
  while (done < max_spp) {
    double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    // Every rank gets at least one sample of a pass when there are enough left; rank 0 decides.
    int n = next_pass_size(st, elapsed, elapsed - su.pilot_seconds, done - done0, done);
    n = share.broadcast(std::min(std::max(n, ranks), max_spp - done));
    if (n == 0) {
      lr.reason = "time";
      break;
    }
    // This process's share of the pass: a contiguous part of its sample indices.
    const int b = st.sample_begin + done;
    const int lo = b + int(std::int64_t(n) * rank / ranks), hi = b + int(std::int64_t(n) * (rank + 1) / ranks);
    auto p0 = Clock::now();
    // The first pass may be long (one sample of a big image): an interrupt cuts it, and it is undone.
    const std::atomic<bool>* cut = done == done0 ? st.interrupt : nullptr;
    bool complete = hi <= lo || render_pass(scene, su.kernel, su.kp, st.debug_nan, film, lo, hi, totals, cut, su.map);
    lr.busy += std::chrono::duration<double>(Clock::now() - p0).count();
    if (share.any(!complete)) {
      film = base ? *base : Film(film.width(), film.height());
      lr.reason = "interrupted";
      break;
    }
    done += n;
    ++lr.passes;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    int stop = kGo;
    if (st.target_error > 0 && done >= 2) {
      Film total = film;
      share.reduce_film(total);
      Image mean, var;
      if (rank == 0) image_of(total, done, su, st.sampler, mean, var);
      if (rank == 0 && estimated_relative_rmse(mean, var) <= st.target_error) stop = kError;
    }
    double frac = st.time_budget > 0 ? elapsed / st.time_budget : double(done) / max_spp;
    bar.show(frac, elapsed, frac > 0 ? elapsed * (1 - frac) / frac : -1, done);
    if (stop == kGo && st.time_budget > 0 && elapsed >= st.time_budget) stop = kTime;
    stop = share.broadcast(stop);
    if (share.any(st.interrupt && st.interrupt->load()) && stop == kGo) stop = kInterrupt;
    // A checkpoint between passes (not after the last: the caller has the final film).
    if (st.checkpoint && stop == kGo && done < max_spp &&
        share.broadcast(elapsed - last_checkpoint >= st.checkpoint_every ? 1 : 0)) {
      Film total = film;
      share.reduce_film(total);
      if (rank == 0) st.checkpoint(total, done);
      last_checkpoint = elapsed;
    }
    if (stop != kGo) {
      lr.reason = stop == kTime ? "time" : stop == kError ? "target-error" : "interrupted";
      break;
    }
  }
  bar.done();
  return lr;
}

}  // namespace

RenderResult render(const Scene& scene, const RenderSettings& st) { return render(scene, st, nullptr); }

RenderResult render(const Scene& scene, const RenderSettings& st, PathKernel bdpt) {
  if (st.integrator == IntegratorKind::kAuto) {  // the choice (bdpt.hpp, choose_integrator), then that render
    RenderSettings chosen = st;
    chosen.integrator = choose_integrator(scene).kind;
    return render(scene, chosen, bdpt);
  }
  const Camera& cam = scene.camera;
  const int W = cam.width, H = cam.height;
  if (st.resume && (st.resume->width() != W || st.resume->height() != H || st.resume_spp < 0))
    throw std::invalid_argument("render(): the resumed film differs in size from the camera");
  RenderResult res;

  std::unique_ptr<tbb::global_control> limit;
  if (st.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(st.threads));

  std::unique_ptr<LocalModel> local;
  if (st.integrator == IntegratorKind::kLocal) local = std::make_unique<LocalModel>(scene, st.local);
  Setup su = make_setup(scene, st, local.get(), bdpt);
  Totals totals;
  SoloShare solo;
  SampleShare& share = st.share ? *st.share : solo;
  // The resumed sums are rank 0's (the final reduction adds every rank's film once).
  const Film* base = st.resume && share.rank() == 0 ? st.resume : nullptr;
  Film film = base ? *base : Film(W, H);
  int done = st.resume ? st.resume_spp : 0;
  auto t0 = Clock::now();
  SampleMap map;
  LoopResult lr;
  if (st.adaptive && !run_pilot(scene, st, su, totals, map, res.stats)) {
    lr.reason = "interrupted";
  } else {
    if (st.adaptive) su.map = &map, su.pilot_seconds = res.stats.pilot_seconds;
    lr = run_passes(scene, st, su, share, base, film, done, totals, t0);
  }

  auto r0 = Clock::now();
  share.reduce_film(film);
  res.stats.reduce_seconds = std::chrono::duration<double>(Clock::now() - r0).count();
  std::uint64_t counts[4] = {totals.ext, totals.shadow, totals.nans, totals.clamped};
  share.reduce_sum(counts, 4);
  res.stats.rank_seconds = share.gather(lr.busy);
  image_of(film, done, su, st.sampler, res.image, res.variance);
  RenderStats& s = res.stats;
  s.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  s.spp = done;
  s.resumed_spp = st.resume ? st.resume_spp : 0;
  s.passes = lr.passes;
  s.stop_reason = lr.reason;
  s.paths = std::uint64_t(W) * H * std::uint64_t(done - s.resumed_spp);
  if (st.adaptive) {
    std::vector<std::uint32_t> n = map.counts(std::uint64_t(done));
    s.paths = std::uint64_t(W) * H * std::uint64_t(s.pilot_spp) * std::uint64_t(share.size());
    for (std::uint32_t c : n) s.paths += c;
    if (!n.empty()) {
      s.min_pixel_spp = *std::min_element(n.begin(), n.end());
      s.max_pixel_spp = *std::max_element(n.begin(), n.end());
    }
    res.pixel_spp = std::move(n);
  }
  s.primary_rays = s.paths;
  s.extension_rays = counts[0];
  s.shadow_rays = counts[1];
  s.nan_samples = counts[2];
  s.clamped_samples = counts[3];
  s.first_nan = totals.first_nan;
  if (su.kp.splats) s.path_vertex_bytes = bdpt_bytes_per_thread();
  s.estimated_rel_error = estimated_relative_rmse(res.image, res.variance);
  s.plan = std::move(su.plan);
  res.film = std::move(film);
  return res;
}

}  // namespace rendeq
