// Alpha masks in the scene file and in MTL files (docs/scene-format.md, "Alpha masks"; docs/textures.md,
// "Alpha masks"): a material's "alpha", the mask images read once per file, and a shape's checks.
#include "rendeq/scene/alpha.hpp"
#include "rendeq/io/exr_read.hpp"
#include "scene_builder.hpp"

namespace rendeq::detail {

std::shared_ptr<const TextureImage> Loader::alpha_image(const fs::path& p, const std::function<void(const std::string&)>& err) {
  if (auto it = alpha_images.find(p.string()); it != alpha_images.end()) return it->second;
  try {
    auto im = read_alpha_image(p.string());
    scene.inputs.push_back(p.string());
    return alpha_images[p.string()] = im;
  } catch (const ImageInputError& e) {
    err("image '" + p.string() + "' " + e.what());
  }
  return nullptr;  // not reached: err throws
}

// "alpha": a number in [0, 1], {"checker": {"a": .., "b": ..}, "scale": ..} or {"texture": FILE,
// "scale": .., "wrap": ..} (the image's alpha channel, else its grey level, read linear).
std::shared_ptr<const AlphaMask> Loader::parse_alpha(const Node& v) {
  auto a = std::make_shared<AlphaMask>();
  if (v.j.is_number()) {
    a->value = float(v.number_in(0.0, 1.0, "alpha"));
    return a;
  }
  if (!v.j.is_object()) v.error("'alpha' is a number in [0, 1] or a texture ({\"texture\": ...} or {\"checker\": ...})");
  if (v.has("checker")) {
    a->tex = parse_texture(v);
  } else {
    v.expect_object({"texture", "scale", "wrap"});
    Texture t;
    const std::string rel = v.require("texture").string();
    const fs::path p = input_path(v["texture"], rel, "image");
    if (v.has("wrap")) {
      const std::string w = v["wrap"].string();
      if (w != "repeat" && w != "clamp") v["wrap"].error(unknown_type("wrap mode", w, {"repeat", "clamp"}));
      t.wrap = w == "clamp" ? TextureWrap::kClamp : TextureWrap::kRepeat;
    }
    if (v.has("scale")) {
      Node s = v["scale"];
      s.array(2);
      t.scale = Vec2(float(s.at(0).number()), float(s.at(1).number()));
    }
    Node tn = v["texture"];
    t.image = alpha_image(p, [&](const std::string& what) { tn.error(what); });
    t.source = p.string();
    a->tex = t;
  }
  return a;
}

void Loader::check_shape_alpha(const Node& s, std::size_t first_mesh, std::size_t first_sphere) {
  // An emitter with a mask: light sampling would pick points the mask cuts away, which no ray could
  // reach, so NEE and BSDF sampling would disagree (docs/textures.md, "Alpha masks").
  auto refuse = [&](const Material& m) {
    s.error("material '" + shown(m.name) + "' has an alpha mask and this shape emits light: rendeq does not cut " +
            "emitters (light sampling would choose points the mask removes); give the emitter an opaque material");
  };
  for (std::size_t i = first_mesh; i < scene.meshes.size(); ++i) {
    const Mesh& m = scene.meshes[i];
    for (std::size_t t = 0; t < m.material.size(); ++t)
      if (m.light[t] >= 0 && scene.materials[m.material[t]].alpha) refuse(scene.materials[m.material[t]]);
  }
  for (std::size_t i = first_sphere; i < scene.spheres.size(); ++i)
    if (scene.spheres[i].light >= 0 && scene.materials[scene.spheres[i].material].alpha)
      refuse(scene.materials[scene.spheres[i].material]);
}

}  // namespace rendeq::detail
