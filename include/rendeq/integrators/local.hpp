#pragma once
// The classic local lighting models (docs/local-models.md): Phong [Phong 1975, "Illumination for
// Computer Generated Pictures", CACM 18(6)] and Blinn-Phong [Blinn 1977, "Models of Light Reflection
// for Computer Synthesized Pictures", SIGGRAPH '77] lighting, with flat, Gouraud [Gouraud 1971,
// "Continuous Shading of Curved Surfaces", IEEE Trans. Computers C-20(6)] or Phong shading, and
// Cook-Torrance [Cook & Torrance 1982, "A Reflectance Model for Computer Graphics", ACM TOG 1(1)]
// with the terms of the BRDF that evaluates its lobe (CookTorranceBsdf, bsdf/list.hpp).
// Visibility from Embree primary rays with the path tracer's camera and pixel samples; no shadows,
// no interreflection. Every light of a scene maps to a point or directional light, every BRDF to
// (c_d, c_s, sigma) through its LocalCoefficients.
#include <memory>
#include <string>
#include <vector>
#include "rendeq/bsdf/list.hpp"
#include "rendeq/integrators/local_settings.hpp"
#include "rendeq/integrators/render.hpp"

namespace rendeq {

struct SurfaceHit;

// A light of the local model: a point light (isotropic part plus Lambertian facet lobes) or a
// directional light.
struct LocalLight {
  enum class Type { kPoint, kDirectional } type = Type::kPoint;
  Vec3 p{0.f};           // point: position (an emitter's area-weighted centroid)
  Vec3 l{0.f};           // directional: unit direction towards the light, -Light::n
  Color value{0.f};      // point: isotropic intensity I (W/sr); directional: irradiance E
  struct Lobe {          // one planar emitter facet: I += radiance * area * max(n.w, 0)
    Vec3 n;
    Color weight;        // L * A
    bool two_sided;      // then I += weight * |n.w|
  };
  std::vector<Lobe> lobes;
  int source = -1;        // index into Scene::lights of (the first) scene light it stands for
  bool const_half = false;  // orthographic camera + directional light: h computed once [Blinn 1977]
  Vec3 h{0.f};
  // Radiant intensity towards unit direction w (pointing away from the light).
  Color intensity(const Vec3& w) const;
};

// The local coefficients of one material after the mapping (docs/local-models.md, "Mapping the
// physical scene to the local model").
struct LocalMaterial {
  Color cd{0.f};  // c_d = kd / pi
  Color cs{0.f};  // c_s = ks * N(sigma) (normalized) or ks (classic)
  Color ca{0.f};  // c_a = kd
  float shininess = 1.f;
  bool blinn = false;  // the lighting model used for it
  // Cook-Torrance instead: the specular term is the BRDF `ct` (alpha, F0) itself (cs is then F0),
  // in the tangent frame when anisotropic.
  bool cook_torrance = false;
  bool ct_anisotropic = false;
  CookTorranceBsdf ct;
};

class LocalModel {
 public:
  LocalModel(const Scene& scene, const LocalSettings& settings);
  ~LocalModel();
  LocalModel(const LocalModel&) = delete;
  LocalModel& operator=(const LocalModel&) = delete;

  const LocalSettings& settings() const { return set_; }
  const std::vector<LocalLight>& lights() const { return lights_; }
  // The scene the rays are traced against: the input scene, or a copy with its spheres tessellated
  // (their meshes appended after the scene's own, in sphere order).
  const Scene& geometry() const { return *geo_; }
  int tessellation() const { return bands_; }  // 0: exact spheres
  Color ambient_light() const { return l_a_; }  // l_a
  const LocalMaterial& material(std::uint32_t id) const { return mats_[id]; }

  // Unit direction from p towards the eye (orthographic: -forward).
  Vec3 view_dir(const Vec3& p) const;
  // The lighting model at p: unit shading normal n, unit view direction v, the geometric normal ng
  // on the viewer's side (light from below it is refused, as in the path tracer); t the surface
  // tangent (dp/du, as the path tracer's), the x axis of an anisotropic Cook-Torrance lobe.
  Color lighting(const Vec3& p, const Vec3& n, const Vec3& v, const Vec3& ng, const LocalMaterial& m,
                 const Vec3& t = Vec3(0.f)) const;
  // The colour seen along a camera ray: emission or background plus the shaded surface; with
  // `footprint`, Phong shading reads image textures trilinearly over the ray's pixel footprint
  // (docs/textures.md, "Mip-mapping"), else bilinearly.
  Color shade(const Ray& ray, bool footprint = false) const;
  // Shading of the point with barycentrics (b0, b1, b2) of triangle `tri` of geometry() mesh `mesh`,
  // seen along -wo (the ray direction) with the current shading mode (reflected light only).
  Color shade_triangle(std::uint32_t mesh, std::uint32_t tri, const Vec3& bary, const Vec3& wo) const;

 private:
  Color shade_hit(const SurfaceHit& hit, const Vec3& wo, const Ray* camera_ray = nullptr) const;
  const Scene& scene_;
  LocalSettings set_;
  std::unique_ptr<Scene> own_geo_;
  const Scene* geo_ = nullptr;
  int bands_ = 0;
  Color l_a_{0.f};
  std::vector<LocalLight> lights_;
  std::vector<LocalMaterial> mats_;
  // Per geometry mesh, per triangle: flat colour [2 sides] or Gouraud corner colours [2 sides][3].
  std::vector<std::vector<Color>> cache_;
};

// Renders the scene with the local model: render() with IntegratorKind::kLocal and `ls` (the same
// loop, film, samples and box filter as the path tracer).
RenderResult render_local(const Scene& scene, RenderSettings st, const LocalSettings& ls);
// The kernel of the render loop that shades camera rays with KernelParams::local.
PathKernel local_kernel();
// What the local models cannot render as the scene says, as warnings "SCENE: ..." (docs/robustness.md,
// "Warnings"): transmission, GGX's multiscattering, alpha masks on spheres (src/integrators/local_warnings.cpp).
std::vector<std::string> local_warnings(const Scene& scene);

}  // namespace rendeq
