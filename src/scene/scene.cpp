// Embree scene construction, sphere user geometry, ray queries and the light distribution.
#include <algorithm>
#include <chrono>
#include <stdexcept>
#include "rendeq/scene/alpha.hpp"
#include "rendeq/scene/instance.hpp"
#include "rendeq/scene/intersect.hpp"
#include "rendeq/scene/texcoord.hpp"

namespace rendeq {

namespace {

void embree_error(void*, RTCError code, const char* str) {
  if (code != RTC_ERROR_NONE) throw std::runtime_error(std::string("Embree error: ") + (str ? str : "?"));
}

// Ray-sphere intersection in double precision with the numerically robust form of the quadratic's
// discriminant, b^2 - 4ac = 4a (r^2 - |f - (f.d)d/|d|^2|^2) [Haines et al. 2019, "Precision
// Improvements for Ray/Sphere Intersection", Ray Tracing Gems ch. 7; pbrt-v4 sec. 6.8.2].
// Returns the nearest root in (tnear, tfar), with kAlpha the nearest that the sphere's alpha mask
// keeps (scene/alpha.hpp), or a negative number.
template <bool kAlpha>
double sphere_hit(const Sphere& s, const DVec3& o, const DVec3& d, double tnear, double tfar, unsigned prim) {
  DVec3 f = o - s.center;
  double a = glm::dot(d, d);
  double b = -2.0 * glm::dot(f, d);  // = -b in the usual form
  DVec3 v = f - (glm::dot(f, d) / a) * d;
  double disc = 4.0 * a * (s.radius * s.radius - glm::dot(v, v));
  if (disc < 0.0) return -1.0;
  double sq = std::sqrt(disc);
  double q = b >= 0.0 ? 0.5 * (b + sq) : 0.5 * (b - sq);  // avoids cancellation
  double c = glm::dot(f, f) - s.radius * s.radius;
  double t0 = q / a, t1 = c / q;
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > tnear && t0 < tfar && (!kAlpha || !s.alpha || sphere_alpha_keeps(s, o, d, t0, prim, 0))) return t0;
  if (t1 > tnear && t1 < tfar && (!kAlpha || !s.alpha || sphere_alpha_keeps(s, o, d, t1, prim, 1))) return t1;
  return -1.0;
}

void sphere_bounds(const RTCBoundsFunctionArguments* args) {
  const Sphere& s = static_cast<const std::vector<Sphere>*>(args->geometryUserPtr)->at(args->primID);
  double pad = s.radius * (1.0 + 1e-6) + 1e-30;
  RTCBounds* b = args->bounds_o;
  b->lower_x = std::nextafter(float(s.center.x - pad), -kInf);
  b->lower_y = std::nextafter(float(s.center.y - pad), -kInf);
  b->lower_z = std::nextafter(float(s.center.z - pad), -kInf);
  b->upper_x = std::nextafter(float(s.center.x + pad), kInf);
  b->upper_y = std::nextafter(float(s.center.y + pad), kInf);
  b->upper_z = std::nextafter(float(s.center.z + pad), kInf);
}

template <bool kAlpha> void sphere_intersect(const RTCIntersectFunctionNArguments* args) {
  const auto& spheres = *static_cast<const std::vector<Sphere>*>(args->geometryUserPtr);
  const Sphere& s = spheres[args->primID];
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    DVec3 o(RTCRayN_org_x(rays, args->N, i), RTCRayN_org_y(rays, args->N, i), RTCRayN_org_z(rays, args->N, i));
    DVec3 d(RTCRayN_dir_x(rays, args->N, i), RTCRayN_dir_y(rays, args->N, i), RTCRayN_dir_z(rays, args->N, i));
    double t = sphere_hit<kAlpha>(s, o, d, RTCRayN_tnear(rays, args->N, i), RTCRayN_tfar(rays, args->N, i), args->primID);
    if (t < 0.0) continue;
    DVec3 n = o + t * d - s.center;
    RTCRayN_tfar(rays, args->N, i) = float(t);
    RTCHitN_Ng_x(hits, args->N, i) = float(n.x);
    RTCHitN_Ng_y(hits, args->N, i) = float(n.y);
    RTCHitN_Ng_z(hits, args->N, i) = float(n.z);
    RTCHitN_u(hits, args->N, i) = 0.f;
    RTCHitN_v(hits, args->N, i) = 0.f;
    RTCHitN_primID(hits, args->N, i) = args->primID;
    RTCHitN_geomID(hits, args->N, i) = args->geomID;
    RTCHitN_instID(hits, args->N, i, 0) = args->context->instID[0];
  }
}

template <bool kAlpha> void sphere_occluded(const RTCOccludedFunctionNArguments* args) {
  const auto& spheres = *static_cast<const std::vector<Sphere>*>(args->geometryUserPtr);
  const Sphere& s = spheres[args->primID];
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    DVec3 o(RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i), RTCRayN_org_z(args->ray, args->N, i));
    DVec3 d(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i), RTCRayN_dir_z(args->ray, args->N, i));
    double t = sphere_hit<kAlpha>(s, o, d, RTCRayN_tnear(args->ray, args->N, i), RTCRayN_tfar(args->ray, args->N, i),
                                  args->primID);
    if (t >= 0.0) RTCRayN_tfar(args->ray, args->N, i) = -kInf;
  }
}

float light_power(const Light& l, float scene_radius) {
  // Emitted power, for choosing lights in proportion to it [pbrt-v4, sec. 12.6.2].
  float y = luminance(l.value);
  switch (l.type) {
    case Light::Type::kPoint: return 4.f * kPi * y;
    case Light::Type::kDirectional: return kPi * scene_radius * scene_radius * y;
    case Light::Type::kTriangle:
    case Light::Type::kQuad:
    case Light::Type::kSphere: return (l.two_sided ? 2.f : 1.f) * kPi * l.area * y;
    case Light::Type::kEnvironment: return 4.f * kPi * kPi * scene_radius * scene_radius * y;
  }
  return 0.f;
}

}  // namespace

Scene::Scene() = default;  // the Embree device is made by commit(), so loading alone stays cheap

Scene::~Scene() {
  if (rtc_scene_) rtcReleaseScene(rtc_scene_);
  for (RTCScene m : mesh_scenes_)
    if (m) rtcReleaseScene(m);
  if (device_) rtcReleaseDevice(device_);
}

bool Scene::embree_memory(void* self, ssize_t bytes, bool /*post*/) {
  // Embree reports each allocation (bytes > 0) and release (bytes < 0) of the device.
  Scene& s = *static_cast<Scene*>(self);
  const std::int64_t now = s.embree_now_ += std::int64_t(bytes);
  for (std::int64_t peak = s.embree_peak_; now > peak && !s.embree_peak_.compare_exchange_weak(peak, now);) {
  }
  return true;
}

// Each visible mesh as an Embree triangle geometry reading rendeq's own positions and indices (no
// copies); instanced meshes (they have an Embree scene of their own) are attached by commit_instances.
void Scene::commit_meshes() {
  for (std::uint32_t m = 0; m < meshes.size(); ++m) {
    Mesh& mesh = meshes[m];
    if (mesh.idx.empty() || !mesh.visible || (m < mesh_scenes_.size() && mesh_scenes_[m])) continue;
    RTCGeometry g = shared_triangle_geometry(device_, mesh, mesh_needs_alpha(*this, m) ? this : nullptr);
    unsigned id = rtcAttachGeometry(rtc_scene_, g);
    rtcReleaseGeometry(g);
    if (id != geoms_.size()) throw std::logic_error("Embree geometry ids are not consecutive");
    geoms_.push_back({GeomRef::Kind::kMesh, m});
    for (const Vec3& v : mesh.p) bounds_min = glm::min(bounds_min, v), bounds_max = glm::max(bounds_max, v);
  }
}

void Scene::commit() {
  const auto t0 = std::chrono::steady_clock::now();
  if (!device_) {
    device_ = rtcNewDevice("threads=0");
    if (!device_) throw std::runtime_error("Embree: cannot create a device");
    rtcSetDeviceErrorFunction(device_, embree_error, nullptr);
    rtcSetDeviceMemoryMonitorFunction(device_, embree_memory, this);
  }
  if (rtc_scene_) rtcReleaseScene(rtc_scene_);
  rtc_scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(rtc_scene_, bvh.compact ? RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_COMPACT : RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(rtc_scene_, bvh.quality == BvhOptions::Quality::kLow      ? RTC_BUILD_QUALITY_LOW
                                      : bvh.quality == BvhOptions::Quality::kMedium ? RTC_BUILD_QUALITY_MEDIUM
                                                                                    : RTC_BUILD_QUALITY_HIGH);
  geoms_.clear();
  commit_instances();  // first: it makes the instanced meshes' own scenes, which commit_meshes skips
  commit_meshes();
  if (!spheres.empty()) {
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, unsigned(spheres.size()));
    rtcSetGeometryUserData(g, &spheres);
    rtcSetGeometryBoundsFunction(g, sphere_bounds, &spheres);
    // The alpha-testing kernels only where a sphere has a mask (docs/textures.md, "Alpha masks").
    bool alpha = false;
    for (Sphere& sp : spheres) alpha |= (sp.alpha = materials[sp.material].alpha.get()) != nullptr;
    rtcSetGeometryIntersectFunction(g, alpha ? sphere_intersect<true> : sphere_intersect<false>);
    rtcSetGeometryOccludedFunction(g, alpha ? sphere_occluded<true> : sphere_occluded<false>);
    rtcCommitGeometry(g);
    unsigned id = rtcAttachGeometry(rtc_scene_, g);
    rtcReleaseGeometry(g);
    if (id != geoms_.size()) throw std::logic_error("Embree geometry ids are not consecutive");
    geoms_.push_back({GeomRef::Kind::kSphere, 0});
    for (const Sphere& s : spheres) {
      bounds_min = glm::min(bounds_min, Vec3(s.center - s.radius));
      bounds_max = glm::max(bounds_max, Vec3(s.center + s.radius));
    }
  }
  embree_peak_ = embree_now_.load();
  rtcCommitScene(rtc_scene_);
  if (bounds_min.x > bounds_max.x) bounds_min = bounds_max = Vec3(0.f);
  bsphere_radius = std::max(0.5f * glm::length(bounds_max - bounds_min), 1e-30f);

  light_cdf.assign(lights.size() + 1, 0.f);
  double total = 0.0;
  std::vector<double> acc(lights.size() + 1, 0.0);
  for (std::size_t i = 0; i < lights.size(); ++i) acc[i + 1] = total += light_power(lights[i], bsphere_radius);
  for (std::size_t i = 0; i <= lights.size(); ++i)
    light_cdf[i] = total > 0.0 ? float(acc[i] / total) : float(i) / float(std::max<std::size_t>(1, lights.size()));
  if (!lights.empty()) light_cdf.back() = 1.f;
  measure_cost(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

void Scene::measure_cost(double build_seconds) {
  cost.bvh_build_seconds = build_seconds;
  cost.embree_bytes = std::uint64_t(std::max<std::int64_t>(0, embree_now_));
  cost.embree_peak_bytes = std::uint64_t(std::max<std::int64_t>(0, embree_peak_));
  auto bytes = [](const auto& v) { return std::uint64_t(v.capacity() * sizeof(v[0])); };
  cost.triangles = cost.vertices = cost.instances = cost.instanced_triangles = 0;
  for (const Instance& in : instances) ++cost.instances, cost.instanced_triangles += meshes[in.mesh].idx.size() / 3;
  cost.geometry_bytes = bytes(spheres) + bytes(meshes);
  for (const Mesh& m : meshes) {
    cost.triangles += m.idx.size() / 3, cost.vertices += m.p.size();
    cost.geometry_bytes += bytes(m.p) + bytes(m.n) + bytes(m.idx) + bytes(m.ng) + bytes(m.material) + bytes(m.light);
  }
}

int Scene::pick_light(float u) const {
  // The first i with cdf[i+1] > u; lights of zero power are never chosen.
  auto it = std::upper_bound(light_cdf.begin() + 1, light_cdf.end(), u);
  int i = int(it - light_cdf.begin()) - 1;
  return std::min(i, int(lights.size()) - 1);
}

void mesh_hit(const Mesh& m, std::uint32_t prim, const Vec2& uv, const Vec3& d, SurfaceHit& hit) {
  const std::uint32_t* tri = &m.idx[3 * prim];
  const Vec3 &p0 = m.p[tri[0]], &p1 = m.p[tri[1]], &p2 = m.p[tri[2]];
  float b1 = uv.x, b2 = uv.y, b0 = 1.f - b1 - b2;
  // Barycentric interpolation and its error bound [pbrt-v4, sec. 6.8.5, eq. 6.26].
  hit.p = b0 * p0 + b1 * p1 + b2 * p2;
  hit.p_err = interpolation_error(glm::abs(b0 * p0), glm::abs(b1 * p1), glm::abs(b2 * p2));
  hit.ng = m.ng[prim];
  hit.dpdu = mesh_dpdu(m, prim, p0, p1, p2);
  hit.ns = shading_normal(m, prim, b0, b1, b2, hit.ng);
  if (!m.n.empty()) bend_shading_normal(hit, -d);
  hit.material = m.material[prim];
  hit.light = m.light[prim];
}

namespace {
// The hit that Embree reported for ray r (its geometry, primitive, instance, barycentrics and t) made
// into a SurfaceHit: point and error bound, normals, tangent, material and light.
void finish_hit(const Scene& s, const Ray& r, unsigned geom_id, unsigned prim_id, unsigned inst_id, float u, float v,
                float t, SurfaceHit& hit) {
  hit.t = t;
  hit.geom = geom_id;
  hit.prim = prim_id;
  hit.uv = Vec2(u, v);
  if (inst_id != RTC_INVALID_GEOMETRY_ID) {
    // An instance: hit.geom is the instance's top-level geometry (geom_id is 0, the mesh in its own scene).
    hit.geom = inst_id;
    instance_hit(s.meshes, s.instances[s.geoms()[hit.geom].index], hit.prim, hit.uv, r.d, hit);
    return;
  }
  const GeomRef& g = s.geoms()[geom_id];
  if (g.kind == GeomRef::Kind::kMesh) {
    mesh_hit(s.meshes[g.index], prim_id, hit.uv, r.d, hit);
  } else {
    const Sphere& sp = s.spheres[prim_id];
    DVec3 ph = DVec3(r.o) + double(hit.t) * DVec3(r.d);
    DVec3 n = glm::normalize(ph - sp.center);
    // Reprojection onto the sphere and its error bound [pbrt-v4, sec. 6.8.5, eq. 6.25].
    hit.p = Vec3(sp.center + sp.radius * n);
    hit.p_err = interpolation_error(glm::abs(hit.p), Vec3(0.f), Vec3(0.f));
    hit.ng = hit.ns = Vec3(n);
    hit.dpdu = Vec3(float(-n.y), float(n.x), 0.f);  // dp/dphi around the z axis [pbrt-v4, sec. 6.2.2], 0 at the poles
    hit.material = sp.material;
    hit.light = sp.light;
  }
}
}  // namespace

bool intersect(const Scene& s, const Ray& r, SurfaceHit& hit) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = r.o.x, rh.ray.org_y = r.o.y, rh.ray.org_z = r.o.z;
  rh.ray.dir_x = r.d.x, rh.ray.dir_y = r.d.y, rh.ray.dir_z = r.d.z;
  rh.ray.tnear = 0.f;
  rh.ray.tfar = r.tmax;
  rh.ray.time = 0.f;
  rh.ray.mask = ~0u;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(s.rtc(), &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  finish_hit(s, r, rh.hit.geomID, rh.hit.primID, rh.hit.instID[0], rh.hit.u, rh.hit.v, rh.ray.tfar, hit);
  return true;
}

void intersect8(const Scene& s, const Ray (&r)[8], const bool (&active)[8], SurfaceHit (&hit)[8], bool (&found)[8]) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  RTCRayHit8 rh;  // RTC_ALIGN(32) in Embree's header
  alignas(32) int valid[8];
  for (int k = 0; k < 8; ++k) {
    valid[k] = active[k] ? -1 : 0;
    rh.ray.org_x[k] = r[k].o.x, rh.ray.org_y[k] = r[k].o.y, rh.ray.org_z[k] = r[k].o.z;
    rh.ray.dir_x[k] = r[k].d.x, rh.ray.dir_y[k] = r[k].d.y, rh.ray.dir_z[k] = r[k].d.z;
    rh.ray.tnear[k] = 0.f;
    rh.ray.tfar[k] = r[k].tmax;
    rh.ray.time[k] = 0.f;
    rh.ray.mask[k] = ~0u;
    rh.ray.id[k] = 0;
    rh.ray.flags[k] = 0;
    rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect8(valid, s.rtc(), &ctx, &rh);
  for (int k = 0; k < 8; ++k) {
    found[k] = active[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
    if (found[k])
      finish_hit(s, r[k], rh.hit.geomID[k], rh.hit.primID[k], rh.hit.instID[0][k], rh.hit.u[k], rh.hit.v[k],
                 rh.ray.tfar[k], hit[k]);
  }
}

bool occluded(const Scene& s, const Vec3& o, const Vec3& d, float tmax) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray;
  ray.org_x = o.x, ray.org_y = o.y, ray.org_z = o.z;
  ray.dir_x = d.x, ray.dir_y = d.y, ray.dir_z = d.z;
  ray.tnear = 0.f;
  ray.tfar = tmax;
  ray.time = 0.f;
  ray.mask = ~0u;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(s.rtc(), &ctx, &ray);
  return ray.tfar < 0.f;
}

std::vector<bool> used_materials(const Scene& scene) {
  std::vector<bool> used(scene.materials.size(), false);
  for (const Mesh& m : scene.meshes)
    for (auto id : m.material) used[id] = true;
  for (const Sphere& s : scene.spheres) used[s.material] = true;
  for (const Instance& in : scene.instances)
    if (in.material) used[*in.material] = true;
  return used;
}

}  // namespace rendeq
