// rendeq render: scene in, EXR (and optional PNG preview and stats JSON) out.
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include "cli/commands.hpp"
#include "cli/render_args.hpp"
#include "cli/signals.hpp"
#include "cli/values.hpp"
#include "rendeq/app/exr_header.hpp"
#include "rendeq/app/render_options.hpp"
#include "rendeq/integrators/bdpt.hpp"
#include "rendeq/integrators/local.hpp"
#include "rendeq/integrators/render.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/io/partial.hpp"
#include "rendeq/app/stats.hpp"
#include "rendeq/scene/loader.hpp"
#include "rendeq/scene/warnings.hpp"

namespace rendeq::cli {

namespace {

namespace fs = std::filesystem;

// Largest image rendeq allocates: 2^28 pixels (about 16k x 16k), refused before any allocation.
constexpr std::uint64_t kMaxPixels = 1ull << 28;

// Refuses up front a render whose buffers would not fit in this machine's memory: the film's exact
// sums (144 B per pixel, film.hpp), the mean and variance images, a copy for the error estimate or a
// checkpoint, the resumed film, and the planes of a partial or checkpoint file.
// The memory available to this process: MemAvailable of /proc/meminfo (the kernel's estimate of
// what can be allocated without swapping [proc(5)]), else the machine's total.
double available_memory() {
  if (std::FILE* f = std::fopen("/proc/meminfo", "r")) {
    char line[256];
    unsigned long long kb = 0;
    while (std::fgets(line, sizeof line, f))
      if (std::sscanf(line, "MemAvailable: %llu kB", &kb) == 1) break;
    std::fclose(f);
    if (kb > 0) return double(kb) * 1024.0;
  }
  return double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE));
}

void check_memory(const Camera& cam, const RenderArgs& a) {
  const double px = double(cam.width) * double(cam.height);
  double per_px = 24 + 144;
  if (a.target_error > 0 || !a.checkpoint.empty()) per_px += 144;
  if (!a.resume.empty()) per_px += 144;
  if (!a.samples.empty() || !a.checkpoint.empty()) per_px += 144;
  const double need = px * per_px;
  const double have = available_memory();
  if (have > 0 && need > have) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "%dx%d pixels need %.1f GiB, more than the %.1f GiB of memory available",
                  cam.width, cam.height, need / 1073741824.0, have / 1073741824.0);
    throw CLI::ValidationError("film", msg);
  }
}

// The options as given, for the front ends' one check (app/render_options.hpp); CLI11 has refused
// the values out of range already, with the same ranges.
RenderOptions render_options(const RenderArgs& a) {
  RenderOptions o;
  o.integrator = a.integrator, o.estimator = a.estimator, o.sampler = a.sampler, o.effects = a.effects;
  o.kernel = a.kernel, o.texture_filter = a.texture_filter;
  if (a.spp_given) o.spp = a.spp;
  o.seed = a.seed, o.time = a.time, o.target_error = a.target_error;
  o.max_depth = a.max_depth, o.threads = a.threads;
  o.adaptive = a.adaptive, o.debug_nan = a.debug_nan, o.progress = !a.quiet;
  auto given = [&](std::size_t i) { return a.local_opts.size() > i && a.local_opts[i]->count() > 0; };
  if (given(0)) o.lighting = a.lighting;  // the order of a.local_opts (add_render_command)
  if (given(1)) o.shading = a.shading;
  if (given(2)) o.tessellation = a.tessellation;
  if (given(3)) o.ambient = a.ambient;
  if (given(4)) o.classic_specular = a.classic_specular;
  return o;
}

void report(const RenderArgs& a, const RenderResult& res, const nlohmann::json& js) {
  if (!a.quiet)
    std::fprintf(stderr, "%s: %d spp in %.3f s, %.3g paths/s, %.3g rays/s, %llu NaN samples\n", a.out.c_str(),
                 res.stats.spp, res.stats.seconds, js["paths_per_second"].get<double>(),
                 js["rays_per_second"].get<double>(), (unsigned long long)res.stats.nan_samples);
  if (res.stats.first_nan.found)
    std::fprintf(stderr, "first NaN/Inf sample: pixel (%d, %d), sample %llu, path vertex %d\n", res.stats.first_nan.x,
                 res.stats.first_nan.y, (unsigned long long)res.stats.first_nan.sample, res.stats.first_nan.vertex);
}

// The EXR, PNG and stats of a whole (not partial) render.
void write_image(const RenderArgs& a, const RenderSettings& st, const Scene& scene, const RenderResult& res,
                 bool local, SampleShare* share) {
  const auto attrs = exr_attributes(render_record(res.stats, st, a.scene, command_line()));
  std::vector<ExrLayer> layers{{"", &res.image}};
  if (a.variance) layers.push_back({"variance.", &res.variance});
  write_exr(a.out, layers, attrs);
  if (!a.png.empty()) write_png(a.png, res.image, a.exposure);
  auto js = stats_json(res.stats, st, scene);
  js["resumed_spp"] = res.stats.resumed_spp;
  if (share) {
    double mx = 0, mean = 0;
    for (double t : res.stats.rank_seconds) mx = std::max(mx, t), mean += t;
    mean /= double(res.stats.rank_seconds.size());
    js["mpi"] = {{"ranks", share->size()}, {"rank_seconds", res.stats.rank_seconds},
                 {"load_balance_max_over_mean", mean > 0 ? mx / mean : 1.0},
                 {"reduce_seconds", res.stats.reduce_seconds}};
  }
  if (local)
    js["local"] = {{"lighting", enum_name(st.local.lighting)}, {"shading", enum_name(st.local.shading)},
                   {"tessellation", st.local.tessellation}, {"ambient", enum_name(st.local.ambient)},
                   {"specular", specular_name(st.local)}};
  if (!a.stats.empty()) write_text(a.stats, js.dump(2) + "\n");
  report(a, res, js);
}

// An existing file at --checkpoint (other than the one resumed) is never replaced: a checkpoint is
// continued with --resume, anything else is not rendeq's to overwrite.
[[noreturn]] void refuse_existing_checkpoint(const std::string& ck) {
  if (partial_kind(ck) == "checkpoint")
    throw IoError(ck + ": a checkpoint exists; continue it with --resume " + ck + ", or remove it to start again");
  throw IoError(ck + ": --checkpoint names an existing file that is not a rendeq checkpoint" +
                (partial_kind(ck).empty() ? std::string() : " (a partial render)") +
                "; rendeq does not overwrite it: name a new file");
}

// Checks what can be checked before the render: options, outputs against inputs, the scene.
std::unique_ptr<Scene> prepare(const RenderArgs& a) {
  LoadOptions lo;
  if (!a.resolution.empty()) lo.resolution = parse_resolution(a.resolution);
  lo.allow_paths = a.allow_paths;
  if (lo.resolution && std::uint64_t(lo.resolution->first) * std::uint64_t(lo.resolution->second) > kMaxPixels)
    throw CLI::ValidationError("--resolution", a.resolution + " is more than the limit of 2^28 pixels");
  if (a.adaptive && (!a.samples.empty() || !a.checkpoint.empty() || !a.resume.empty()))
    throw CLI::ValidationError("--adaptive", "allocates the samples of a whole render: not with --samples, "
                                             "--checkpoint or --resume");
  if (mpi_share() && (!a.checkpoint.empty() || !a.resume.empty()))
    throw CLI::ValidationError("mpirun", "checkpoints and resume are not supported under MPI yet");
  // The checkpoint may be the file resumed from (it is then replaced atomically by a longer one).
  std::error_code ec;
  const bool same_ck = !a.resume.empty() && !a.checkpoint.empty() && fs::equivalent(a.resume, a.checkpoint, ec);
  if (!a.resume.empty() && !fs::exists(a.resume)) throw IoError(a.resume + ": no such checkpoint to resume");
  // Outputs are checked before the render starts, not after an hour; the checkpoint too (never an input).
  const std::vector<std::string> outputs{a.out, a.png, a.stats, same_ck ? std::string() : a.checkpoint};
  std::vector<std::string> inputs{a.scene};
  if (!a.resume.empty()) inputs.push_back(a.resume);
  check_outputs(outputs, inputs);
  if (same_ck) check_outputs({a.out, a.png, a.stats}, {a.checkpoint});
  check_image_name(a.checkpoint, "--checkpoint", ".exr");
  if (!a.checkpoint.empty() && !same_ck && fs::exists(a.checkpoint)) refuse_existing_checkpoint(a.checkpoint);
  for (const std::string& o : {a.out, a.png, a.stats, a.checkpoint}) remove_stale_temporaries_of(o);  // resumed one too
  auto scene = load_scene(a.scene, lo);
  inputs.insert(inputs.end(), scene->inputs.begin(), scene->inputs.end());
  check_outputs(outputs, inputs);
  check_image_name(a.out, "-o", ".exr");  // after the checks against inputs, which say more
  check_image_name(a.png, "--png", ".png");
  const Camera& cam = scene->camera;
  if (std::uint64_t(cam.width) * std::uint64_t(cam.height) > kMaxPixels)
    throw SceneError(a.scene + ": /camera/resolution: more than the limit of 2^28 pixels");
  check_memory(cam, a);
  return scene;
}

// A black image that the warnings before the render did not foresee, and dropped NaN samples
// (docs/robustness.md, "Warnings"); printed also with --quiet, and in the stats.
void warn_after_render(const RenderArgs& a, Scene& scene, const RenderResult& res) {
  if (res.stats.spp > 0 && is_black_image(res.image) && dark_scene_reason(scene).empty()) {  // else said before
    scene.warnings.push_back(a.scene + ": the image is black (every pixel is 0), with an estimated error of 0");
    print_warnings({scene.warnings.back()});
  }
  if (std::string w = dropped_samples_warning(a.scene, res.stats); !w.empty()) {
    scene.warnings.push_back(std::move(w));
    print_warnings({scene.warnings.back()});
  }
}

int run(const RenderArgs& a) {
  RenderSettings st = make_render_settings(render_options(a), OptionSpelling::kCli);
  const bool local = st.integrator == IntegratorKind::kLocal;
  auto scene = prepare(a);
  for (std::string& w : integrator_warnings(*scene, st.integrator)) scene->warnings.push_back(std::move(w));
  print_warnings(scene->warnings);  // docs/robustness.md, "Warnings": also in the stats JSON
  if (st.integrator == IntegratorKind::kAuto) {  // docs/bdpt.md, "Choosing the integrator"
    const IntegratorChoice c = choose_integrator(*scene);
    st.integrator = c.kind;
    if (a.explain) std::cerr << "integrator auto: " << enum_name(c.kind) << ": " << c.reason << "\n";
  }
  const std::uint64_t range_end = parse_sample_range(a, st);
  if (a.explain)
    std::cerr << render_plan(*scene, st).explain();
  SampleShare* share = mpi_share();
  if (share && range_end > 0) throw CLI::ValidationError("mpirun", "MPI renders take all samples (no --samples)");
  st.share = share;

  const PartialInfo info = sample_info(a, *scene, st, range_end);
  Film resumed;
  if (!a.resume.empty()) load_resume(a, info, range_end, st, resumed);
  CheckpointLog ck_log;
  if (!a.checkpoint.empty()) {
    st.checkpoint = [&](const Film& film, int spp) { write_checkpoint(a, info, film, spp, ck_log, scene->warnings); };
    st.checkpoint_every = a.checkpoint_every;
  }

  // SIGINT/SIGTERM: finish the current pass (about half a second), write what there is (signals.hpp).
  StopSignals signals;
  st.interrupt = &signals.flag();
  RenderResult res = render(*scene, st);  // one render loop; the local models are one of its kernels

  if (share && share->rank() != 0) return 0;  // MPI: rank 0 writes
  warn_after_render(a, *scene, res);
  if (res.stats.spp == 0) {
    std::fprintf(stderr, "rendeq: interrupted before the first pass finished: nothing written\n");
    return signals.exit_code() ? signals.exit_code() : 1;
  }
  const bool interrupted = res.stats.stop_reason == "interrupted";
  bool ck_final = false;
  if (!a.checkpoint.empty() && res.stats.spp > res.stats.resumed_spp)
    ck_final = write_checkpoint(a, info, res.film, res.stats.spp, ck_log, scene->warnings);
  checkpoint_summary(a, ck_log, scene->warnings);
  if (range_end > 0) write_partial_render(a, st, *scene, res, info, interrupted);
  else write_image(a, st, *scene, res, local, share);
  if (interrupted || signals.signal()) {
    std::fprintf(stderr, "interrupted: wrote %s at %d spp%s%s\n", a.out.c_str(), res.stats.spp,
                 a.checkpoint.empty() ? "" : ck_final ? "; continue with --resume " : "; the checkpoint could not be written: ",
                 a.checkpoint.c_str());
    return signals.exit_code() ? signals.exit_code() : 130;
  }
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  auto* c = app.add_subcommand("render", "render a scene to a linear HDR EXR");
  c->add_option("scene", a->scene, "scene file (JSON)")->required();
  add_allow_path_option(c, a->allow_paths);
  c->add_option("-o,--output", a->out, "output EXR (linear float RGB)");
  c->add_option("--spp", a->spp, "samples per pixel (with --time/--target-error: the most)")
      ->check(CLI::Range(kSppRange.lo, kSppRange.hi))
      ->each([a](const std::string&) { a->spp_given = true; });
  c->add_option("--time", a->time, "progressive: stop after the pass that reaches this many seconds")
      ->check(finite_number())
      ->check(CLI::PositiveNumber);
  c->add_option("--target-error", a->target_error, "progressive: stop when the estimated relative RMSE is below E")
      ->check(finite_number())
      ->check(CLI::Range(kTargetErrorMin, kTargetErrorMax));
  c->add_option_function<std::string>(
      "--seed", [a](const std::string& s) { a->seed = parse_u64("--seed", s); }, "random seed, 0 to 2^64 - 1")
      ->default_str(std::to_string(a->seed));
  c->add_option("--checkpoint", a->checkpoint,
                "write the exact sums so far to FILE (a partial render) between passes and when stopped");
  c->add_option("--checkpoint-every", a->checkpoint_every, "seconds between checkpoints (default 300; 0: every pass)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1e9));
  c->add_option("--resume", a->resume, "continue the render saved in a checkpoint (same scene, settings, seed, build)");
  c->add_option("--sampler", a->sampler, "sobol (default: Owen-scrambled Sobol points) or independent (PCG32)")
      ->check(CLI::IsMember(enum_names<SamplerKind>()));
  c->add_flag("--adaptive", a->adaptive,
              "adaptive sampling: a pilot allocates more samples to the pixels that need them (--spp: the mean)");
  c->add_option("--samples", a->samples, "partial render of sample indices A:B of every pixel, for rendeq merge");
  c->add_option("--threads", a->threads, "worker threads (0: all cores)")->check(CLI::Range(kThreadsRange.lo, kThreadsRange.hi));
  c->add_option("--resolution", a->resolution, "override the camera resolution, WxH");
  c->add_option("--estimator", a->estimator, "mis (default), nee (light sampling only) or bsdf (BSDF sampling only)")
      ->check(CLI::IsMember(enum_names<Estimator>()));
  c->add_option("--integrator", a->integrator, "path (default), direct, local (the classic local models), bdpt (bidirectional), lighttrace or auto (bdpt where the scene needs it; docs/bdpt.md)")
      ->check(CLI::IsMember(enum_names<IntegratorKind>()));
  a->local_opts = {
      c->add_option("--lighting", a->lighting, "local: material (each BRDF's own), phong, blinn-phong or cook-torrance")
          ->check(CLI::IsMember(enum_names<LocalLighting>())),
      c->add_option("--shading", a->shading, "local: flat, gouraud or phong (default)")
          ->check(CLI::IsMember(enum_names<LocalShading>())),
      c->add_option("--tessellation", a->tessellation,
                    "local: sphere latitude bands (0: 32 for flat/gouraud, exact spheres for phong)")
          ->check(CLI::Range(kTessellationRange.lo, kTessellationRange.hi)),
      c->add_option("--ambient", a->ambient, "local: l_a from the scene's \"local\" block (scene) or the environment")
          ->check(CLI::IsMember(enum_names<LocalAmbient>())),
      c->add_flag("--classic-specular", a->classic_specular, "local: c_s = ks (unnormalized) instead of ks N(sigma)")};
  c->add_option("--texture-filter", a->texture_filter,
                "image textures at camera hits: auto (default: trilinear for local, bilinear otherwise), bilinear "
                "or trilinear (mip-mapped over the pixel's footprint; docs/textures.md)")
      ->check(CLI::IsMember(enum_names<TextureFilter>()));
  c->add_option("--max-depth", a->max_depth, "maximum path depth (-1 unlimited, 0 emission, 1 direct)")
      ->check(CLI::Range(kMaxDepthRange.lo, kMaxDepthRange.hi));
  c->add_option("--png", a->png, "also write a tonemapped sRGB PNG preview");
  c->add_option("--exposure", a->exposure, "PNG exposure in stops")->check(finite_number());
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
