#pragma once
// The settings of the classic local models (integrators/local.hpp, docs/local-models.md): a kernel of
// the one render loop (render.hpp, RenderSettings::local).

namespace rendeq {

// kMaterial: each BRDF's own model; kCookTorrance: the microfacet model of bsdf/ggx.hpp for every BRDF.
enum class LocalLighting { kMaterial, kPhong, kBlinnPhong, kCookTorrance };
enum class LocalShading { kFlat, kGouraud, kPhong };
enum class LocalAmbient { kScene, kEnvironment };  // l_a from "local": {"ambient"} or the environment

struct LocalSettings {
  LocalLighting lighting = LocalLighting::kMaterial;
  LocalShading shading = LocalShading::kPhong;
  // Latitude bands of the sphere meshes (2x as many longitude segments). 0: kDefaultTessellation for
  // flat and Gouraud shading, the exact sphere for Phong shading; N > 0 tessellates for every shading.
  int tessellation = 0;
  LocalAmbient ambient = LocalAmbient::kScene;
  // c_s = ks * (the lobe's normalization) so the specular term is the BRDF's lobe (default), or the
  // lecture's unnormalized c_s = ks.
  bool normalized_specular = true;
  static constexpr int kDefaultTessellation = 32;
};

}  // namespace rendeq
