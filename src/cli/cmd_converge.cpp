// rendeq converge: error against time for each (estimator, sampler) series at doubling sample counts.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include "cli/commands.hpp"
#include "cli/converge_report.hpp"
#include "cli/values.hpp"
#include "rendeq/analysis/convergence.hpp"
#include "rendeq/app/exr_header.hpp"
#include "rendeq/integrators/bdpt.hpp"
#include "rendeq/integrators/local.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/app/stats.hpp"
#include "rendeq/scene/loader.hpp"

namespace rendeq::cli {

namespace fs = std::filesystem;

namespace {

struct ConvergeArgs {
  std::string scene, ref, out_dir, estimators = "bsdf,nee,mis", samplers = "sobol", resolution;
  std::vector<std::string> allow_paths;
  std::string integrators = "path";  // path: the --estimators; bdpt, lighttrace: one series each
  double max_time = 20.0;
  double ref_error = 0.005;
  bool local = true;
  int local_spp = 16;
  int max_spp = 1024, ref_spp = 4096, threads = 0;
  std::uint64_t seed = 0;
};

Estimator parse_estimator(const std::string& s) {
  if (auto e = enum_from_name<Estimator>(s)) return *e;
  throw CLI::ValidationError("--estimators", "unknown estimator '" + s + "' (known: bsdf, nee, mis)");
}

IntegratorKind parse_integrator(const std::string& s) {
  const auto k = enum_from_name<IntegratorKind>(s);
  if (k == IntegratorKind::kPath || k == IntegratorKind::kBdpt || k == IntegratorKind::kLightTrace) return *k;
  throw CLI::ValidationError("--integrators", "unknown integrator '" + s + "' (known: path, bdpt, lighttrace)");
}

// A sampler, optionally with adaptive sampling: "sobol", "independent", "sobol+adaptive", ...
SamplerKind parse_sampler(const std::string& s) {
  const std::string base = s.substr(0, s.find('+')), extra = s.size() > base.size() ? s.substr(base.size()) : "";
  if (extra.empty() || extra == "+adaptive")
    if (auto k = enum_from_name<SamplerKind>(base)) return *k;
  throw CLI::ValidationError("--samplers", "unknown sampler '" + s +
                                               "' (known: independent, sobol, each optionally +adaptive)");
}
bool is_adaptive(const std::string& s) { return s.size() > 9 && s.compare(s.size() - 9, 9, "+adaptive") == 0; }

// A comma-separated list, each name checked by `parse`; repeated names count once.
template <class Parse>
std::vector<std::string> parse_list(const std::string& list, const std::string& option, Parse parse) {
  std::vector<std::string> names;
  std::stringstream ss(list);
  std::string tok;
  while (std::getline(ss, tok, ','))
    if (!tok.empty()) {
      parse(tok);
      if (std::find(names.begin(), names.end(), tok) == names.end()) names.push_back(tok);
    }
  if (names.empty()) throw CLI::ValidationError(option, "empty list");
  return names;
}

// The reference: --ref, else the tracked reference/NAME.exr of the same size, else a cached render
// (sobol sampler, until its estimated relative RMSE is --ref-error or it has --ref-spp samples).
void find_reference(const ConvergeArgs& a, const Scene& scene, Image& ref, Image& var, std::string& origin) {
  auto load = [&](const std::string& p) {
    ref = read_exr(p);
    try {
      var = read_exr(p, "variance.");
    } catch (const IoError&) {
      var = Image();
    }
  };
  if (!a.ref.empty()) {
    load(a.ref);
    origin = a.ref;
  } else {
    fs::path scene_path(a.scene);
    fs::path tracked = scene_path.parent_path().parent_path() / "reference" / (scene_path.stem().string() + ".exr");
    if (fs::exists(tracked)) {
      load(tracked.string());
      if (ref.width == scene.camera.width && ref.height == scene.camera.height) {
        origin = tracked.string();
        return;
      }
    }
    std::ifstream in(a.scene, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const SamplerKind ref_sampler = SamplerKind::kSobol;
    std::ostringstream key;
    key << text.str() << "|" << scene.camera.width << "x" << scene.camera.height << "|" << a.ref_spp << "|"
        << sampler_name(ref_sampler) << "|" << std::setprecision(9) << a.ref_error << "|" << RENDEQ_VERSION;
    std::size_t h = std::hash<std::string>{}(key.str());
    fs::path cache = fs::path(".cache") / "references";
    fs::create_directories(cache);
    std::ostringstream name;
    name << scene_path.stem().string() << "-" << std::hex << h;
    fs::path exr = cache / (name.str() + ".exr");
    if (!fs::exists(exr)) {
      std::cerr << "converge: rendering a reference (" << sampler_name(ref_sampler) << ", to an estimated relative RMSE of "
                << a.ref_error << " or " << a.ref_spp << " spp) into " << exr << "\n";
      RenderSettings st;
      st.spp = a.ref_spp;
      st.target_error = a.ref_error;
      st.sampler = ref_sampler;
      st.seed = 0x5eed0000ull + a.seed;
      st.threads = a.threads;
      RenderResult r = render(scene, st);
      ExrRecord rec;
      rec.spp = std::uint64_t(r.stats.spp), rec.seed = st.seed, rec.sampler = sampler_name(st.sampler);
      write_exr(exr.string(), {{"", &r.image}, {"variance.", &r.variance}}, exr_attributes(rec));
      std::ostringstream target;
      target << a.ref_error;
      std::string command = "rendeq render " + a.scene + " --spp " + std::to_string(st.spp) + " --seed " +
                            std::to_string(st.seed) + " --sampler " + sampler_name(st.sampler) + " --variance";
      if (a.ref_error > 0) command += " --target-error " + target.str();
      nlohmann::json j{{"scene", a.scene},
                       {"spp", r.stats.spp},
                       {"max_spp", st.spp},
                       {"target_error", a.ref_error},
                       {"estimated_relative_rmse", r.stats.estimated_rel_error},
                       {"stop_reason", r.stats.stop_reason},
                       {"seconds", r.stats.seconds},
                       {"seed", st.seed},
                       {"sampler", sampler_name(st.sampler)},
                       {"version", RENDEQ_VERSION},
                       {"command", command}};
      make_utf8(j);  // the scene path is bytes
      write_text((cache / (name.str() + ".json")).string(), j.dump(2) + "\n");
    }
    load(exr.string());
    origin = exr.string() + " (cached)";
  }
  if (ref.width != scene.camera.width || ref.height != scene.camera.height)
    throw CLI::ValidationError("--ref", "reference is " + std::to_string(ref.width) + "x" + std::to_string(ref.height) +
                                            ", the render " + std::to_string(scene.camera.width) + "x" +
                                            std::to_string(scene.camera.height));
}

// Renders every series at 1, 2, 4, ... spp until --max-spp, its --max-time, or its error within
// twice the reference's own. The series are interleaved at each sample count, so a change in the
// machine's load hits all alike.
void run_series(const ConvergeArgs& a, const Scene& scene, const Image& ref, const Image& ref_var, double ref_err,
                std::vector<Series>& series) {
  for (int spp = 1; spp <= a.max_spp; spp *= 2) {
    bool any = false;
    for (Series& s : series) {
      if (s.done) continue;
      if (s.total >= a.max_time) {
        s.done = true;
        continue;
      }
      any = true;
      RenderSettings st;
      st.estimator = s.est;
      st.integrator = s.integrator;
      st.sampler = s.kind;
      st.adaptive = is_adaptive(s.sampler);
      st.spp = spp;
      st.seed = a.seed + std::uint64_t(spp) + ((s.index + 1) << 32);  // independent points and series
      st.threads = a.threads;
      RenderResult r = render(scene, st);
      ConvergencePoint p = measure_error(r.image, ref, ref_var);
      p.estimator = s.name;
      p.sampler = s.sampler;
      p.spp = spp;
      p.seconds = r.stats.seconds;
      s.total += r.stats.seconds;
      s.pts.push_back(p);
      std::fprintf(stderr, "converge: %-17s %6d spp %8.3f s  rel RMSE %.4g\n", s.name.c_str(), spp, p.seconds, p.rel_rmse);
      if (p.rel_rmse < 2.0 * ref_err) {
        std::fprintf(stderr, "converge: %s stops: its error is within twice the reference's own\n", s.name.c_str());
        s.done = true;
      }
    }
    if (!any) break;
  }
}

// Series in table order: by estimator, then by sampler as listed. With one sampler a series is
// named after its estimator alone, as before samplers were compared. The seed index of estimator e
// with the s-th sampler is s * (number of estimators) + e, so a single-sampler study keeps its seeds.
// The bidirectional integrators follow the estimators, one series per sampler each (docs/bdpt.md).
std::vector<Series> make_series(std::vector<std::string> names, const std::vector<std::string>& samplers,
                                const std::vector<std::string>& integrators) {
  std::vector<Series> series;
  if (std::find(integrators.begin(), integrators.end(), "path") == integrators.end()) names.clear();
  for (const std::string& in : integrators)
    if (in != "path") names.push_back(in);
  for (std::size_t ei = 0; ei < names.size(); ++ei)
    for (std::size_t si = 0; si < samplers.size(); ++si) {
      Series s;
      s.estimator = names[ei];
      s.sampler = samplers[si];
      s.name = samplers.size() == 1 ? s.estimator : s.estimator + "/" + s.sampler;
      const auto k = enum_from_name<IntegratorKind>(s.estimator);
      if (k == IntegratorKind::kBdpt || k == IntegratorKind::kLightTrace) {
        if (is_adaptive(s.sampler))
          throw CLI::ValidationError("--integrators", s.estimator + " does not do adaptive sampling (--samplers " + s.sampler + ")");
        s.integrator = *k;
      } else {
        s.est = parse_estimator(s.estimator);
      }
      s.kind = parse_sampler(s.sampler);
      s.index = si * names.size() + ei;
      series.push_back(s);
    }
  return series;
}

// The local models join as single points: fast and biased (no shadows, no interreflection). Their
// pixel positions come from `sampler` (the first listed).
std::vector<ConvergencePoint> local_points(const ConvergeArgs& a, const Scene& scene, const Image& ref,
                                           const Image& ref_var, const std::string& sampler) {
  std::vector<ConvergencePoint> pts;
  for (auto [name, shading] : {std::pair{"local-flat", LocalShading::kFlat}, std::pair{"local-gouraud", LocalShading::kGouraud},
                               std::pair{"local-phong", LocalShading::kPhong}}) {
    RenderSettings st;
    st.integrator = IntegratorKind::kLocal;
    st.spp = a.local_spp;
    st.seed = a.seed;
    st.sampler = parse_sampler(sampler);
    st.threads = a.threads;
    LocalSettings ls;
    ls.shading = shading;
    RenderResult r = render_local(scene, st, ls);
    ConvergencePoint p = measure_error(r.image, ref, ref_var);
    p.estimator = name;
    p.sampler = sampler;
    p.spp = st.spp;
    p.seconds = r.stats.seconds;
    pts.push_back(p);
  }
  return pts;
}

int run(const ConvergeArgs& a) {
  LoadOptions lo;
  if (!a.resolution.empty()) lo.resolution = parse_resolution(a.resolution);
  lo.allow_paths = a.allow_paths;
  const std::vector<std::string> names = parse_list(a.estimators, "--estimators", parse_estimator);
  const std::vector<std::string> samplers = parse_list(a.samplers, "--samplers", parse_sampler);
  const std::vector<std::string> integrators = parse_list(a.integrators, "--integrators", parse_integrator);
  fs::create_directories(a.out_dir);
  const fs::path dir(a.out_dir);
  const std::vector<std::string> outputs{(dir / "convergence.csv").string(), (dir / "convergence.md").string(),
                                         (dir / "summary.json").string(), (dir / "convergence.png").string()};
  check_outputs(outputs, {a.scene, a.ref});
  auto scene = load_scene(a.scene, lo);
  std::vector<std::string> inputs = scene->inputs;
  inputs.push_back(a.ref);
  check_outputs(outputs, inputs);
  Image ref, ref_var;
  std::string origin;
  find_reference(a, *scene, ref, ref_var, origin);

  // The reference's own estimated error: points below twice it measure the reference, not the render.
  const double ref_err = ref_var.px.empty() ? 0.0 : estimated_relative_rmse(ref, ref_var);
  if (ref_err > 0) std::fprintf(stderr, "converge: reference's estimated relative RMSE %.4g\n", ref_err);

  std::vector<Series> series = make_series(names, samplers, integrators);
  run_series(a, *scene, ref, ref_var, ref_err, series);
  std::vector<EstimatorSummary> sums;
  for (const Series& s : series) {
    const std::vector<std::string> cannot = integrator_warnings(*scene, s.integrator);
    const std::string misses = s.integrator == IntegratorKind::kPath ? estimator_misses(*scene, s.est)
                               : cannot.empty()                     ? std::string()
                                                                    : cannot.front();
    EstimatorSummary sum = summarize(s.name, s.pts, misses);
    sum.sampler = s.sampler;
    sums.push_back(sum);
  }
  std::vector<ConvergencePoint> local_pts;
  if (a.local) local_pts = local_points(a, *scene, ref, ref_var, samplers.front());

  Study study{a.scene, origin, scene->camera.width, scene->camera.height, ref_err, names, samplers,
              a.max_time, a.max_spp, a.seed, a.local_spp, std::move(series), std::move(sums), std::move(local_pts)};
  write_text((dir / "convergence.csv").string(), study_csv(study));
  const std::string md = study_markdown(study);
  write_text((dir / "convergence.md").string(), md);
  std::cout << md;
  write_text((dir / "summary.json").string(), study_json(study).dump(2) + "\n");

  // The plot is an output like the others: without it the study failed (exit 1; the tables are written).
  if (!run_plot_script("plot_convergence.py", {(fs::path(a.out_dir) / "convergence.csv").string(),
                                               (fs::path(a.out_dir) / "convergence.png").string(), a.scene}))
    return 1;
  return 0;
}

}  // namespace

Command add_converge_command(CLI::App& app) {
  auto a = std::make_shared<ConvergeArgs>();
  auto* c = app.add_subcommand("converge", "error against time for each estimator and sampler (CSV, Markdown table, plot)");
  c->add_option("scene", a->scene, "scene file (JSON)")->required();
  add_allow_path_option(c, a->allow_paths);
  c->add_option("-o,--output", a->out_dir, "output directory")->required();
  c->add_option("--ref", a->ref, "reference EXR (default: reference/NAME.exr, else a cached high-spp render)");
  c->add_option("--estimators", a->estimators, "comma-separated: bsdf, nee, mis");
  c->add_option("--integrators", a->integrators,
                "comma-separated: path (default: the --estimators), bdpt, lighttrace (one series each per sampler)");
  c->add_option("--samplers", a->samplers,
                "comma-separated: sobol (default), independent, sobol+adaptive, independent+adaptive; each "
                "(estimator, sampler) pair is one series");
  c->add_option("--max-time", a->max_time, "seconds per series (its doubling stops once exceeded)")
      ->check(finite_number())
      ->check(CLI::PositiveNumber);
  c->add_option("--max-spp", a->max_spp, "largest spp")->check(CLI::Range(1, 1 << 20));
  c->add_option("--ref-spp", a->ref_spp, "most spp of a reference rendered for the study")->check(CLI::Range(1, 1 << 24));
  c->add_option("--ref-error", a->ref_error,
                "estimated relative RMSE at which a reference rendered for the study stops (0: always --ref-spp)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--resolution", a->resolution, "override the camera resolution, WxH");
  c->add_option_function<std::string>(
      "--seed", [a](const std::string& s) { a->seed = parse_u64("--seed", s); }, "random seed, 0 to 2^64 - 1")
      ->default_str(std::to_string(a->seed));
  c->add_option("--threads", a->threads, "worker threads (0: all cores)");
  c->add_flag("!--no-local", a->local, "leave out the local models' points");
  c->add_option("--local-spp", a->local_spp, "spp of the local models' points")->check(CLI::Range(1, 1 << 16));
  return {c, [a] { return run(*a); }};
}

}  // namespace rendeq::cli
