#pragma once
// The rendeq: attributes of an EXR's header (docs/rendering.md, "EXR output"), built in one place
// for `rendeq render`, rendeq.write_exr, `rendeq merge`, `rendeq ladder` and `rendeq converge`.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include "rendeq/integrators/render.hpp"

namespace rendeq {

// What an EXR records of its render; a field left unset (or empty) is not written: each command
// records what it knows.
struct ExrRecord {
  std::optional<std::uint64_t> spp, seed, resumed_spp, merged_parts;
  std::optional<int> max_depth;
  std::optional<double> estimated_relative_rmse, render_seconds;
  std::string stop_reason, sampler, scene, integrator, local, adaptive, command_line;
  bool version = false;  // rendeq:version, this build's
};

std::map<std::string, std::string> exr_attributes(const ExrRecord& r);

// The record of a whole render, as `rendeq render` and rendeq.write_exr (of a RenderResult) write it.
ExrRecord render_record(const RenderStats& stats, const RenderSettings& st, const std::string& scene,
                        const std::string& command_line);

// "normalized" or "classic": the local model's specular coefficient (docs/local-models.md).
const char* specular_name(const LocalSettings& ls);
// The local model's settings as the EXR header and the sample key record them ("" for the others).
std::string local_description(const RenderSettings& st);

}  // namespace rendeq
