#pragma once
// Rendering a scene: the integrators and the parallel, deterministic, progressive render loop.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>
#include "rendeq/film/film.hpp"
#include "rendeq/film/splat.hpp"
#include "rendeq/integrators/effects.hpp"
#include "rendeq/integrators/kinds.hpp"
#include "rendeq/integrators/local_settings.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/scene/scene.hpp"

namespace rendeq {

// How the samples of a render are shared between processes (MPI, src/dist/). Every process runs the
// same pass schedule; the decisions are rank 0's, the film sums are added exactly at the end.
class SampleShare {
 public:
  virtual ~SampleShare() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual int broadcast(int v) = 0;     // rank 0's value, on every rank
  virtual bool any(bool v) = 0;         // logical or over the ranks
  virtual void reduce_film(Film& f) = 0;  // rank 0's film becomes the sum of every rank's
  virtual void reduce_sum(std::uint64_t* v, int n) = 0;  // to rank 0
  virtual std::vector<double> gather(double v) = 0;      // on rank 0: every rank's value
};

struct RenderSettings {
  IntegratorKind integrator = IntegratorKind::kPath;
  Estimator estimator = Estimator::kMis;
  int spp = 16;               // samples per pixel (the most, with a time budget or target error)
  int sample_begin = 0;       // first sample index: renders indices [sample_begin, sample_begin + spp)
  std::uint64_t seed = 0;
  SamplerKind sampler = SamplerKind::kSobol;  // docs/path-tracer.md, "Random numbers"
  // Adaptive sample allocation (integrators/adaptive.hpp): spp is then the mean per pixel. Needs
  // sample_begin = 0 (the allocation is of the whole range [0, spp)).
  bool adaptive = false;
  int max_depth = -1;         // -1: unlimited. 0: emission seen directly, 1: direct lighting, 2: one bounce...
  LocalSettings local;        // IntegratorKind::kLocal: the lighting model, shading, ...
  TextureFilter texture_filter = TextureFilter::kAuto;  // image textures at camera hits (kinds.hpp)
  EffectLimits effects;       // restrictions of the effect plan (--effects)
  bool general_kernel = false;  // true: ignore the plan's specialisation (everything-on kernel)
  double time_budget = 0;     // seconds; > 0: stop after the pass that reaches it (at least one pass)
  double target_error = 0;    // > 0: stop when the estimated relative RMSE falls below it
  const std::atomic<bool>* interrupt = nullptr;  // set (e.g. by SIGINT): stop after the current pass
                                                 // (the first pass is cut at once: nothing rendered)
  // Resume: the sums of samples [sample_begin, sample_begin + resume_spp) rendered before (a
  // checkpoint); the render continues from there and its film is bit-identical to one run.
  const Film* resume = nullptr;
  int resume_spp = 0;
  // Called on the first process after a pass, at most every checkpoint_every seconds (0: every
  // pass), with the film so far and its sample count (e.g. to write a checkpoint).
  std::function<void(const Film&, int spp)> checkpoint;
  double checkpoint_every = 0;
  SampleShare* share = nullptr;  // several processes render disjoint parts of every pass (MPI)
  bool debug_nan = false;     // record where the first NaN/Inf sample arose
  int threads = 0;            // 0: all cores
  bool progress = false;      // progress bar with ETA on stderr
};

struct NanReport {
  bool found = false;
  int x = 0, y = 0;
  std::uint64_t sample = 0;
  int vertex = -1;  // path vertex (0 = first hit) where the radiance or throughput became non-finite
};

struct RenderStats {
  double seconds = 0.0;
  int spp = 0;      // samples per pixel actually reached (with resume: including the resumed ones)
  int resumed_spp = 0;  // of which this many came from the resumed film
  int passes = 0;
  std::string stop_reason;  // "spp", "time", "target-error", "interrupted"
  std::uint64_t paths = 0;
  std::uint64_t primary_rays = 0, extension_rays = 0, shadow_rays = 0;
  std::uint64_t nan_samples = 0;      // NaN/Inf/negative samples, dropped (counted as zero)
  std::uint64_t clamped_samples = 0;  // samples above Film::kMaxSample
  std::uint64_t path_vertex_bytes = 0;  // bdpt: subpath vertex storage per thread (0: none)
  double estimated_rel_error = 0.0;   // estimated relative RMSE (docs/local-models.md, "Comparing images")
  // Adaptive sampling: the pilot's samples per pixel (0: not adaptive) and seconds, and the fewest
  // and most samples a pixel got.
  int pilot_spp = 0;
  double pilot_seconds = 0;
  std::uint32_t min_pixel_spp = 0, max_pixel_spp = 0;
  NanReport first_nan;
  EffectPlan plan;
  std::vector<double> rank_seconds;  // MPI: each rank's time rendering its share (rank 0 only)
  double reduce_seconds = 0;         // MPI: time of the final reduction of the film to rank 0
  std::uint64_t rays() const { return primary_rays + extension_rays + shadow_rays; }
};

struct RenderResult {
  Image image;     // mean radiance per pixel
  Image variance;  // per-pixel variance of the mean, per channel (error_variance)
  Film film;       // the exact per-pixel sums (for partial renders and merges)
  std::vector<std::uint32_t> pixel_spp;  // adaptive sampling: each pixel's sample count (else empty)
  RenderStats stats;
};

RenderResult render(const Scene& scene, const RenderSettings& settings);

struct KernelParams;
struct PathCounters;
using PathKernel = Color (*)(const Scene&, const KernelParams&, std::uint64_t pixel, std::uint64_t sample,
                             const Ray& camera_ray, PathCounters& counters);
// The same with `bdpt` in place of bdpt_kernel for --integrator bdpt and lighttrace (null: bdpt_kernel):
// another instance of bdpt's kernel template (src/integrators/bdpt_kernel.hpp), e.g. the tests'
// variants (tests/bdpt_variants.hpp).
RenderResult render(const Scene& scene, const RenderSettings& settings, PathKernel bdpt);

// The depth limit of the settings ("direct" means depth 1) and the effect plan render() uses for
// them (the CLI's --explain prints this same plan).
int depth_limit(const RenderSettings& st);
// The texture filter of the settings with kAuto resolved: trilinear for the local models, else bilinear.
inline TextureFilter texture_filter(const RenderSettings& st) {
  if (st.texture_filter != TextureFilter::kAuto) return st.texture_filter;
  return st.integrator == IntegratorKind::kLocal ? TextureFilter::kTrilinear : TextureFilter::kBilinear;
}
EffectPlan render_plan(const Scene& scene, const RenderSettings& st);
// What integrator k cannot render in the scene, as warnings "SCENE: ..." (docs/robustness.md,
// "Warnings"): the local models' (local.hpp, local_warnings) and lighttrace's (bdpt.hpp,
// light_trace_warnings); none for the others.
std::vector<std::string> integrator_warnings(const Scene& scene, IntegratorKind k);

// The per-pixel variance of the mean that measures the error of a film of n samples (indices
// [0, n)) made with `sampler`: the per-sample variance for independent samples, the replica
// variance for QMC (film.hpp).
Image error_variance(const Film& film, std::uint64_t n, SamplerKind sampler);
// The same with a sample count per pixel (adaptive sampling).
Image error_variance(const Film& film, const std::vector<std::uint32_t>& n, SamplerKind sampler);

class LocalModel;
// What one path kernel needs per render; decided once from the plan.
struct KernelParams;
struct PathCounters;
struct SurfaceHit;  // scene/intersect.hpp
// A path kernel that starts from its camera ray's first hit, traced beforehand: render_pass traces
// camera rays as packets (docs/speed.md, "Camera-ray packets"); `first` is null where the ray missed.
using FirstHitKernel = Color (*)(const Scene&, const KernelParams&, std::uint64_t pixel, std::uint64_t sample,
                                 const Ray& camera_ray, const SurfaceHit* first, PathCounters& counters);

struct KernelParams {
  std::uint64_t seed = 0;
  SamplerKind sampler = SamplerKind::kSobol;
  int max_depth = -1;
  unsigned continue_lobes = kDiffuse | kGlossy | kSpecular;
  bool debug_nan = false;
  const LocalModel* local = nullptr;  // IntegratorKind::kLocal: the model the kernel shades with
  bool texture_footprint = false;     // trilinear texture lookups at camera hits (docs/textures.md, "Mip-mapping")
  SplatFilm* splats = nullptr;        // IntegratorKind::kBdpt: where connections to the camera land
  bool light_only = false;  // IntegratorKind::kLightTrace: light subpaths and their t = 1 splats only
  const std::uint8_t* split_mask = nullptr;  // bdpt: the pixels where its splits run (null: all; bdpt.hpp, bdpt_split_mask)
  FirstHitKernel first_hit = nullptr;  // the path kernels: the same kernel from a packet-traced first hit
};
struct PathCounters {
  std::uint64_t extension_rays = 0, shadow_rays = 0;
  std::uint64_t dropped_splats = 0, clamped_splats = 0;  // bdpt: NaN/Inf/negative splats; clamped ones
  int nan_vertex = -1;
};
// The path kernel specialised for a plan: template instances over (NEE, MIS, shadow rays).
PathKernel select_path_kernel(bool nee, bool mis, bool shadows);
// The same kernels, starting from a first hit traced beforehand (the same image bit for bit).
FirstHitKernel select_first_hit_kernel(bool nee, bool mis, bool shadows);

}  // namespace rendeq
