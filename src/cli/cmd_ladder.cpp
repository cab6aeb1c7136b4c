// rendeq ladder: the same scene from the cheapest local model up to full global illumination, each
// rung's time and error against the full reference (docs/effects.md, "The effect ladder").
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include "cli/commands.hpp"
#include "cli/text_blocks.hpp"
#include "cli/values.hpp"
#include "rendeq/app/exr_header.hpp"
#include "rendeq/film/metrics.hpp"
#include "rendeq/integrators/bdpt.hpp"
#include "rendeq/integrators/ladder.hpp"
#include "rendeq/integrators/local.hpp"
#include "rendeq/io/heatmap.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/app/stats.hpp"
#include "rendeq/scene/loader.hpp"

namespace rendeq::cli {

namespace fs = std::filesystem;

namespace {

struct LadderArgs {
  std::string scene, ref, out_dir, resolution, ref_integrator = "auto";
  std::vector<std::string> allow_paths;
  int spp = 64, ref_spp = 1024, threads = 0;
  std::uint64_t seed = 0;
  float exposure = 0.f;
};

using Rung = LadderRung;
const std::vector<Rung>& rungs() { return ladder_rungs(); }

// Every file the ladder writes into dir (checked against the inputs before the renders).
std::vector<std::string> ladder_outputs(const fs::path& dir, bool have_ref) {
  std::vector<std::string> out{(dir / "ladder.md").string(), (dir / "ladder.json").string(),
                               (dir / "ladder.csv").string(), (dir / "ladder-strip.png").string()};
  if (!have_ref) out.push_back((dir / "reference.exr").string()), out.push_back((dir / "reference.png").string());
  for (std::size_t i = 0; i < rungs().size(); ++i) {
    const std::string stem = std::to_string(i + 1) + "-" + rungs()[i].id;
    for (const char* ext : {".exr", ".png", "-error.png"}) out.push_back((dir / (stem + ext)).string());
  }
  return out;
}

// The scene, after checking that no output would overwrite an input (the scene's own files too).
std::unique_ptr<Scene> load_ladder_scene(const LadderArgs& a, const fs::path& dir) {
  LoadOptions lo;
  if (!a.resolution.empty()) lo.resolution = parse_resolution(a.resolution);
  lo.allow_paths = a.allow_paths;
  fs::create_directories(dir);
  const std::vector<std::string> outputs = ladder_outputs(dir, !a.ref.empty());
  check_outputs(outputs, {a.scene, a.ref});
  auto scene = load_scene(a.scene, lo);
  std::vector<std::string> inputs = scene->inputs;
  inputs.push_back(a.ref);
  check_outputs(outputs, inputs);
  return scene;
}

struct Reference {
  Image image;
  std::string origin;  // where it comes from, for the report
};

// The reference: --ref, or a render at --ref-spp written to reference.exr/png, by the estimator that
// --ref-integrator names; auto: bdpt where the scene has light that path tracing reaches poorly
// (choose_integrator; docs/effects.md, "The effect ladder").
Reference ladder_reference(const LadderArgs& a, const Scene& scene, const fs::path& dir) {
  Reference ref;
  if (!a.ref.empty()) {
    ref.image = read_exr(a.ref);
    ref.origin = a.ref;
  } else {
    RenderSettings st;
    st.spp = a.ref_spp;
    st.seed = a.seed + 0x9e3779b9ull;  // independent of the rungs' samples
    st.threads = a.threads;
    st.integrator = enum_option<IntegratorKind>("--ref-integrator", a.ref_integrator);
    std::string why;
    if (st.integrator == IntegratorKind::kAuto) {
      const IntegratorChoice c = choose_integrator(scene);
      st.integrator = c.kind;
      why = " (auto: " + c.reason + ")";
    }
    const std::string name = enum_name(st.integrator);
    std::fprintf(stderr, "ladder: rendering the reference at %d spp with %s%s\n", st.spp, name.c_str(), why.c_str());
    RenderResult r = render(scene, st);
    ref.image = r.image;
    ExrRecord rec;
    rec.spp = std::uint64_t(st.spp), rec.seed = st.seed, rec.integrator = name;
    write_exr((dir / "reference.exr").string(), {{"", &r.image}, {"variance.", &r.variance}}, exr_attributes(rec));
    write_png((dir / "reference.png").string(), r.image, a.exposure);
    ref.origin = "a " + name + " reference at " + std::to_string(st.spp) + " spp" + why + " (reference.exr)";
  }
  if (ref.image.width != scene.camera.width || ref.image.height != scene.camera.height)
    throw CLI::ValidationError("--ref", "reference size differs from the scene's resolution");
  return ref;
}

struct Row {
  const Rung* rung;
  double seconds;
  ImageMetrics m;
  Image img;
};

// Every rung rendered at --spp with --seed and compared with the reference.
std::vector<Row> render_rungs(const LadderArgs& a, const Scene& scene, const Image& ref) {
  std::vector<Row> rows;
  for (const Rung& rung : rungs()) {
    RenderSettings st;
    st.spp = a.spp;
    st.seed = a.seed;
    st.threads = a.threads;
    RenderResult r;
    if (rung.local) {
      LocalSettings ls;
      ls.shading = rung.shading;
      st.integrator = IntegratorKind::kLocal;
      r = render_local(scene, st, ls);
    } else {
      const ParsedEffects e = parse_effects(rung.effects);
      st.effects = e.limits;
      st.max_depth = e.max_depth.value_or(-1);
      r = render(scene, st);
    }
    rows.push_back({&rung, r.stats.seconds, compare_images(r.image, ref), r.image});
    std::fprintf(stderr, "ladder: %-18s %8.3f s  rel RMSE %.4g\n", rung.id.c_str(), r.stats.seconds,
                 rows.back().m.overall.rel_rmse);
  }
  return rows;
}

// One error scale for every map: the 99th percentile of the worst rung's error.
double error_scale(const std::vector<Row>& rows, const Image& ref) {
  double vmax = 0;
  for (const Row& r : rows) {
    Image e = abs_error_image(r.img, ref);
    std::vector<float> v;
    for (auto& p : e.px) v.push_back(p.x);
    std::sort(v.begin(), v.end());
    vmax = std::max(vmax, double(v[std::size_t(0.99 * double(v.size() - 1))]));
  }
  if (!(vmax > 0)) vmax = 1e-6;
  return vmax;
}

// A number as the ladder's table shows it: 3 significant digits.
std::string cell(double v) {
  std::ostringstream os;
  os << std::setprecision(3) << v;
  return os.str();
}

// ladder.md, ladder.json (its blocks, read by `rendeq report`) and ladder.csv (the table also goes to
// stdout), and each rung's EXR, PNG and error map.
void write_ladder(const LadderArgs& a, const fs::path& dir, const std::vector<Row>& rows, const Reference& ref,
                  double vmax) {
  const double full = rows.back().seconds;
  std::ostringstream caption, csv;
  caption << "Effect ladder of `" << a.scene << "` (" << ref.image.width << "x" << ref.image.height << ", " << a.spp
          << " spp per rung), errors against " << ref.origin << "; error maps from 0 to " << vmax
          << " (mean over RGB of |error|).";
  TextBlock table{"", {"rung", "what it simulates", "time (s)", "time / full", "rel. RMSE", "relMSE", "PSNR (dB)"}, {}};
  csv << "rung,description,seconds,time_fraction,rel_rmse,relmse,psnr\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    table.rows.push_back({std::to_string(i + 1) + ". " + r.rung->id, r.rung->description, cell(r.seconds),
                          cell(r.seconds / full), cell(r.m.overall.rel_rmse), cell(r.m.overall.relmse),
                          cell(r.m.overall.psnr)});
    csv << std::setprecision(9) << r.rung->id << ",\"" << r.rung->description << "\"," << r.seconds << ","
        << r.seconds / full << "," << r.m.overall.rel_rmse << "," << r.m.overall.relmse << "," << r.m.overall.psnr
        << "\n";
    std::string stem = std::to_string(i + 1) + "-" + r.rung->id;
    write_exr((dir / (stem + ".exr")).string(), {{"", &r.img}});
    write_png((dir / (stem + ".png")).string(), r.img, a.exposure);
    write_error_heatmap((dir / (stem + "-error.png")).string(), r.img, ref.image, vmax);
  }
  const std::vector<TextBlock> blocks{{caption.str(), {}, {}}, table};
  const std::string md = blocks_markdown(blocks);
  nlohmann::json js{{"scene", a.scene}, {"blocks", blocks_json(blocks)}};
  make_utf8(js);  // paths are bytes
  write_text((dir / "ladder.md").string(), md);
  write_text((dir / "ladder.json").string(), js.dump(2) + "\n");
  write_text((dir / "ladder.csv").string(), csv.str());
  std::cout << md;
}

int run(const LadderArgs& a) {
  const fs::path dir(a.out_dir);
  auto scene = load_ladder_scene(a, dir);
  const Reference ref = ladder_reference(a, *scene, dir);
  const std::vector<Row> rows = render_rungs(a, *scene, ref.image);
  const double vmax = error_scale(rows, ref.image);
  write_ladder(a, dir, rows, ref, vmax);
  std::ostringstream v;
  v << vmax;
  if (!run_plot_script("plot_ladder.py", {dir.string(), v.str()})) return 1;  // the plot is an output: exit 1
  return 0;
}

}  // namespace

Command add_ladder_command(CLI::App& app) {
  auto a = std::make_shared<LadderArgs>();
  auto* c = app.add_subcommand("ladder", "the effect ladder: local models up to full global illumination");
  c->add_option("scene", a->scene, "scene file (JSON)")->required();
  add_allow_path_option(c, a->allow_paths);
  c->add_option("-o,--output", a->out_dir, "output directory")->required();
  c->add_option("--ref", a->ref, "reference EXR (default: a path-traced render at --ref-spp)");
  c->add_option("--spp", a->spp, "samples per pixel of every rung")->check(CLI::Range(1, 1 << 20));
  c->add_option("--ref-spp", a->ref_spp, "spp of the reference when it is rendered")->check(CLI::Range(1, 1 << 24));
  c->add_option("--ref-integrator", a->ref_integrator,
                "estimator of the rendered reference: auto (default: bdpt where the scene needs it), path or bdpt")
      ->check(CLI::IsMember({"auto", "path", "bdpt"}));
  c->add_option("--resolution", a->resolution, "override the camera resolution, WxH");
  c->add_option_function<std::string>(
      "--seed", [a](const std::string& s) { a->seed = parse_u64("--seed", s); }, "random seed, 0 to 2^64 - 1")
      ->default_str(std::to_string(a->seed));
  c->add_option("--threads", a->threads, "worker threads (0: all cores)");
  c->add_option("--exposure", a->exposure, "PNG exposure in stops")->check(finite_number());
  return {c, [a] { return run(*a); }};
}

}  // namespace rendeq::cli
