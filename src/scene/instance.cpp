// Instances of meshes (docs/meshes.md, "Instances"): each instanced mesh gets one Embree scene of its
// own (its BVH, built once), attached to the top-level scene once per instance under that instance's
// transform; hits on an instance are reconstructed in world space with a conservative error box.
#include "rendeq/scene/instance.hpp"
#include "rendeq/scene/alpha.hpp"
#include <algorithm>
#include <stdexcept>
#include "rendeq/scene/intersect.hpp"
#include "rendeq/scene/texcoord.hpp"

namespace rendeq {

namespace {

// The infinity norm of a 3x3 matrix (the largest row sum of |a_ij|).
double norm_inf(const glm::dmat3& a) {
  double n = 0.0;
  for (int r = 0; r < 3; ++r) n = std::max(n, std::fabs(a[0][r]) + std::fabs(a[1][r]) + std::fabs(a[2][r]));
  return n;
}

glm::dmat3 abs_m(const glm::dmat3& a) {
  return glm::dmat3(glm::abs(a[0]), glm::abs(a[1]), glm::abs(a[2]));
}

// The box of each mesh's vertices (computed once per instanced mesh).
void mesh_box(const Mesh& m, DVec3& lo, DVec3& hi) {
  lo = DVec3(kInf), hi = DVec3(-kInf);
  for (const Vec3& v : m.p) lo = glm::min(lo, DVec3(v)), hi = glm::max(hi, DVec3(v));
}

RTCScene new_mesh_scene(RTCDevice device, Mesh& mesh, const BvhOptions& bvh, const Scene* alpha) {
  RTCScene sc = rtcNewScene(device);
  rtcSetSceneFlags(sc, bvh.compact ? RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_COMPACT : RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(sc, bvh.quality == BvhOptions::Quality::kLow      ? RTC_BUILD_QUALITY_LOW
                              : bvh.quality == BvhOptions::Quality::kMedium ? RTC_BUILD_QUALITY_MEDIUM
                                                                            : RTC_BUILD_QUALITY_HIGH);
  RTCGeometry g = shared_triangle_geometry(device, mesh, alpha);
  rtcAttachGeometry(sc, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(sc);
  return sc;
}

}  // namespace

RTCGeometry shared_triangle_geometry(RTCDevice device, Mesh& mesh, const Scene* alpha) {
  static_assert(sizeof(Vec3) == 3 * sizeof(float) && sizeof(std::uint32_t) == sizeof(unsigned));
  // Embree reads the last vertex with a 16-byte load: 4 bytes past the positions must be ours
  // [Embree 3 API, rtcSetSharedGeometryBuffer].
  if (mesh.p.capacity() == mesh.p.size()) mesh.p.reserve(mesh.p.size() + 1);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, mesh.p.data(), 0, sizeof(Vec3),
                             mesh.p.size());
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.idx.data(), 0,
                             3 * sizeof(std::uint32_t), mesh.idx.size() / 3);
  if (alpha) set_alpha_filters(g, alpha);
  rtcCommitGeometry(g);
  return g;
}

std::string set_instance_transform(Instance& in, const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return "the transform has a non-finite entry";
  if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0)
    return "the transform must be affine (its matrix's last row 0 0 0 1)";
  const glm::dmat3 a(m);
  const double det = glm::determinant(a);
  if (!(det != 0.0) || !std::isfinite(det)) return "the transform is singular (determinant 0)";
  in.inverse = glm::inverse(a);
  in.cond = norm_inf(a) * norm_inf(in.inverse);
  if (!(in.cond <= kMaxInstanceCondition))
    return "the transform is nearly singular (condition number " + std::to_string(in.cond) + " > 1e6)";
  in.to_world = m;
  in.identity = m == glm::dmat4(1.0);
  return "";
}

void instance_bounds(const Scene& s, DVec3& lo, DVec3& hi) {
  lo = DVec3(kInf), hi = DVec3(-kInf);
  std::vector<std::pair<DVec3, DVec3>> boxes(s.meshes.size(), {DVec3(kInf), DVec3(-kInf)});
  std::vector<bool> have(s.meshes.size(), false);
  for (const Instance& in : s.instances) {
    auto& [blo, bhi] = boxes[in.mesh];
    if (!have[in.mesh]) mesh_box(s.meshes[in.mesh], blo, bhi), have[in.mesh] = true;
    if (blo.x > bhi.x) continue;
    for (int i = 0; i < 8; ++i) {
      DVec3 c(i & 1 ? bhi.x : blo.x, i & 2 ? bhi.y : blo.y, i & 4 ? bhi.z : blo.z);
      DVec3 w(in.to_world * glm::dvec4(c, 1.0));
      lo = glm::min(lo, w), hi = glm::max(hi, w);
    }
  }
}

// One Embree scene per instanced mesh, and one instance geometry per instance in the top-level scene.
void Scene::commit_instances() {
  for (RTCScene m : mesh_scenes_)
    if (m) rtcReleaseScene(m);
  mesh_scenes_.assign(meshes.size(), nullptr);
  for (std::uint32_t i = 0; i < instances.size(); ++i) {
    const Instance& in = instances[i];
    Mesh& mesh = meshes.at(in.mesh);
    if (mesh.idx.empty()) continue;
    if (!mesh_scenes_[in.mesh]) mesh_scenes_[in.mesh] = new_mesh_scene(device_, mesh, bvh, mesh_needs_alpha(*this, in.mesh) ? this : nullptr);
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, mesh_scenes_[in.mesh]);
    float xfm[12];  // 3x4, column-major: the three axes, then the translation
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 3; ++r) xfm[3 * c + r] = float(in.to_world[c][r]);
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
    rtcCommitGeometry(g);
    unsigned id = rtcAttachGeometry(rtc_scene_, g);
    rtcReleaseGeometry(g);
    if (id != geoms_.size()) throw std::logic_error("Embree geometry ids are not consecutive");
    geoms_.push_back({GeomRef::Kind::kInstance, i});
  }
  DVec3 lo, hi;
  instance_bounds(*this, lo, hi);
  if (lo.x <= hi.x) bounds_min = glm::min(bounds_min, Vec3(lo)), bounds_max = glm::max(bounds_max, Vec3(hi));
}

void instance_hit(const std::vector<Mesh>& meshes, const Instance& in, std::uint32_t prim, const Vec2& uv,
                  const Vec3& d, SurfaceHit& hit) {
  const Mesh& m = meshes[in.mesh];
  if (in.identity) {  // the mesh in its own place: exactly its own hit
    mesh_hit(m, prim, uv, d, hit);
    if (in.material) hit.material = *in.material;
    return;
  }
  const std::uint32_t* tri = &m.idx[3 * prim];
  const glm::dmat4& M = in.to_world;
  Vec3 q[3], P[3];
  for (int k = 0; k < 3; ++k) {
    q[k] = m.p[tri[k]];
    P[k] = Vec3(M * glm::dvec4(DVec3(q[k]), 1.0));  // as the loader transforms a copy's vertices
  }
  const float b1 = uv.x, b2 = uv.y, b0 = 1.f - b1 - b2;
  hit.p = b0 * P[0] + b1 * P[1] + b2 * P[2];
  // Error box: the world-space interpolation [pbrt-v4, sec. 6.8.5, eq. 6.26]; plus Embree's work in
  // the instance's space (its intersection there, and the ray it carried there with its own
  // single-precision inverse, error ~ cond gamma |M^-1| |p|) carried to world space by |M|, and the
  // single-precision matrix against the exact one, gamma |M| |q| + |t| [pbrt-v4, sec. 6.8.5,
  // "Effect of Transformations": errors transform by the absolute matrix]. Conservative, not tight.
  const glm::dmat3 A = abs_m(glm::dmat3(M)), Ai = abs_m(in.inverse);
  const DVec3 t(M[3]), ti = glm::abs(in.inverse * t);
  const Vec3 qb = b0 * q[0] + b1 * q[1] + b2 * q[2];
  const DVec3 e_obj = DVec3(interpolation_error(glm::abs(b0 * q[0]), glm::abs(b1 * q[1]), glm::abs(b2 * q[2]))) +
                      double(gamma_f(7)) * in.cond * (Ai * glm::abs(DVec3(hit.p)) + ti);
  const DVec3 e_xfm = double(gamma_f(7)) * (A * glm::abs(DVec3(qb)) + glm::abs(t));
  const DVec3 e_world(interpolation_error(glm::abs(b0 * P[0]), glm::abs(b1 * P[1]), glm::abs(b2 * P[2])));
  hit.p_err = Vec3((e_world + e_xfm + A * e_obj) * (1.0 + double(gamma_f(3))));
  // The geometric normal of the world triangle, as the loader computes a copy's.
  DVec3 n = glm::cross(DVec3(P[1]) - DVec3(P[0]), DVec3(P[2]) - DVec3(P[0]));
  double len = glm::length(n);
  if (!(len > 0.0) || !std::isfinite(len)) {
    // Degenerate in single precision: normals transform by the inverse transpose [pbrt-v4, sec. 3.10.1],
    // cross(Ma, Mb) = det(M) M^-T cross(a, b).
    n = glm::sign(glm::determinant(glm::dmat3(M))) * (glm::transpose(in.inverse) * DVec3(m.ng[prim]));
    len = glm::length(n);
  }
  hit.ng = len > 0.0 ? Vec3(n / len) : Vec3(0.f);
  hit.dpdu = mesh_dpdu(m, prim, P[0], P[1], P[2]);
  hit.ns = hit.ng;
  if (!m.n.empty()) {
    // Vertex normals by the inverse transpose [pbrt-v4, sec. 3.10.1], interpolated as shading_normal does.
    Vec3 ns(0.f);
    const float b[3] = {b0, b1, b2};
    for (int k = 0; k < 3; ++k) {
      DVec3 nk = glm::transpose(in.inverse) * DVec3(m.n[tri[k]]);
      double l = glm::length(nk);
      ns += b[k] * (l > 0.0 && std::isfinite(l) ? Vec3(nk / l) : Vec3(0.f));
    }
    float nl = glm::length(ns);
    if (nl > 0.f && std::isfinite(nl)) hit.ns = glm::dot(ns, hit.ng) < 0.f ? -ns / nl : ns / nl;
    bend_shading_normal(hit, -d);
  }
  hit.material = in.material ? *in.material : m.material[prim];
  hit.light = -1;  // instanced meshes do not emit (the loader refuses them)
}

}  // namespace rendeq
