#pragma once
// What kind of render: the integrator and the estimator (used by render.hpp and effects.hpp), and
// one name table per enum of the render settings (sampler, integrator, estimator, the local models'
// lighting, shading and ambient; the texture filter). The CLI parses its options with these tables and the stats JSON,
// EXR headers and sample keys print with them, so a name is spelled in one place.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>
#include "rendeq/integrators/local_settings.hpp"
#include "rendeq/math/rng.hpp"

namespace rendeq {

// kLocal: the classic local models (local.hpp); kBdpt: bidirectional path tracing, kLightTrace:
// its light-tracing strategy alone, kAuto: bdpt or path as the scene needs (bdpt.hpp).
enum class IntegratorKind { kPath, kDirect, kLocal, kBdpt, kLightTrace, kAuto };

// How the path tracer finds light (docs/path-tracer.md, "Estimators"):
//  kMis:  next-event estimation and BSDF sampling, combined by the power heuristic (default);
//  kNee:  next-event estimation only; emission found by BSDF-sampled rays counts only when seen
//         directly or through a chain of delta (mirror) bounces;
//  kBsdf: BSDF sampling only; emission counts when a ray hits it; delta lights are never reached.
enum class Estimator { kMis, kNee, kBsdf };

// Texture lookups at camera-ray hits (docs/textures.md, "Mip-mapping"): kBilinear at every hit;
// kTrilinear over the mip pyramid with the ray-differential footprint at the camera hit (later path
// vertices stay bilinear); kAuto: trilinear for the local models (the classic rasterizer's filtering),
// bilinear for the path tracer (its pixel average filters the footprint without bias).
enum class TextureFilter { kAuto, kBilinear, kTrilinear };

template <class E> struct EnumName {
  E value;
  const char* name;
};
// NameTable<E>::kNames lists every value of E with its name, in the order the CLI shows them.
template <class E> struct NameTable;
template <> struct NameTable<SamplerKind> {
  static constexpr std::array<EnumName<SamplerKind>, 2> kNames{
      {{SamplerKind::kSobol, "sobol"}, {SamplerKind::kIndependent, "independent"}}};
};
template <> struct NameTable<IntegratorKind> {
  static constexpr std::array<EnumName<IntegratorKind>, 6> kNames{{{IntegratorKind::kPath, "path"},
                                                                    {IntegratorKind::kDirect, "direct"},
                                                                    {IntegratorKind::kLocal, "local"},
                                                                    {IntegratorKind::kBdpt, "bdpt"},
                                                                    {IntegratorKind::kLightTrace, "lighttrace"},
                                                                    {IntegratorKind::kAuto, "auto"}}};
};
template <> struct NameTable<Estimator> {
  static constexpr std::array<EnumName<Estimator>, 3> kNames{
      {{Estimator::kMis, "mis"}, {Estimator::kNee, "nee"}, {Estimator::kBsdf, "bsdf"}}};
};
template <> struct NameTable<LocalLighting> {
  static constexpr std::array<EnumName<LocalLighting>, 4> kNames{{{LocalLighting::kMaterial, "material"},
                                                                   {LocalLighting::kPhong, "phong"},
                                                                   {LocalLighting::kBlinnPhong, "blinn-phong"},
                                                                   {LocalLighting::kCookTorrance, "cook-torrance"}}};
};
template <> struct NameTable<LocalShading> {
  static constexpr std::array<EnumName<LocalShading>, 3> kNames{
      {{LocalShading::kFlat, "flat"}, {LocalShading::kGouraud, "gouraud"}, {LocalShading::kPhong, "phong"}}};
};
template <> struct NameTable<LocalAmbient> {
  static constexpr std::array<EnumName<LocalAmbient>, 2> kNames{
      {{LocalAmbient::kScene, "scene"}, {LocalAmbient::kEnvironment, "environment"}}};
};

template <> struct NameTable<TextureFilter> {
  static constexpr std::array<EnumName<TextureFilter>, 3> kNames{
      {{TextureFilter::kAuto, "auto"}, {TextureFilter::kBilinear, "bilinear"}, {TextureFilter::kTrilinear, "trilinear"}}};
};

// The name of a value ("?" for a value outside the table).
template <class E> const char* enum_name(E e) {
  for (const auto& n : NameTable<E>::kNames)
    if (n.value == e) return n.name;
  return "?";
}
// The value of a name, or nothing.
template <class E> std::optional<E> enum_from_name(std::string_view name) {
  for (const auto& n : NameTable<E>::kNames)
    if (name == n.name) return n.value;
  return std::nullopt;
}
// Every name, in the table's order (e.g. for CLI::IsMember).
template <class E> std::vector<std::string> enum_names() {
  std::vector<std::string> v;
  for (const auto& n : NameTable<E>::kNames) v.emplace_back(n.name);
  return v;
}

inline const char* sampler_name(SamplerKind k) { return enum_name(k); }

}  // namespace rendeq
