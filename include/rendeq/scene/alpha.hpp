#pragma once
// Alpha masks (docs/textures.md, "Alpha masks"): a material's "alpha" (JSON) or its MTL map_d cuts
// its surface away where the mask is below 1, for every ray that meets it: camera rays, bounces,
// shadow rays and bidirectional light paths all go through the same Embree filter functions, so every
// estimator sees the same surface. Only geometries whose materials have a mask get the filters.
#include <embree3/rtcore.h>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include "rendeq/scene/texture.hpp"

namespace rendeq {

class Scene;
struct Sphere;

struct AlphaMask {
  std::optional<Texture> tex;  // the mask; an image's alpha channel, or the mean of its channels
  float value = 1.f;           // without a texture: the constant alpha in [0, 1]
  // The alpha at texture coordinates st, in [0, 1].
  float at(Vec2 st) const;
  bool needs_uv() const { return tex.has_value(); }
};

// The stochastic alpha test of pbrt-v4 [sec. 7.1.1, GeometricPrimitive::Intersect]: alpha >= 1 keeps
// the hit, alpha <= 0 drops it, otherwise it is kept iff u < alpha, u in [0, 1) a hash of the ray
// (origin and direction bits) and of the surface met (geometry, primitive, sphere root), so the same
// ray always decides alike (Embree may report a primitive twice) and images do not depend on threads;
// on average a fraction alpha of the rays stop there, an unbiased partial coverage.
bool alpha_keeps(float alpha, const float o[3], const float d[3], std::uint32_t geom, std::uint32_t prim);

// Whether mesh `m` needs the filters: a triangle's material or an instance's override has a mask.
bool mesh_needs_alpha(const Scene& s, std::uint32_t m);
// Installs the intersection and occlusion filters on triangle geometry g (not yet committed) of a mesh
// of scene s (its user data: the scene).
void set_alpha_filters(RTCGeometry g, const Scene* s);

// The alpha test of a ray o + t d on sphere `sp` (its mask sp.alpha) at root `root` (0 near, 1 far).
bool sphere_alpha_keeps(const Sphere& sp, const DVec3& o, const DVec3& d, double t, std::uint32_t prim, int root);

// Reads an alpha mask image: its alpha channel if it has one (grey + alpha, RGBA), else its grey
// level, the mean of its channels, read linear (code / max code; HDR and EXR as they are); copied to
// R, G, B. Throws ImageInputError as read_texture_image.
std::shared_ptr<const TextureImage> read_alpha_image(const std::string& path);

}  // namespace rendeq
