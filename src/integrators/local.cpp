// The local models: lights and materials mapped to the classic coefficients, the Phong and
// Blinn-Phong lighting models, flat / Gouraud / Phong shading, and the tile loop (the same film
// samples and box filter as render(), so the two integrators can be compared pixel for pixel).
#include "rendeq/integrators/local.hpp"
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include "rendeq/math/frame.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/scene/footprint.hpp"
#include "rendeq/scene/intersect.hpp"
#include "rendeq/scene/lights.hpp"
#include "rendeq/scene/tessellate.hpp"
#include "rendeq/scene/texcoord.hpp"

namespace rendeq {

Color LocalLight::intensity(const Vec3& w) const {
  Color I = value;
  // A planar Lambertian emitter of radiance L and area A has intensity L A cos(theta) [Lambert's
  // cosine law; Foley et al. 1990, sec. 16.1.2; pbrt-v4, sec. 4.1.1 (intensity of an area)].
  for (const Lobe& lb : lobes) {
    float c = glm::dot(lb.n, w);
    c = lb.two_sided ? std::fabs(c) : std::fmax(c, 0.f);
    I += lb.weight * c;
  }
  return I;
}

namespace {

std::vector<LocalLight> make_local_lights(const Scene& scene) {
  std::vector<std::pair<int, LocalLight>> out;
  for (int i = 0; i < int(scene.lights.size()); ++i) {
    const Light& l = scene.lights[i];
    LocalLight ll;
    ll.source = i;
    if (l.type == Light::Type::kPoint) {
      ll.type = LocalLight::Type::kPoint;
      ll.p = l.p;
      ll.value = l.value;
    } else if (l.type == Light::Type::kDirectional) {
      ll.type = LocalLight::Type::kDirectional;
      ll.l = -l.n;  // Light::n is the direction of travel
      ll.value = l.value;
    } else {
      continue;  // area lights below; the environment is the background and optionally l_a
    }
    out.emplace_back(i, std::move(ll));
  }
  // Every emissive mesh (one shape) becomes one point light at the area-weighted centroid of its
  // emissive triangles, with the far-field intensity sum_k L_k A_k max(n_k.w, 0) of its facets.
  for (const Mesh& m : scene.meshes) {
    LocalLight ll;
    ll.type = LocalLight::Type::kPoint;
    DVec3 csum(0.0);
    double area = 0.0;
    for (std::size_t t = 0; t < m.light.size(); ++t) {
      if (m.light[t] < 0 || (t > 0 && m.light[t] == m.light[t - 1])) continue;  // a quad light counts once
      const Light& l = scene.lights[m.light[t]];
      if (ll.source < 0) ll.source = m.light[t];
      csum += double(l.area) * light_centroid(l);
      area += l.area;
      Color w = l.value * l.area;
      bool merged = false;
      for (auto& lb : ll.lobes)
        if (lb.n == l.n && lb.two_sided == l.two_sided) lb.weight += w, merged = true;
      if (!merged) ll.lobes.push_back({l.n, w, l.two_sided});
    }
    if (ll.source < 0 || !(area > 0.0)) continue;
    ll.p = Vec3(csum / area);
    out.emplace_back(ll.source, std::move(ll));
  }
  // An emissive sphere: a point light at its centre; a Lambertian sphere's intensity is L times
  // its projected area, L pi r^2, in every direction [pbrt-v4, sec. 4.1.1].
  for (const Sphere& s : scene.spheres) {
    if (s.light < 0) continue;
    LocalLight ll;
    ll.type = LocalLight::Type::kPoint;
    ll.p = Vec3(s.center);
    ll.value = scene.lights[s.light].value * float(M_PI * s.radius * s.radius);
    ll.source = s.light;
    out.emplace_back(s.light, std::move(ll));
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<LocalLight> res;
  for (auto& [i, l] : out) res.push_back(std::move(l));
  return res;
}

// GGX's alpha for a Phong or Blinn-Phong exponent: Phong's n is about the half-vector exponent 4n
// (the angle to the mirror direction is twice the half vector's angle to the normal near the peak)
// [Fisher & Woo 1994, "R.E versus N.H Specular Highlights", Graphics Gems IV], then the inverse of
// n = 2 / alpha^2 - 2 [Walter et al. 2007, sec. 5.2], clamped to GGX's range.
float alpha_of_shininess(float sigma, bool blinn) {
  const double n = blinn ? double(sigma) : 4.0 * double(sigma);
  return float(std::clamp(std::sqrt(2.0 / (n + 2.0)), 1e-4, 1.0));
}

LocalMaterial map_material(const Bsdf& bsdf, const LocalSettings& set) {
  LocalCoefficients c = std::visit([](const auto& b) { return b.local(); }, bsdf);
  const auto own = std::visit([]<class B>(const B& b) -> std::optional<CookTorranceCoefficients> {
    if constexpr (HasLocalCookTorrance<B>) return b.local_cook_torrance();
    else return std::nullopt;
  }, bsdf);
  LocalMaterial m;
  m.shininess = c.shininess;
  m.cd = c.kd * kInvPi;  // Lambert's f = kd/pi [pbrt-v4, sec. 9.2]: the diffuse term is the BRDF
  m.ca = c.kd;           // a uniform radiance l_a reflects kd l_a off a Lambertian surface
  // Cook-Torrance: chosen for every BRDF (alpha from the exponent), or a material's own lobe (unless the
  // lecture's classic unnormalized specular is asked for: then its Blinn-Phong counterpart).
  if (set.lighting == LocalLighting::kCookTorrance ||
      (set.lighting == LocalLighting::kMaterial && own && set.normalized_specular)) {
    CookTorranceCoefficients ct;
    if (own) ct = *own;
    else ct.alpha_x = ct.alpha_y = alpha_of_shininess(c.shininess, c.blinn);
    ct.f0 = glm::clamp(c.ks, Color(0.f), Color(1.f));
    m.cook_torrance = true;
    m.ct_anisotropic = !ct.isotropic();
    m.ct = CookTorranceBsdf::from_cook_torrance(ct);
    m.cs = ct.f0;
    return m;
  }
  m.blinn = set.lighting == LocalLighting::kMaterial ? c.blinn : set.lighting == LocalLighting::kBlinnPhong;
  // The normalized specular is the lobe factor of the BRDF whose lobe the model is: Phong's (n+2)/(2pi),
  // Blinn-Phong's Giesen c(n) (the BRDFs own the formulas: local_lobe_normalization, bsdf/list.hpp).
  m.cs = set.normalized_specular ? c.ks * float(local_lobe_normalization(m.blinn, c.shininess)) : c.ks;
  return m;
}

// The unit shading normal of a triangle corner as intersect() builds it (zero/NaN: face normal;
// flipped to the geometric normal's side).
Vec3 corner_normal(const Mesh& m, std::uint32_t v, const Vec3& ng) {
  if (m.n.empty()) return ng;
  Vec3 n = m.n[v];
  float len = glm::length(n);
  n = len > 0.f && std::isfinite(len) ? n / len : ng;
  return glm::dot(n, ng) < 0.f ? -n : n;
}

// Texture coordinates in the local model's geometry `geo`: hit_st, except on the meshes that tessellate
// the scene's spheres (after its own meshes), which take the exact sphere's st of their point.
Vec2 local_st(const Scene& scene, const Scene& geo, std::uint32_t mesh, const Vec3& p, Vec2 mesh_st) {
  if (mesh < scene.meshes.size() || &geo == &scene) return mesh_st;
  const Sphere& sp = scene.spheres[mesh - scene.meshes.size()];
  return sphere_st(sp.to_local * glm::normalize(p - Vec3(sp.center)));
}

// The surface tangent in `geo` as the path tracer's hit has it (dp/du: intersect, scene.cpp): the
// triangle's dp/du from its uvs (mesh_dpdu), except on the meshes that tessellate the scene's spheres,
// which take the exact sphere's dp/dphi (-n.y, n.x, 0) at their point.
Vec3 local_tangent(const Scene& scene, const Scene& geo, std::uint32_t mesh, const Vec3& p, const Vec3& dpdu) {
  if (mesh < scene.meshes.size() || &geo == &scene) return dpdu;
  const Vec3 n = glm::normalize(p - Vec3(scene.spheres[mesh - scene.meshes.size()].center));
  return Vec3(-n.y, n.x, 0.f);
}

// The local-model coefficients of material `id` at st: the precomputed ones unless it is textured
// (docs/local-models.md, "Textures"), looked up over footprint fp when given.
LocalMaterial material_at(const Scene& scene, const std::vector<LocalMaterial>& mats, const LocalSettings& set,
                          std::uint32_t id, Vec2 st, const TexFootprint* fp = nullptr) {
  const Material& m = scene.materials[id];
  return m.textures ? map_material(m.textures->at(st, fp), set) : mats[id];
}

// The footprint of camera ray r's hit in `geo` (scene/footprint.hpp), on a tessellated sphere that of
// the exact sphere's texture coordinates (as local_st).
TexFootprint local_footprint(const Scene& scene, const Scene& geo, const GeomRef& g, const SurfaceHit& hit,
                             const Ray& r, Vec2 st) {
  if (g.kind == GeomRef::Kind::kMesh && g.index >= scene.meshes.size() && &geo != &scene)
    return sphere_footprint(geo.camera, r, hit, scene.spheres[g.index - scene.meshes.size()], st);
  return camera_footprint(geo, hit, r, st);
}

}  // namespace

LocalModel::LocalModel(const Scene& scene, const LocalSettings& settings) : scene_(scene), set_(settings) {
  if (set_.tessellation < 0) throw std::invalid_argument("local model: tessellation must be >= 0");
  if (set_.lighting == LocalLighting::kCookTorrance && !set_.normalized_specular)
    throw std::invalid_argument(
        "local model: Cook-Torrance lighting has no classic (unnormalized) specular: drop --classic-specular");
  if (set_.tessellation == 1) throw std::invalid_argument("local model: a sphere needs at least 2 latitude bands");
  geo_ = &scene_;
  // Their colour caches are per mesh, not per copy (docs/meshes.md, "Instances").
  if (set_.shading != LocalShading::kPhong && !scene_.instances.empty())
    throw std::invalid_argument("local model: flat and Gouraud shading do not support instances: use --shading phong");
  const bool tessellate = set_.shading != LocalShading::kPhong || set_.tessellation > 0;
  if (tessellate && !scene_.spheres.empty()) {
    bands_ = set_.tessellation > 0 ? set_.tessellation : LocalSettings::kDefaultTessellation;
    own_geo_ = std::make_unique<Scene>();
    Scene& g = *own_geo_;
    g.path = scene_.path;
    g.camera = scene_.camera;
    g.materials = scene_.materials;
    g.meshes = scene_.meshes;
    g.instances = scene_.instances;  // their mesh indices stay valid: the spheres' meshes come after
    g.lights = scene_.lights;
    g.environment = scene_.environment;
    g.local_ambient = scene_.local_ambient;
    for (const Sphere& s : scene_.spheres) g.meshes.push_back(tessellate_sphere(s, bands_));
    g.commit();
    geo_ = own_geo_.get();
  }
  lights_ = make_local_lights(scene_);
  if (scene_.camera.type == Camera::Type::kOrthographic) {
    // Orthographic camera (v constant) and directional light (l constant): one halfway vector
    // h = (l+v)/|l+v| for the whole image [Blinn 1977; lecture, "Blinn-Phong Specular Reflectance"].
    const Vec3 v = -scene_.camera.forward;
    for (LocalLight& l : lights_) {
      if (l.type != LocalLight::Type::kDirectional) continue;
      Vec3 hv = l.l + v;
      float len = glm::length(hv);
      if (len > 0.f) l.h = hv / len, l.const_half = true;
    }
  }
  if (set_.ambient == LocalAmbient::kEnvironment)
    l_a_ = scene_.environment >= 0 ? scene_.lights[scene_.environment].value : Color(0.f);
  else
    l_a_ = scene_.local_ambient;
  for (const Material& m : scene_.materials) mats_.push_back(map_material(m.bsdf, set_));

  // Flat: once per triangle (and side) at its centroid with the face normal. Gouraud: at each
  // corner with the vertex normal, interpolated per pixel.
  if (set_.shading == LocalShading::kPhong) return;
  const bool flat = set_.shading == LocalShading::kFlat;
  cache_.resize(geo_->meshes.size());
  for (std::size_t mi = 0; mi < geo_->meshes.size(); ++mi) {
    const Mesh& m = geo_->meshes[mi];
    const std::size_t nt = m.idx.size() / 3;
    auto& c = cache_[mi];
    c.assign(nt * (flat ? 2 : 6), Color(0.f));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nt), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t t = r.begin(); t != r.end(); ++t) {
        const Vec3 ng = m.ng[t];
        if (ng == Vec3(0.f)) continue;  // degenerate: never hit
        const std::uint32_t* tri = &m.idx[3 * t];
        // A textured material: its coefficients at the centroid (flat) or at each corner (Gouraud: the
        // lit corner colours are interpolated [Gouraud 1971]).
        auto mat_at = [&](const Vec3& p, Vec2 st) {
          return material_at(*geo_, mats_, set_, m.material[t], local_st(scene_, *geo_, std::uint32_t(mi), p, st));
        };
        auto corner_st = [&](int k) { return m.uv.empty() ? Vec2(0.f) : m.uv[tri[k]]; };
        const Vec3 dpdu = mesh_dpdu(m, std::uint32_t(t), m.p[tri[0]], m.p[tri[1]], m.p[tri[2]]);
        auto tangent = [&](const Vec3& p) { return local_tangent(scene_, *geo_, std::uint32_t(mi), p, dpdu); };
        for (int s = 0; s < 2; ++s) {
          const float sg = s == 0 ? 1.f : -1.f;
          if (flat) {
            Vec3 p = (m.p[tri[0]] + m.p[tri[1]] + m.p[tri[2]]) / 3.f;
            const LocalMaterial mat = mat_at(p, (corner_st(0) + corner_st(1) + corner_st(2)) / 3.f);
            c[2 * t + s] = lighting(p, sg * ng, view_dir(p), sg * ng, mat, tangent(p));
          } else {
            for (int k = 0; k < 3; ++k) {
              const Vec3& p = m.p[tri[k]];
              const LocalMaterial mat = mat_at(p, corner_st(k));
              c[6 * t + 3 * s + k] = lighting(p, sg * corner_normal(m, tri[k], ng), view_dir(p), sg * ng, mat, tangent(p));
            }
          }
        }
      }
    });
  }
}

LocalModel::~LocalModel() = default;

Vec3 LocalModel::view_dir(const Vec3& p) const {
  const Camera& cam = scene_.camera;
  return cam.type == Camera::Type::kOrthographic ? -cam.forward : glm::normalize(cam.position - p);
}

Color LocalModel::lighting(const Vec3& p, const Vec3& n, const Vec3& v, const Vec3& ng, const LocalMaterial& m,
                           const Vec3& t) const {
  // Ambient c_a l_a [Phong 1975; Foley et al. 1990, eq. 16.1].
  Color Lo = m.ca * l_a_;
  if (glm::dot(n, v) <= 0.f) return Lo;  // seen from below its shading normal: no direct reflection
  const bool spec = !is_black(m.cs);
  // Cook-Torrance evaluates GGX in the normal's frame: built once per point, not per light; an
  // anisotropic lobe in the tangent frame of the path tracer (Frame::from_z_tangent, path.cpp).
  const Frame fr = !m.cook_torrance ? Frame{} : !m.ct_anisotropic ? Frame::from_z(n) : Frame::from_z_tangent(n, t);
  const Vec3 v_local = fr.to_local(v);
  for (const LocalLight& L : lights_) {
    Vec3 l;
    Color E;
    if (L.type == LocalLight::Type::kPoint) {
      Vec3 d = L.p - p;
      float d2 = glm::dot(d, d);
      if (!(d2 > 0.f)) continue;
      l = d / std::sqrt(d2);
      // Inverse-square law: l_d = l_s = I/d^2 [pbrt-v4, sec. 12.1].
      E = (L.lobes.empty() ? L.value : L.intensity(-l)) / d2;
    } else {
      l = L.l;
      E = L.value;
    }
    // Below the geometric surface (docs/robustness.md, "Shading normals").
    if (glm::dot(l, ng) <= 0.f) continue;
    float cos_l = glm::dot(l, n);
    if (cos_l <= 0.f) continue;  // max(l.n, 0); no highlight from behind [Foley et al. 1990, sec. 16.1.4]
    // Diffuse max(l.n,0) c_d l_d [Phong 1975, eq. 1; lecture, "Diffuse / Lambertian Reflectance"].
    Color c = (m.cd * cos_l) * E;
    if (spec && m.cook_torrance) {
      // Cook-Torrance D F G / (4 (n.l)(n.v)) times (n.l) E [Cook & Torrance 1982, "A Reflectance
      // Model for Computer Graphics", eq. 3; the 4 of Walter et al. 2007, eq. 20]: GGX's own eval.
      c += m.ct.eval(v_local, fr.to_local(l)) * (cos_l * E);
    } else if (spec) {
      float cs = 0.f;
      if (m.blinn) {
        // Blinn-Phong max(n.h,0)^sigma, h = (l+v)/|l+v| [Blinn 1977, eq. 4 with the halfway vector].
        Vec3 h = L.const_half ? L.h : l + v;
        float len = L.const_half ? 1.f : glm::length(h);
        if (len > 0.f) cs = glm::dot(n, L.const_half ? h : h / len);
      } else {
        // Phong max(r.v,0)^sigma, r = 2(l.n)n - l [Phong 1975; lecture, "Specular Reflectance"].
        cs = glm::dot(reflect(l, n), v);
      }
      if (cs > 0.f) c += (m.cs * std::pow(cs, m.shininess)) * E;
    }
    Lo += c;
  }
  return Lo;
}

Color LocalModel::shade_hit(const SurfaceHit& hit, const Vec3& wo, const Ray* camera_ray) const {
  const float side = glm::dot(hit.ng, wo);
  if (!(side != 0.f)) return Color(0.f);  // grazing exactly or degenerate, as in the path tracer
  const float sg = side > 0.f ? 1.f : -1.f;
  const GeomRef& g = geo_->geoms()[hit.geom];
  if (set_.shading == LocalShading::kPhong || g.kind == GeomRef::Kind::kSphere) {
    // Phong shading: the interpolated (or exact sphere) normal, lighting per sample [Phong 1975], with a
    // textured material's coefficients at the sample's texture coordinates.
    const bool tex = geo_->materials[hit.material].textures != nullptr;
    const Vec2 st = !tex ? Vec2(0.f)
                    : g.kind == GeomRef::Kind::kMesh ? local_st(scene_, *geo_, g.index, hit.p, hit_st(*geo_, hit))
                                                     : hit_st(*geo_, hit);
    const Vec3 t = g.kind == GeomRef::Kind::kMesh ? local_tangent(scene_, *geo_, g.index, hit.p, hit.dpdu) : hit.dpdu;
    TexFootprint fp;
    if (tex && camera_ray) fp = local_footprint(scene_, *geo_, g, hit, *camera_ray, st);
    const LocalMaterial mat = material_at(*geo_, mats_, set_, hit.material, st, tex && camera_ray ? &fp : nullptr);
    return lighting(hit.p, sg * hit.ns, wo, sg * hit.ng, mat, t);
  }
  const auto& c = cache_[g.index];
  const int s = side > 0.f ? 0 : 1;
  if (set_.shading == LocalShading::kFlat) return c[2 * hit.prim + s];
  // Gouraud: the corner colours interpolated with the barycentrics [Gouraud 1971].
  const float b1 = hit.uv.x, b2 = hit.uv.y, b0 = 1.f - b1 - b2;
  const Color* cc = &c[6 * hit.prim + 3 * s];
  return b0 * cc[0] + b1 * cc[1] + b2 * cc[2];
}

Color LocalModel::shade(const Ray& ray, bool footprint) const {
  SurfaceHit hit;
  if (!intersect(*geo_, ray, hit))
    return environment_radiance(scene_, ray.d);  // the map, or the constant
  const Vec3 wo = -ray.d;
  Color L(0.f);
  // Emitters seen directly show their radiance (the path tracer's depth-0 term).
  if (hit.light >= 0) L += area_emission(geo_->lights[hit.light], hit.ng, wo);
  L += shade_hit(hit, wo, footprint ? &ray : nullptr);
  return L;
}

Color LocalModel::shade_triangle(std::uint32_t mesh, std::uint32_t tri, const Vec3& bary, const Vec3& wo) const {
  const Mesh& m = geo_->meshes.at(mesh);
  if (3 * std::size_t(tri) + 2 >= m.idx.size()) throw std::out_of_range("shade_triangle: no such triangle");
  SurfaceHit hit;
  const std::uint32_t* ix = &m.idx[3 * tri];
  const float b0 = bary.x, b1 = bary.y, b2 = bary.z;
  // The hit as intersect() reconstructs it.
  hit.p = b0 * m.p[ix[0]] + b1 * m.p[ix[1]] + b2 * m.p[ix[2]];
  hit.ng = m.ng[tri];
  hit.ns = shading_normal(m, tri, b0, b1, b2, hit.ng);
  hit.material = m.material[tri];
  hit.prim = tri;
  hit.uv = Vec2(b1, b2);
  const auto& geoms = geo_->geoms();
  std::uint32_t gid = 0;
  while (gid < geoms.size() && !(geoms[gid].kind == GeomRef::Kind::kMesh && geoms[gid].index == mesh)) ++gid;
  if (gid == geoms.size()) throw std::out_of_range("shade_triangle: mesh has no geometry");
  hit.geom = gid;
  return shade_hit(hit, wo);
}

namespace {
// The kernel of the render loop for the local models: the colour the model gives a camera ray.
Color shade_camera_ray(const Scene&, const KernelParams& kp, std::uint64_t, std::uint64_t, const Ray& ray,
                       PathCounters&) {
  return kp.local->shade(ray, kp.texture_footprint);
}
}  // namespace

PathKernel local_kernel() { return shade_camera_ray; }

RenderResult render_local(const Scene& scene, RenderSettings st, const LocalSettings& ls) {
  st.integrator = IntegratorKind::kLocal;
  st.local = ls;
  return render(scene, st);
}

}  // namespace rendeq
