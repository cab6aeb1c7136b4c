// rendeq compare: error metrics of an image against a reference, optional heatmap and JSON.
#include <cmath>
#include <cstdio>
#include <memory>
#include "cli/commands.hpp"
#include "cli/values.hpp"
#include "rendeq/film/metrics.hpp"
#include "rendeq/io/heatmap.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/app/stats.hpp"

namespace rendeq::cli {

namespace {

struct CompareArgs {
  std::string a, ref, heatmap, json;
  double heatmap_max = 0.0;
  bool quiet = false;
};

std::string fmt(double v) {
  if (std::isinf(v)) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

int run(const CompareArgs& a) {
  check_outputs({a.heatmap, a.json}, {a.a, a.ref});
  check_image_name(a.heatmap, "--heatmap", ".png");
  Image img = read_exr(a.a), ref = read_exr(a.ref);
  if (img.width != ref.width || img.height != ref.height)
    throw CLI::ValidationError("compare", a.a + " is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                                              " but " + a.ref + " is " + std::to_string(ref.width) + "x" +
                                              std::to_string(ref.height) + ": images of different sizes cannot be compared");
  ImageMetrics m = compare_images(img, ref);
  auto js = metrics_json(m);
  js["image"] = a.a;
  js["reference"] = a.ref;
  if (!a.heatmap.empty()) {
    double vmax = write_error_heatmap(a.heatmap, img, ref, a.heatmap_max);
    js["heatmap"] = {{"file", a.heatmap}, {"error", "mean over channels of |a-b|"}, {"max", vmax}};
  }
  make_utf8(js);  // the image paths are bytes
  if (!a.json.empty()) write_text(a.json, js.dump(2) + "\n");
  if (!a.quiet) {
    std::printf("%s vs reference %s (%dx%d)\n", a.a.c_str(), a.ref.c_str(), m.width, m.height);
    std::printf("%-8s %12s %12s %12s %12s %10s\n", "channel", "RMSE", "rel.RMSE", "relMSE", "MAE", "PSNR(dB)");
    const char* names[4] = {"R", "G", "B", "overall"};
    for (int c = 0; c < 4; ++c) {
      const ErrorStats& s = c < 3 ? m.channel[c] : m.overall;
      std::printf("%-8s %12s %12s %12s %12s %10s\n", names[c], fmt(s.rmse).c_str(), fmt(s.rel_rmse).c_str(),
                  fmt(s.relmse).c_str(), fmt(s.mae).c_str(), fmt(s.psnr).c_str());
    }
    if (m.nonfinite) std::printf("warning: %llu non-finite values skipped\n", (unsigned long long)m.nonfinite);
  }
  return 0;
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  auto* c = app.add_subcommand(
      "compare", "error metrics of image A against reference B (docs/local-models.md, \"Comparing images\")");
  c->add_option("A", a->a, "image to measure (EXR)")->required()->check(CLI::ExistingFile);
  c->add_option("B", a->ref, "reference image (EXR)")->required()->check(CLI::ExistingFile);
  c->add_option("--heatmap", a->heatmap, "write a false-colour map of |A-B| with a colour bar (PNG)");
  c->add_option("--heatmap-max", a->heatmap_max, "error at the top of the colour bar (default: 99th percentile)")
      ->check(finite_number())
      ->check(CLI::PositiveNumber);
  c->add_option("--json", a->json, "write the metrics as JSON");
  c->add_flag("-q,--quiet", a->quiet, "no table on stdout");
  return {c, [a] { return run(*a); }};
}

}  // namespace rendeq::cli
