// rendeq render: scene in, EXR (and optional PNG preview and stats JSON) out.
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include "cli/commands.hpp"
#include "rendeq/integrators/local.hpp"
#include "rendeq/integrators/render.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/io/partial.hpp"
#include <fstream>
#include <sstream>
#include "rendeq/io/stats.hpp"
#include "rendeq/scene/loader.hpp"

namespace rendeq::cli {

namespace {

struct RenderArgs {
  std::string scene, out = "out.exr", png, stats;
  int spp = 16, threads = 0, max_depth = -1;
  std::uint64_t seed = 0;
  std::string resolution, integrator = "path", estimator = "mis", sampler = "sobol";
  float exposure = 0.f;
  bool quiet = false;
  bool variance = false;
  bool spp_given = false;
  double time = 0, target_error = 0;
  std::string samples;  // "A:B": a partial render of sample indices [A, B)
  std::string effects, kernel = "planned";
  bool explain = false, debug_nan = false;
  // --integrator local (docs/local-models.md)
  std::string lighting = "material", shading = "phong", ambient = "scene";
  int tessellation = 0;
  bool classic_specular = false;
  std::vector<CLI::Option*> local_opts;
};

// FNV-1a, 64 bits [Fowler, Noll & Vo 1991; IETF draft-eastlake-fnv, sec. 2]: a stable hash of what
// must match between the parts of a merge.
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

// Largest image rendeq allocates: 2^28 pixels (about 16k x 16k), refused before any allocation.
constexpr std::uint64_t kMaxPixels = 1ull << 28;

int run(const RenderArgs& a) {
  LoadOptions lo;
  if (!a.resolution.empty()) lo.resolution = parse_resolution(a.resolution);
  if (lo.resolution && std::uint64_t(lo.resolution->first) * std::uint64_t(lo.resolution->second) > kMaxPixels)
    throw CLI::ValidationError("--resolution", a.resolution + " is more than the limit of 2^28 pixels");
  // Outputs are checked before the render starts, not after an hour.
  const std::vector<std::string> outputs{a.out, a.png, a.stats};
  check_outputs(outputs, {a.scene});
  auto scene = load_scene(a.scene, lo);
  check_outputs(outputs, scene->inputs);
  const Camera& cam = scene->camera;
  if (std::uint64_t(cam.width) * std::uint64_t(cam.height) > kMaxPixels)
    throw SceneError(a.scene + ": /camera/resolution: more than the limit of 2^28 pixels");

  const bool local = a.integrator == "local";
  for (const CLI::Option* o : a.local_opts)
    if (!local && o->count() > 0) throw CLI::ValidationError(o->get_name(), "only applies to --integrator local");
  if (a.tessellation == 1)
    throw CLI::ValidationError("--tessellation", "a sphere needs at least 2 latitude bands (0: the default)");
  RenderSettings st;
  st.integrator = local ? IntegratorKind::kLocal : a.integrator == "direct" ? IntegratorKind::kDirect : IntegratorKind::kPath;
  st.estimator = a.estimator == "nee" ? Estimator::kNee : a.estimator == "bsdf" ? Estimator::kBsdf : Estimator::kMis;
  st.spp = a.spp;
  st.seed = a.seed;
  st.sampler = a.sampler == "independent" ? SamplerKind::kIndependent : SamplerKind::kSobol;
  st.max_depth = a.max_depth;
  st.threads = a.threads;
  st.progress = !a.quiet;
  LocalSettings ls;
  if (local) {
    ls.lighting = a.lighting == "phong" ? LocalLighting::kPhong
                  : a.lighting == "blinn-phong" ? LocalLighting::kBlinnPhong : LocalLighting::kMaterial;
    ls.shading = a.shading == "flat" ? LocalShading::kFlat
                 : a.shading == "gouraud" ? LocalShading::kGouraud : LocalShading::kPhong;
    ls.ambient = a.ambient == "environment" ? LocalAmbient::kEnvironment : LocalAmbient::kScene;
    ls.tessellation = a.tessellation;
    ls.normalized_specular = !a.classic_specular;
  }
  st.time_budget = a.time;
  st.target_error = a.target_error;
  st.debug_nan = a.debug_nan;
  st.general_kernel = a.kernel == "general";
  if (!a.effects.empty()) {
    try {
      st.effects = parse_effects(a.effects);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--effects", e.what());
    }
  }
  if ((a.time > 0 || a.target_error > 0) && !a.spp_given) st.spp = 0;  // open-ended
  std::uint64_t range_end = 0;
  if (!a.samples.empty()) {
    unsigned long long b = 0, e = 0;
    char extra = 0;
    if (std::sscanf(a.samples.c_str(), "%llu:%llu%c", &b, &e, &extra) != 2 || e <= b || e > (1ull << 24))
      throw CLI::ValidationError("--samples", "expected A:B with 0 <= A < B <= 2^24, got '" + a.samples + "'");
    if (a.time > 0 || a.target_error > 0 || local)
      throw CLI::ValidationError("--samples", "a partial render takes a fixed sample range (no --time, --target-error, local)");
    st.sample_begin = int(b);
    st.spp = int(e - b);
    range_end = e;
  }
  if (a.explain)
    std::cerr << plan_effects(*scene, st.estimator, st.integrator == IntegratorKind::kDirect ? 1 : st.max_depth,
                              st.effects).explain();
  SampleShare* share = mpi_share();
  if (share && (local || range_end > 0))
    throw CLI::ValidationError("mpirun", "MPI renders take the path/direct integrator over all samples (no --samples, no local)");
  st.share = share;
  const bool writer = !share || share->rank() == 0;
  // Ctrl-C: finish the current pass (about half a second), write what there is, exit 130.
  g_interrupted = false;
  st.interrupt = &g_interrupted;
  auto old = std::signal(SIGINT, on_sigint);
  RenderResult res = local ? render_local(*scene, st, ls) : render(*scene, st);
  std::signal(SIGINT, old);

  if (!writer) return 0;  // MPI: rank 0 writes
  if (range_end > 0) {
    // The key: the scene file's text and every setting that changes the image.
    std::ifstream in(a.scene, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    std::ostringstream key;
    key << std::hex
        << fnv1a(text.str() + "|" + std::to_string(cam.width) + "x" + std::to_string(cam.height) + "|" + a.integrator +
                 "|" + a.estimator + "|" + std::to_string(st.max_depth) + "|" + a.effects + "|" + a.kernel + "|" +
                 a.sampler + "|" + RENDEQ_VERSION);
    PartialInfo info{std::uint64_t(st.sample_begin), range_end, key.str(), st.seed, a.sampler, a.scene};
    write_partial(a.out, res.film, info, {{"rendeq:command_line", command_line()}});
    if (!a.stats.empty()) write_text(a.stats, stats_json(res.stats, st, *scene).dump(2) + "\n");
    if (!a.quiet)
      std::fprintf(stderr, "%s: partial render of samples [%d, %llu) in %.3f s\n", a.out.c_str(), st.sample_begin,
                   (unsigned long long)range_end, res.stats.seconds);
    return 0;
  }

  std::map<std::string, std::string> attrs{
      {"rendeq:spp", std::to_string(res.stats.spp)},
      {"rendeq:stop_reason", res.stats.stop_reason},
      {"rendeq:estimated_relative_rmse", std::to_string(res.stats.estimated_rel_error)},
      {"rendeq:seed", std::to_string(st.seed)},
      {"rendeq:sampler", a.sampler},
      {"rendeq:render_seconds", std::to_string(res.stats.seconds)},
      {"rendeq:scene", a.scene},
      {"rendeq:integrator", a.integrator},
      {"rendeq:max_depth", std::to_string(st.max_depth)},
      {"rendeq:version", RENDEQ_VERSION},
      {"rendeq:command_line", command_line()}};
  if (local) {
    attrs["rendeq:local"] = "lighting=" + a.lighting + " shading=" + a.shading + " tessellation=" +
                            std::to_string(a.tessellation) + " ambient=" + a.ambient +
                            " specular=" + (a.classic_specular ? "classic" : "normalized");
  }
  std::vector<ExrLayer> layers{{"", &res.image}};
  if (a.variance) layers.push_back({"variance.", &res.variance});
  write_exr(a.out, layers, attrs);
  if (!a.png.empty()) write_png(a.png, res.image, a.exposure);
  auto js = stats_json(res.stats, st, *scene);
  if (share) {
    double mx = 0, mean = 0;
    for (double t : res.stats.rank_seconds) mx = std::max(mx, t), mean += t;
    mean /= double(res.stats.rank_seconds.size());
    js["mpi"] = {{"ranks", share->size()}, {"rank_seconds", res.stats.rank_seconds},
                 {"load_balance_max_over_mean", mean > 0 ? mx / mean : 1.0},
                 {"reduce_seconds", res.stats.reduce_seconds}};
  }
  if (local)
    js["local"] = {{"lighting", a.lighting}, {"shading", a.shading}, {"tessellation", a.tessellation},
                   {"ambient", a.ambient}, {"specular", a.classic_specular ? "classic" : "normalized"}};
  if (!a.stats.empty()) write_text(a.stats, js.dump(2) + "\n");
  if (!a.quiet)
    std::fprintf(stderr, "%s: %d spp in %.3f s, %.3g paths/s, %.3g rays/s, %llu NaN samples\n", a.out.c_str(),
                 res.stats.spp, res.stats.seconds, js["paths_per_second"].get<double>(),
                 js["rays_per_second"].get<double>(), (unsigned long long)res.stats.nan_samples);
  if (res.stats.first_nan.found)
    std::fprintf(stderr, "first NaN/Inf sample: pixel (%d, %d), sample %llu, path vertex %d\n", res.stats.first_nan.x,
                 res.stats.first_nan.y, (unsigned long long)res.stats.first_nan.sample, res.stats.first_nan.vertex);
  if (res.stats.stop_reason == "interrupted") {
    std::fprintf(stderr, "interrupted: wrote %s at %d spp\n", a.out.c_str(), res.stats.spp);
    return 130;
  }
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  auto* c = app.add_subcommand("render", "render a scene to a linear HDR EXR");
  c->add_option("scene", a->scene, "scene file (JSON)")->required();
  c->add_option("-o,--output", a->out, "output EXR (linear float RGB)");
  c->add_option("--spp", a->spp, "samples per pixel (with --time/--target-error: the most)")
      ->check(CLI::Range(1, 1 << 24))
      ->each([a](const std::string&) { a->spp_given = true; });
  c->add_option("--time", a->time, "progressive: stop after the pass that reaches this many seconds")
      ->check(CLI::PositiveNumber);
  c->add_option("--target-error", a->target_error, "progressive: stop when the estimated relative RMSE is below E")
      ->check(CLI::Range(1e-9, 10.0));
  c->add_option("--seed", a->seed, "random seed");
  c->add_option("--sampler", a->sampler, "sobol (default: Owen-scrambled Sobol points) or independent (PCG32)")
      ->check(CLI::IsMember({"sobol", "independent"}));
  c->add_option("--samples", a->samples, "partial render of sample indices A:B of every pixel, for rendeq merge");
  c->add_option("--threads", a->threads, "worker threads (0: all cores)")->check(CLI::Range(0, 4096));
  c->add_option("--resolution", a->resolution, "override the camera resolution, WxH");
  c->add_option("--estimator", a->estimator, "mis (default), nee (light sampling only) or bsdf (BSDF sampling only)")
      ->check(CLI::IsMember({"mis", "nee", "bsdf"}));
  c->add_option("--integrator", a->integrator, "path (default), direct or local (the classic local models)")
      ->check(CLI::IsMember({"path", "direct", "local"}));
  a->local_opts = {
      c->add_option("--lighting", a->lighting, "local: material (each BRDF's own), phong or blinn-phong")
          ->check(CLI::IsMember({"material", "phong", "blinn-phong"})),
      c->add_option("--shading", a->shading, "local: flat, gouraud or phong (default)")
          ->check(CLI::IsMember({"flat", "gouraud", "phong"})),
      c->add_option("--tessellation", a->tessellation,
                    "local: sphere latitude bands (0: 32 for flat/gouraud, exact spheres for phong)")
          ->check(CLI::Range(0, 1024)),
      c->add_option("--ambient", a->ambient, "local: l_a from the scene's \"local\" block (scene) or the environment")
          ->check(CLI::IsMember({"scene", "environment"})),
      c->add_flag("--classic-specular", a->classic_specular, "local: c_s = ks (unnormalized) instead of ks N(sigma)")};
  c->add_option("--max-depth", a->max_depth, "maximum path depth (-1 unlimited, 0 emission, 1 direct)")
      ->check(CLI::Range(-1, 1 << 20));
  c->add_option("--png", a->png, "also write a tonemapped sRGB PNG preview");
  c->add_option("--exposure", a->exposure, "PNG exposure in stops");
  c->add_option("--stats", a->stats, "write render statistics as JSON");
  c->add_option("--effects", a->effects,
                 "restrict the effect plan: no-shadows, no-diffuse-chains, no-glossy-chains, no-specular-chains, max-depth=D");
  c->add_flag("--explain", a->explain, "print the effect plan, rule by rule, to stderr");
  c->add_option("--kernel", a->kernel, "planned (default) or general (everything on, for comparison)")
      ->check(CLI::IsMember({"planned", "general"}));
  c->add_flag("--debug-nan", a->debug_nan, "report pixel, sample and path vertex of the first NaN/Inf sample");
  c->add_flag("--variance", a->variance, "add per-pixel variance-of-the-mean channels variance.R/G/B");
  c->add_flag("-q,--quiet", a->quiet, "no progress bar or summary");
  return {c, [a] { return run(*a); }};
}

}  // namespace rendeq::cli
