// The environment map of an environment light (docs/lights.md, "Environment maps"): its EXR read with
// the input checks, scaled and rotated.
#include "rendeq/io/exr_read.hpp"
#include "rendeq/scene/envmap.hpp"
#include "scene_builder.hpp"

namespace rendeq::detail {

Color Loader::parse_environment_map(const Node& l) {
  if (l.has("radiance")) l["radiance"].error("an environment light has a 'radiance' (constant) or a 'file' (a map), not both");
  Node f = l["file"];
  const std::string rel = f.string();
  if (rel.empty()) f.error("the environment map's file name is empty");
  const fs::path p = input_path(f, rel, "environment map");
  double scale = 1.0;
  if (l.has("scale")) scale = l["scale"].number_in(0.0, kMaxEmission, "scale");
  const glm::dmat3 R = l.has("rotate") ? parse_rotation(l["rotate"]) : glm::dmat3(1.0);
  Image img;
  try {
    img = read_exr_input(p.string());
  } catch (const ImageInputError& e) {
    f.error("environment map '" + p.string() + "' " + e.what());
  }
  scene.inputs.push_back(p.string());
  float peak = 0.f;
  for (const Color& c : img.px) peak = std::max(peak, max_component(c));
  if (double(peak) * scale > kMaxEmission)
    f.error("environment map '" + p.string() + "': its brightest texel " + number_text(peak) + " times scale " +
            number_text(scale) + " is above the limit of 1e30 for radiance");
  auto map = std::make_shared<const EnvironmentMap>(std::move(img), float(scale), glm::mat3(R), p.string());
  scene.environment_map = map;
  return map->mean();
}

}  // namespace rendeq::detail
