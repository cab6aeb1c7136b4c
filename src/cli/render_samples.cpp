// The samples of a render (src/cli/render_args.hpp): sample ranges, keys, checkpoints, resume and
// partial files.
#include <cstdio>
#include "cli/commands.hpp"
#include "cli/render_args.hpp"
#include "cli/render_id.hpp"
#include "cli/values.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/app/stats.hpp"

namespace rendeq::cli {

namespace {

// The key of the samples (render_id.hpp): every input file and every setting that changes the image.
std::string sample_key(const Scene& scene, const RenderArgs& a, const RenderSettings& st) {
  return render_key(scene, std::to_string(scene.camera.width) + "x" + std::to_string(scene.camera.height) + "|" +
                               enum_name(st.integrator) + "|" + enum_name(st.estimator) + "|" +
                               std::to_string(st.max_depth) + "|" + a.effects + "|" + a.kernel + "|" +
                               sampler_name(st.sampler) + "|" + local_description(st) + "|" +
                               enum_name(texture_filter(st)) + "|" + RENDEQ_VERSION);
}

}  // namespace

std::uint64_t parse_sample_range(const RenderArgs& a, RenderSettings& st) {
  if (a.samples.empty()) return 0;
  const auto colon = a.samples.find(':');
  std::uint64_t b = 0, e = 0;
  try {
    if (colon == std::string::npos) throw CLI::ValidationError("--samples", "");
    b = parse_u64("--samples", a.samples.substr(0, colon));
    e = parse_u64("--samples", a.samples.substr(colon + 1));
  } catch (const CLI::ValidationError&) {
    e = 0;
  }
  if (e <= b || e > (1ull << 24))
    throw CLI::ValidationError("--samples", "expected A:B with 0 <= A < B <= 2^24, got '" + a.samples + "'");
  if (a.time > 0 || a.target_error > 0)
    throw CLI::ValidationError("--samples", "a partial render takes a fixed sample range (no --time, --target-error)");
  st.sample_begin = int(b);
  st.spp = int(e - b);
  return e;
}

void load_resume(const RenderArgs& a, const PartialInfo& want, std::uint64_t range_end, RenderSettings& st,
                 Film& film) {
  PartialInfo ck;
  film = read_partial(a.resume, ck);
  const std::string& f = a.resume;
  if (ck.seed != want.seed)
    throw IoError(f + ": a checkpoint of seed " + std::to_string(ck.seed) + ", this render has seed " + std::to_string(want.seed));
  if (ck.sampler != want.sampler)
    throw IoError(f + ": a checkpoint of the " + ck.sampler + " sampler, this render uses " + want.sampler);
  if (ck.key != want.key)
    throw IoError(f + ": a checkpoint of another render (the scene's files or an option that changes the image differ)");
  if (ck.build != want.build)
    throw IoError(f + ": written by another build of rendeq (" + (ck.build.empty() ? "none recorded" : ck.build) +
                  ", this one is " + want.build + "): its samples could differ");
  if (ck.begin != want.begin)
    throw IoError(f + ": holds samples from " + std::to_string(ck.begin) + ", this render starts at sample " +
                  std::to_string(want.begin));
  const std::uint64_t target = range_end > 0 ? range_end : std::uint64_t(st.spp);
  if (st.spp > 0 && ck.end > target)
    throw IoError(f + ": holds " + std::to_string(ck.end - ck.begin) + " samples per pixel, more than the " +
                  std::to_string(target - want.begin) + " asked for");
  if (ck.width != want.width || ck.height != want.height)
    throw IoError(f + ": holds a " + std::to_string(ck.width) + "x" + std::to_string(ck.height) + " image, this render is " +
                  std::to_string(want.width) + "x" + std::to_string(want.height));
  st.resume = &film;
  st.resume_spp = int(ck.end - ck.begin);
}

PartialInfo sample_info(const RenderArgs& a, const Scene& scene, const RenderSettings& st, std::uint64_t range_end) {
  if (range_end == 0 && a.checkpoint.empty() && a.resume.empty()) return {};
  return {std::uint64_t(st.sample_begin), 0, sample_key(scene, a, st), st.seed, sampler_name(st.sampler), a.scene,
          build_id(), scene.camera.width, scene.camera.height};
}

bool write_checkpoint(const RenderArgs& a, const PartialInfo& info, const Film& film, int spp, CheckpointLog& log,
                      std::vector<std::string>& warnings) {
  PartialInfo ck = info;
  ck.end = ck.begin + std::uint64_t(spp);
  try {
    write_partial(a.checkpoint, film, ck, {{"rendeq:checkpoint", "1"}, {"rendeq:command_line", command_line()}});
  } catch (const WriteError& e) {
    // A checkpoint is insurance, not the result: the render goes on (docs/accuracy.md, "Checkpoints and resume").
    if (log.failed++ == 0) {
      warnings.push_back(std::string(e.what()) + "; the checkpoint at " + std::to_string(spp) +
                         " spp is skipped, the render goes on (later failures are counted at the end)");
      print_warnings({warnings.back()});
    }
    log.last_failed = true;
    return false;
  }
  log.written_spp = spp;
  log.last_failed = false;
  return true;
}

void checkpoint_summary(const RenderArgs& a, const CheckpointLog& log, std::vector<std::string>& warnings) {
  if (log.failed < 2) return;  // the first failure's warning said it all
  warnings.push_back(a.checkpoint + ": " + std::to_string(log.failed) + " checkpoint write(s) failed; " +
                     (log.written_spp > 0 ? "it holds the last one written, at " + std::to_string(log.written_spp) +
                                                " spp" + (log.last_failed ? " (not the final one)" : "")
                                          : std::string("none was written")));
  print_warnings({warnings.back()});
}

void write_partial_render(const RenderArgs& a, const RenderSettings& st, const Scene& scene, const RenderResult& res,
                          PartialInfo info, bool interrupted) {
  info.end = info.begin + std::uint64_t(res.stats.spp);
  write_partial(a.out, res.film, info, {{"rendeq:command_line", command_line()}});
  auto js = stats_json(res.stats, st, scene);
  if (!a.stats.empty()) write_text(a.stats, js.dump(2) + "\n");
  if (!a.quiet || interrupted)
    std::fprintf(stderr, "%s: partial render of samples [%d, %llu) in %.3f s\n", a.out.c_str(), st.sample_begin,
                 (unsigned long long)info.end, res.stats.seconds);
}

}  // namespace rendeq::cli
