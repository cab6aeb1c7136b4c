#pragma once
// Helpers of the hard-case suite (defined in test_hard_support.cpp; the statistics in support.hpp).
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include "rendeq/integrators/render.hpp"
#include "rendeq/scene/loader.hpp"
#include "support.hpp"

namespace rendeq::testing {
std::unique_ptr<Scene> scene_from_json(const nlohmann::json& j, int w, int h, const std::string& name);
void check_sane(const RenderResult& r, double max_seconds);
void keep_scene(nlohmann::json j, const std::string& name, int w, int h);
std::string read_text(const std::string& path);
using test::source_path;
nlohmann::json scale_scene(nlohmann::json j, double s);
// The largest |z| of two renders compared block by block (test::block_z) and the mean z^2 per block.
inline double max_block_z(const RenderResult& a, const RenderResult& b, int block, double* chi2_per_dof) {
  const test::BlockZ w = test::block_z(a, b, block);
  if (chi2_per_dof) *chi2_per_dof = w.chi2_per_dof;
  return w.z;
}
}  // namespace rendeq::testing
