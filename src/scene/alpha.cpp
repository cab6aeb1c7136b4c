// Alpha masks: the stochastic test, Embree's filter functions and the mask images
// (include/rendeq/scene/alpha.hpp; docs/textures.md, "Alpha masks").
#include "rendeq/scene/alpha.hpp"
#include <stb_image.h>
#include <algorithm>
#include <cstring>
#include <limits>
#include "rendeq/io/exr_read.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/input/input.hpp"
#include "rendeq/scene/scene.hpp"
#include "rendeq/scene/texcoord.hpp"

namespace rendeq {

float AlphaMask::at(Vec2 st) const {
  if (!tex) return value;
  const Color c = tex->eval(st);
  return std::clamp((c.x + c.y + c.z) * (1.f / 3.f), 0.f, 1.f);
}

bool alpha_keeps(float alpha, const float o[3], const float d[3], std::uint32_t geom, std::uint32_t prim) {
  if (alpha >= 1.f) return true;
  if (!(alpha > 0.f)) return false;
  // u from the bits of the ray and the surface's ids, chained through MurmurHash3's finaliser
  // [Appleby 2008, fmix64; pbrt-v4, sec. B.2.7, HashFloat of (ray.o, ray.d)].
  std::uint64_t h = 0x9E3779B97F4A7C15ULL;
  for (int k = 0; k < 3; ++k) {
    std::uint32_t a, b;
    std::memcpy(&a, &o[k], 4);
    std::memcpy(&b, &d[k], 4);
    h = mix64(h ^ ((std::uint64_t(a) << 32) | b));
  }
  h = mix64(h ^ ((std::uint64_t(geom) << 32) | prim));
  const float u = float(h >> 40) * 0x1p-24f;
  return u < alpha;
}

bool mesh_needs_alpha(const Scene& s, std::uint32_t m) {
  if (std::none_of(s.materials.begin(), s.materials.end(), [](const Material& x) { return x.alpha != nullptr; }))
    return false;
  for (std::uint32_t id : s.meshes[m].material)
    if (s.materials[id].alpha) return true;
  for (const Instance& in : s.instances)
    if (in.mesh == m && in.material && s.materials[*in.material].alpha) return true;
  return false;
}

namespace {

// Rejects the candidate hits the mask cuts away (valid = 0); the same function for intersection and
// occlusion rays, so shadow rays see the surface that camera rays and bounces see.
void alpha_filter(const RTCFilterFunctionNArguments* args) {
  const Scene& s = *static_cast<const Scene*>(args->geometryUserPtr);
  const unsigned N = args->N;
  // An instanced mesh's hit: the instance's top-level geometry id (its material may override).
  const unsigned inst = args->context->instID[0];
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned geom = RTCHitN_geomID(args->hit, N, i), prim = RTCHitN_primID(args->hit, N, i);
    const Instance* in = inst != RTC_INVALID_GEOMETRY_ID ? &s.instances[s.geoms()[inst].index] : nullptr;
    const Mesh& m = s.meshes[in ? in->mesh : s.geoms()[geom].index];
    const AlphaMask* a = s.materials[in && in->material ? *in->material : m.material[prim]].alpha.get();
    if (!a) continue;
    Vec2 st(0.f);
    if (a->needs_uv() && !m.uv.empty()) {  // as hit_st: Embree's barycentrics (b1, b2) of the triangle's uv
      const std::uint32_t* ix = &m.idx[3 * std::size_t(prim)];
      const float b1 = RTCHitN_u(args->hit, N, i), b2 = RTCHitN_v(args->hit, N, i);
      st = (1.f - b1 - b2) * m.uv[ix[0]] + b1 * m.uv[ix[1]] + b2 * m.uv[ix[2]];
    }
    const float o[3] = {RTCRayN_org_x(args->ray, N, i), RTCRayN_org_y(args->ray, N, i), RTCRayN_org_z(args->ray, N, i)};
    const float d[3] = {RTCRayN_dir_x(args->ray, N, i), RTCRayN_dir_y(args->ray, N, i), RTCRayN_dir_z(args->ray, N, i)};
    if (!alpha_keeps(a->at(st), o, d, in ? inst : geom, prim)) args->valid[i] = 0;
  }
}

}  // namespace

void set_alpha_filters(RTCGeometry g, const Scene* s) {
  rtcSetGeometryUserData(g, const_cast<Scene*>(s));
  rtcSetGeometryIntersectFilterFunction(g, alpha_filter);
  rtcSetGeometryOccludedFilterFunction(g, alpha_filter);
}

bool sphere_alpha_keeps(const Sphere& sp, const DVec3& o, const DVec3& d, double t, std::uint32_t prim, int root) {
  const DVec3 n = glm::normalize(o + t * d - sp.center);
  const float a = sp.alpha->at(sphere_st(sp.to_local * Vec3(n)));  // as hit_st
  const float of[3] = {float(o.x), float(o.y), float(o.z)}, df[3] = {float(d.x), float(d.y), float(d.z)};
  return alpha_keeps(a, of, df, 0xFFFFFFF0u + std::uint32_t(root), prim);
}

std::shared_ptr<const TextureImage> read_alpha_image(const std::string& path) {
  // Every check of a texture image first (size, truncation, texel values), then its alpha channel.
  std::shared_ptr<const TextureImage> im = read_texture_image(path, false);
  const std::string bytes = read_input_file(path, kMaxImageBytes, "an image");
  const auto* buf = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int len = int(std::min<std::size_t>(bytes.size(), std::size_t(std::numeric_limits<int>::max())));
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_memory(buf, len, &w, &h, &comp) || stbi_is_hdr_from_memory(buf, len) || (comp != 2 && comp != 4))
    return im;  // EXR, HDR or no alpha channel: the grey level
  stbi_uc* rgba = stbi_load_from_memory(buf, len, &w, &h, &comp, 4);
  if (!rgba) throw ImageInputError("cannot be decoded, truncated or corrupt (stb_image: " +
                                   std::string(stbi_failure_reason() ? stbi_failure_reason() : "unknown reason") + ")");
  TextureImage a;
  a.width = w, a.height = h;
  for (int c = 0; c < 256; ++c) a.lut[std::size_t(c)] = float(c) / 255.f;
  const std::size_t n = std::size_t(w) * std::size_t(h);
  a.codes.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) a.codes[3 * i] = a.codes[3 * i + 1] = a.codes[3 * i + 2] = rgba[4 * i + 3];
  stbi_image_free(rgba);
  return std::make_shared<const TextureImage>(std::move(a));
}

}  // namespace rendeq
