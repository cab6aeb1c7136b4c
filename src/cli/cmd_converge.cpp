// rendeq converge: error against time for each (estimator, sampler) series at doubling sample counts.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include "cli/commands.hpp"
#include "cli/values.hpp"
#include "rendeq/analysis/convergence.hpp"
#include "rendeq/integrators/local.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/io/stats.hpp"
#include "rendeq/scene/loader.hpp"

namespace rendeq::cli {

namespace fs = std::filesystem;

namespace {

struct ConvergeArgs {
  std::string scene, ref, out_dir, estimators = "bsdf,nee,mis", samplers = "sobol", resolution;
  double max_time = 20.0;
  double ref_error = 0.005;
  bool local = true;
  int local_spp = 16;
  int max_spp = 1024, ref_spp = 4096, threads = 0;
  std::uint64_t seed = 0;
};

Estimator parse_estimator(const std::string& s) {
  if (s == "mis") return Estimator::kMis;
  if (s == "nee") return Estimator::kNee;
  if (s == "bsdf") return Estimator::kBsdf;
  throw CLI::ValidationError("--estimators", "unknown estimator '" + s + "' (known: bsdf, nee, mis)");
}

SamplerKind parse_sampler(const std::string& s) {
  if (s == "sobol") return SamplerKind::kSobol;
  if (s == "independent") return SamplerKind::kIndependent;
  throw CLI::ValidationError("--samplers", "unknown sampler '" + s + "' (known: independent, sobol)");
}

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

std::string fmt(double v, int prec = 4) {
  if (v < 0) return "not reached";
  std::ostringstream os;
  os << std::setprecision(prec) << v;
  return os.str();
}

// A time in the summary JSON: null when the target was not reached.
nlohmann::json time_json(double t) { return t < 0 ? nlohmann::json(nullptr) : nlohmann::json(t); }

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
      write_exr(exr.string(), {{"", &r.image}, {"variance.", &r.variance}},
                {{"rendeq:spp", std::to_string(r.stats.spp)}, {"rendeq:seed", std::to_string(st.seed)},
                 {"rendeq:sampler", sampler_name(st.sampler)}});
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

// One curve of the study: an estimator with a sampler.
struct Series {
  std::string name, estimator, sampler;
  Estimator est = Estimator::kMis;
  SamplerKind kind = SamplerKind::kSobol;
  std::uint64_t index = 0;  // seeds: independent per point and series
  std::vector<ConvergencePoint> pts;
  double total = 0;
  bool done = false;
};

int run(const ConvergeArgs& a) {
  LoadOptions lo;
  if (!a.resolution.empty()) lo.resolution = parse_resolution(a.resolution);
  const std::vector<std::string> names = parse_list(a.estimators, "--estimators", parse_estimator);
  const std::vector<std::string> samplers = parse_list(a.samplers, "--samplers", parse_sampler);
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

  // Series in table order: by estimator, then by sampler as listed. With one sampler a series is
  // named after its estimator alone, as before samplers were compared. The seed index of estimator e
  // with the s-th sampler is s * (number of estimators) + e, so a single-sampler study keeps its seeds.
  std::vector<Series> series;
  for (std::size_t ei = 0; ei < names.size(); ++ei)
    for (std::size_t si = 0; si < samplers.size(); ++si) {
      Series s;
      s.estimator = names[ei];
      s.sampler = samplers[si];
      s.name = samplers.size() == 1 ? s.estimator : s.estimator + "/" + s.sampler;
      s.est = parse_estimator(s.estimator);
      s.kind = parse_sampler(s.sampler);
      s.index = si * names.size() + ei;
      series.push_back(s);
    }

  // The series are interleaved at each sample count, so a change in the machine's load hits all alike.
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
      st.sampler = s.kind;
      st.spp = spp;
      st.seed = a.seed + std::uint64_t(spp) + ((s.index + 1) << 32);  // independent points and series
      st.threads = a.threads;
      RenderResult r = render(*scene, st);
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
  std::vector<EstimatorSummary> sums;
  std::vector<ConvergencePoint> all;
  for (const Series& s : series) {
    EstimatorSummary sum = summarize(s.name, s.pts, estimator_misses(*scene, s.est));
    sum.sampler = s.sampler;
    sums.push_back(sum);
    all.insert(all.end(), s.pts.begin(), s.pts.end());
  }

  // The local models join as single points: fast and biased (no shadows, no interreflection). Their
  // pixel positions come from the first sampler listed.
  std::vector<ConvergencePoint> local_pts;
  if (a.local) {
    for (auto [name, shading] : {std::pair{"local-flat", LocalShading::kFlat}, std::pair{"local-gouraud", LocalShading::kGouraud},
                                 std::pair{"local-phong", LocalShading::kPhong}}) {
      RenderSettings st;
      st.integrator = IntegratorKind::kLocal;
      st.spp = a.local_spp;
      st.seed = a.seed;
      st.sampler = parse_sampler(samplers.front());
      st.threads = a.threads;
      LocalSettings ls;
      ls.shading = shading;
      RenderResult r = render_local(*scene, st, ls);
      ConvergencePoint p = measure_error(r.image, ref, ref_var);
      p.estimator = name;
      p.sampler = samplers.front();
      p.spp = st.spp;
      p.seconds = r.stats.seconds;
      local_pts.push_back(p);
      all.push_back(p);
    }
  }

  // CSV: one row per point. `series` is the curve's name, `estimator` the estimator (or local model).
  std::ostringstream csv;
  csv << "series,estimator,sampler,spp,seconds,rmse,relmse,rel_rmse\n" << std::setprecision(9);
  for (const Series& s : series)
    for (const auto& p : s.pts)
      csv << s.name << "," << s.estimator << "," << s.sampler << "," << p.spp << "," << p.seconds << "," << p.rmse << ","
          << p.relmse << "," << p.rel_rmse << "\n";
  for (const auto& p : local_pts)
    csv << p.estimator << "," << p.estimator << "," << p.sampler << "," << p.spp << "," << p.seconds << "," << p.rmse
        << "," << p.relmse << "," << p.rel_rmse << "\n";
  write_text((fs::path(a.out_dir) / "convergence.csv").string(), csv.str());

  std::ostringstream md;
  md << "Convergence of `" << a.scene << "` (" << scene->camera.width << "x" << scene->camera.height
     << ") against " << origin << " (its own estimated relative RMSE " << fmt(ref_err, 3) << ").\n\n"
     << "| series | sampler | slope (log rel. RMSE / log time) | time to 10% | 5% | 2% | 1% | efficiency 1/(MSE·s) | "
        "last point | rel. RMSE | relMSE | note |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t i = 0; i < sums.size(); ++i) {
    const EstimatorSummary& s = sums[i];
    std::ostringstream slope;
    slope << std::setprecision(3) << s.slope;
    md << "| " << s.estimator << " | " << s.sampler << " | "
       << (s.biased || s.fitted < 2 ? "not fitted" : slope.str());
    for (double t : s.time_to) md << " | " << (s.biased ? "-" : t < 0 ? "not reached" : fmt(t, 3) + " s");
    md << " | " << (s.fitted > 0 ? fmt(s.efficiency, 3) : "-");
    if (series[i].pts.empty()) {
      md << " | - | - | -";
    } else {
      const ConvergencePoint& last = series[i].pts.back();
      md << " | " << last.spp << " spp, " << fmt(last.seconds, 3) << " s | " << fmt(last.rel_rmse, 3) << " | "
         << fmt(last.relmse, 3);
    }
    md << " | " << (s.biased ? "biased: misses " + s.misses : "unbiased") << " |\n";
  }
  // With both samplers: how much each estimator gains from the QMC points.
  const bool both = std::find(samplers.begin(), samplers.end(), "sobol") != samplers.end() &&
                    std::find(samplers.begin(), samplers.end(), "independent") != samplers.end();
  if (both) {
    md << "\nSobol against independent samples, per estimator (ratios of the rows above):\n\n"
       << "| estimator | efficiency sobol / independent | rel. RMSE independent / sobol at the last common spp |\n"
       << "| --- | --- | --- |\n";
    for (const std::string& e : names) {
      const EstimatorSummary *so = nullptr, *in = nullptr;
      const Series *sso = nullptr, *sin = nullptr;
      for (std::size_t i = 0; i < sums.size(); ++i)
        if (series[i].estimator == e) {
          if (series[i].sampler == "sobol") so = &sums[i], sso = &series[i];
          else in = &sums[i], sin = &series[i];
        }
      md << "| " << e << " | "
         << (so->fitted > 0 && in->fitted > 0 && in->efficiency > 0 ? fmt(so->efficiency / in->efficiency, 3) : "-") << " | ";
      std::size_t n = std::min(sso->pts.size(), sin->pts.size());
      if (n > 0 && sso->pts[n - 1].rel_rmse > 0)
        md << fmt(sin->pts[n - 1].rel_rmse / sso->pts[n - 1].rel_rmse, 3) << " (" << sso->pts[n - 1].spp << " spp)";
      else
        md << "-";
      md << " |\n";
    }
  }
  if (!local_pts.empty()) {
    md << "\nThe classic local models, one point each (" << a.local_spp
       << " spp; biased: no shadows, no interreflection):\n\n| model | time (s) | rel. RMSE | relMSE |\n| --- | --- | --- | --- |\n";
    for (const auto& p : local_pts)
      md << "| " << p.estimator << " | " << fmt(p.seconds, 3) << " | " << fmt(p.rel_rmse, 3) << " | " << fmt(p.relmse, 3)
         << " |\n";
  }
  write_text((fs::path(a.out_dir) / "convergence.md").string(), md.str());
  std::cout << md.str();

  // summary.json: per series; a target not reached is null, as is the slope of fewer than two points.
  nlohmann::json j;
  j["scene"] = a.scene;
  j["resolution"] = {scene->camera.width, scene->camera.height};
  j["reference"] = origin;
  j["reference_estimated_rel_rmse"] = ref_err;
  j["study"] = {{"estimators", names}, {"samplers", samplers}, {"max_time", a.max_time}, {"max_spp", a.max_spp},
                {"seed", a.seed}};
  j["series"] = nlohmann::json::object();
  for (std::size_t i = 0; i < sums.size(); ++i) {
    const EstimatorSummary& s = sums[i];
    nlohmann::json to = {{"0.1", time_json(s.time_to[0])}, {"0.05", time_json(s.time_to[1])},
                         {"0.02", time_json(s.time_to[2])}, {"0.01", time_json(s.time_to[3])}};
    nlohmann::json last = nullptr;
    if (!series[i].pts.empty()) {
      const ConvergencePoint& p = series[i].pts.back();
      last = {{"spp", p.spp}, {"seconds", p.seconds}, {"rmse", p.rmse}, {"relmse", p.relmse}, {"rel_rmse", p.rel_rmse}};
    }
    j["series"][s.estimator] = {
        {"estimator", series[i].estimator},
        {"sampler", s.sampler},
        {"biased", s.biased},
        {"misses", s.misses},
        {"slope", s.fitted >= 2 ? nlohmann::json(s.slope) : nlohmann::json(nullptr)},
        {"points", series[i].pts.size()},
        {"seconds_to_rel_rmse", to},
        {"efficiency", s.fitted > 0 ? nlohmann::json(s.efficiency) : nlohmann::json(nullptr)},
        {"last", last}};
  }
  j["local"] = nlohmann::json::object();
  for (const auto& p : local_pts)
    j["local"][p.estimator] = {{"spp", p.spp}, {"seconds", p.seconds}, {"rmse", p.rmse}, {"relmse", p.relmse},
                               {"rel_rmse", p.rel_rmse}};
  make_utf8(j);  // paths are bytes
  write_text((fs::path(a.out_dir) / "summary.json").string(), j.dump(2) + "\n");

  run_plot_script("plot_convergence.py", {(fs::path(a.out_dir) / "convergence.csv").string(),
                                          (fs::path(a.out_dir) / "convergence.png").string(), a.scene});
  return 0;
}

}  // namespace

Command add_converge_command(CLI::App& app) {
  auto a = std::make_shared<ConvergeArgs>();
  auto* c = app.add_subcommand("converge", "error against time for each estimator and sampler (CSV, Markdown table, plot)");
  c->add_option("scene", a->scene, "scene file (JSON)")->required();
  c->add_option("-o,--output", a->out_dir, "output directory")->required();
  c->add_option("--ref", a->ref, "reference EXR (default: reference/NAME.exr, else a cached high-spp render)");
  c->add_option("--estimators", a->estimators, "comma-separated: bsdf, nee, mis");
  c->add_option("--samplers", a->samplers,
                "comma-separated: sobol (default), independent; each (estimator, sampler) pair is one series");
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
      "--seed", [a](const std::string& s) { a->seed = parse_u64("--seed", s); }, "random seed, 0 to 2^64 - 1");
  c->add_option("--threads", a->threads, "worker threads (0: all cores)");
  c->add_flag("!--no-local", a->local, "leave out the local models' points");
  c->add_option("--local-spp", a->local_spp, "spp of the local models' points")->check(CLI::Range(1, 1 << 16));
  return {c, [a] { return run(*a); }};
}

}  // namespace rendeq::cli
