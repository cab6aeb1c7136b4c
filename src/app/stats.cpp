#include "rendeq/app/stats.hpp"
#include <cstdio>
#include <set>
#include "rendeq/film/film.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/scene/envmap.hpp"
#include "rendeq/scene/mipmap.hpp"

namespace rendeq {

void make_utf8(nlohmann::json& j) {
  if (j.is_string()) {
    j = utf8_or_escaped(j.get_ref<const std::string&>());
  } else if (j.is_array()) {
    for (auto& e : j) make_utf8(e);
  } else if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto& [k, v] : j.items()) {
      make_utf8(v);
      out[utf8_or_escaped(k)] = std::move(v);
    }
    j = std::move(out);
  }
}

namespace {

// The texels of the scene's image textures (each image once), level 0 and its mip levels
// (docs/textures.md, "Mip-mapping").
std::pair<std::uint64_t, std::uint64_t> texture_memory(const Scene& scene) {
  std::set<const TextureImage*> seen;
  std::uint64_t base = 0, mips = 0;
  for (const Material& m : scene.materials) {
    if (!m.textures) continue;
    for (const TextureBinding& b : m.textures->bindings)
      if (b.tex.image && seen.insert(b.tex.image.get()).second)
        base += texel_bytes(*b.tex.image), mips += mip_bytes(*b.tex.image);
  }
  return {base, mips};
}

}  // namespace

std::string dropped_samples_warning(const std::string& name, const RenderStats& s) {
  if (s.nan_samples == 0) return "";
  char pct[32];
  std::snprintf(pct, sizeof pct, "%.3g", s.paths ? 100.0 * double(s.nan_samples) / double(s.paths) : 100.0);
  return name + ": " + std::to_string(s.nan_samples) + " of " + std::to_string(s.paths) + " samples (" + pct +
         " %) were NaN, infinite or negative and were dropped (counted as 0): the image is darker than the scene "
         "(--debug-nan locates the first)";
}

nlohmann::json stats_json(const RenderStats& s, const RenderSettings& st, const Scene& scene) {
  nlohmann::json j;
  double secs = std::max(s.seconds, 1e-9);
  j["seconds"] = s.seconds;
  j["spp"] = s.spp;
  j["paths"] = s.paths;
  j["paths_per_second"] = double(s.paths) / secs;
  j["rays_per_second"] = double(s.rays()) / secs;
  j["rays"] = {{"primary", s.primary_rays}, {"extension", s.extension_rays}, {"shadow", s.shadow_rays},
               {"total", s.rays()}};
  j["nan_samples"] = s.nan_samples;
  j["clamped_samples"] = s.clamped_samples;
  if (s.path_vertex_bytes) j["path_vertex_bytes"] = s.path_vertex_bytes;  // bdpt (docs/bdpt.md)
  j["passes"] = s.passes;
  j["stop_reason"] = s.stop_reason;
  j["estimated_relative_rmse"] = s.estimated_rel_error;
  if (s.first_nan.found)
    j["first_nan"] = {{"x", s.first_nan.x}, {"y", s.first_nan.y}, {"sample", s.first_nan.sample},
                      {"vertex", s.first_nan.vertex}};
  nlohmann::json rules = nlohmann::json::array();
  for (const auto& r : s.plan.rules) rules.push_back({{"rule", r.name}, {"decision", r.decision}, {"reason", r.reason}});
  j["effect_plan"] = {{"kernel", s.plan.kernel_name()}, {"rules", rules}};
  j["seed"] = st.seed;
  j["sampler"] = sampler_name(st.sampler);
  // docs/path-tracer.md, "Adaptive sampling": spp is the mean per pixel, paths include the pilot.
  if (st.adaptive)
    j["adaptive"] = {{"pilot_spp", s.pilot_spp}, {"pilot_seconds", s.pilot_seconds},
                     {"min_pixel_spp", s.min_pixel_spp}, {"max_pixel_spp", s.max_pixel_spp}};
  j["integrator"] = enum_name(st.integrator);
  j["max_depth"] = depth_limit(st);  // the effective limit: --max-depth, --effects max-depth=D, direct
  j["estimator"] = enum_name(st.estimator);
  j["texture_filter"] = enum_name(texture_filter(st));  // auto resolved (docs/textures.md, "Mip-mapping")
  j["resolution"] = {scene.camera.width, scene.camera.height};
  j["scene"] = scene.path;
  j["version"] = RENDEQ_VERSION;
  // docs/rendering.md, "Stats JSON": what the scene cost to load and holds in memory.
  const SceneCost& c = scene.cost;
  const auto tex_bytes = texture_memory(scene);
  const std::uint64_t film = std::uint64_t(scene.camera.width) * std::uint64_t(scene.camera.height) * sizeof(PixelSums);
  j["scene_load"] = {{"triangles", c.triangles}, {"vertices", c.vertices}, {"instances", c.instances},
                {"instanced_triangles", c.instanced_triangles}, {"load_seconds", c.load_seconds},
                {"bvh_build_seconds", c.bvh_build_seconds},
                {"bvh_quality", scene.bvh.quality == BvhOptions::Quality::kLow      ? "low"
                                : scene.bvh.quality == BvhOptions::Quality::kMedium ? "medium"
                                                                                    : "high"},
                {"compact_bvh", scene.bvh.compact},
                {"memory", {{"geometry_bytes", c.geometry_bytes}, {"embree_bytes", c.embree_bytes},
                            {"embree_peak_bytes", c.embree_peak_bytes}, {"film_bytes", film},
                            {"texture_bytes", tex_bytes.first}, {"mipmap_bytes", tex_bytes.second}}}};
  if (scene.environment_map) {  // docs/lights.md, "Environment maps": the map and its distribution's build time
    const EnvironmentMap& m = *scene.environment_map;
    j["scene_load"]["environment_map"] = {{"file", m.file()}, {"width", m.width()}, {"height", m.height()},
                                          {"distribution_seconds", m.build_seconds()}};
  }
  j["warnings"] = scene.warnings;  // docs/robustness.md, "Warnings": [] when there is nothing to say
  make_utf8(j);  // the scene path and names from OBJ/MTL files are bytes
  return j;
}

}  // namespace rendeq
