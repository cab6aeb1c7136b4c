// rendeq merge: sums partial renders (render --samples A:B) into the image of a single run.
#include <cstdio>
#include <memory>
#include "cli/commands.hpp"
#include "cli/values.hpp"
#include "rendeq/app/exr_header.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/integrators/render.hpp"
#include "rendeq/io/partial.hpp"

namespace rendeq::cli {

namespace {
struct MergeArgs {
  std::vector<std::string> parts;
  std::string out, png;
  bool variance = false;
  float exposure = 0.f;
};

int run(const MergeArgs& a) {
  check_outputs({a.out, a.png}, a.parts);
  check_image_name(a.out, "-o", ".exr");
  check_image_name(a.png, "--png", ".png");
  for (const std::string& o : {a.out, a.png}) remove_stale_temporaries_of(o);
  PartialInfo info;
  Film film = merge_partials(a.parts, info);
  const SamplerKind sampler = enum_from_name<SamplerKind>(info.sampler).value_or(SamplerKind::kSobol);
  Image mean = film.mean(info.end), var = error_variance(film, info.end, sampler);
  std::vector<ExrLayer> layers{{"", &mean}};
  if (a.variance) layers.push_back({"variance.", &var});
  ExrRecord rec;
  rec.spp = info.end, rec.seed = info.seed, rec.sampler = info.sampler, rec.scene = info.scene;
  rec.merged_parts = a.parts.size(), rec.version = true, rec.command_line = command_line();
  write_exr(a.out, layers, exr_attributes(rec));
  if (!a.png.empty()) write_png(a.png, mean, a.exposure);
  std::fprintf(stderr, "%s: merged %zu parts, %llu spp\n", a.out.c_str(), a.parts.size(),
               (unsigned long long)info.end);
  return 0;
}
}  // namespace

Command add_merge_command(CLI::App& app) {
  auto a = std::make_shared<MergeArgs>();
  auto* c = app.add_subcommand("merge", "merge partial renders (render --samples A:B) into one image");
  c->add_option("parts", a->parts, "partial EXRs; their sample ranges must tile [0, N) exactly once")->required();
  c->add_option("-o,--output", a->out, "output EXR")->required();
  c->add_flag("--variance", a->variance, "add variance-of-the-mean channels");
  c->add_option("--png", a->png, "also write a PNG preview");
  c->add_option("--exposure", a->exposure, "PNG exposure in stops")->check(finite_number());
  return {c, [a] { return run(*a); }};
}

}  // namespace rendeq::cli
