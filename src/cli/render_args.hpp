#pragma once
// The options of `rendeq render` and what src/cli/render_samples.cpp does with them: the sample range
// of a partial render, the key of the samples, checkpoints, resume and partial files
// (docs/distributed.md, "Rendering on many machines"; docs/accuracy.md, "Checkpoints and resume").
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>
#include "rendeq/app/exr_header.hpp"  // local_description, specular_name
#include "rendeq/integrators/render.hpp"
#include "rendeq/io/partial.hpp"

namespace rendeq::cli {

// The options of `rendeq render` as given (add_render_command in cmd_render.cpp).
struct RenderArgs {
  std::string scene, out = "out.exr", png, stats;
  int spp = 16, threads = 0, max_depth = -1;
  std::uint64_t seed = 0;
  std::string resolution, integrator = "path", estimator = "mis", sampler = "sobol";
  float exposure = 0.f;
  bool quiet = false;
  bool variance = false;
  bool spp_given = false;
  bool adaptive = false;  // docs/path-tracer.md, "Adaptive sampling"
  double time = 0, target_error = 0;
  std::string samples;  // "A:B": a partial render of sample indices [A, B)
  std::string effects, kernel = "planned";
  bool explain = false, debug_nan = false;
  std::vector<std::string> allow_paths;  // --allow-path (docs/scene-format.md, "Files a scene reads")
  std::string checkpoint, resume;  // docs/accuracy.md, "Checkpoints and resume"
  std::string texture_filter = "auto";  // docs/textures.md, "Mip-mapping"
  double checkpoint_every = 300;
  // --integrator local (docs/local-models.md)
  std::string lighting = "material", shading = "phong", ambient = "scene";
  int tessellation = 0;
  bool classic_specular = false;
  std::vector<CLI::Option*> local_opts;
};

// --samples A:B: st.sample_begin and st.spp; returns B (0 without --samples).
std::uint64_t parse_sample_range(const RenderArgs& a, RenderSettings& st);
// What identifies these samples, for partials and checkpoints (hashing every input file: only then).
PartialInfo sample_info(const RenderArgs& a, const Scene& scene, const RenderSettings& st, std::uint64_t range_end);
// --resume: reads the checkpoint and refuses one of another render; st.resume points into `film`.
void load_resume(const RenderArgs& a, const PartialInfo& want, std::uint64_t range_end, RenderSettings& st,
                 Film& film);
// What became of the checkpoints of a render.
struct CheckpointLog {
  int failed = 0;            // writes that failed
  int written_spp = 0;       // the samples of the last one written (0: none)
  bool last_failed = false;  // the latest write failed
};
// Writes the checkpoint of `spp` samples. A write that fails (WriteError: full disk, vanished
// directory) is not an error of the render: the first is a warning (stderr and `warnings`), the
// others are counted; returns false.
bool write_checkpoint(const RenderArgs& a, const PartialInfo& info, const Film& film, int spp, CheckpointLog& log,
                      std::vector<std::string>& warnings);
// After the render: a warning with the count if more writes failed than the first warning said.
void checkpoint_summary(const RenderArgs& a, const CheckpointLog& log, std::vector<std::string>& warnings);
// --samples A:B: the partial file of the range really rendered, [A, A + spp), which is less than
// asked if interrupted, and its stats.
void write_partial_render(const RenderArgs& a, const RenderSettings& st, const Scene& scene, const RenderResult& res,
                          PartialInfo info, bool interrupted);

}  // namespace rendeq::cli
