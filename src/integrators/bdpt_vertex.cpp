// Densities and scattering at the vertices of bidirectional paths (bdpt_vertex.hpp).
#include "bdpt_vertex.hpp"
#include <variant>
#include "rendeq/math/warp.hpp"

namespace rendeq::bdpt {

float to_area(float pdf_solid_angle, const Vertex& from, const Vertex& to) {
  const Vec3 d = to.p - from.p;
  const float d2 = glm::dot(d, d);
  if (!(d2 > 0.f)) return 0.f;
  float p = pdf_solid_angle / d2;
  if (to.on_surface()) p *= std::fabs(glm::dot(to.ng, d)) / std::sqrt(d2);
  return std::isfinite(p) ? p : 0.f;
}

Color surface_f(const Scene& /*scene*/, const Vertex& v, const Vec3& wi, TransportMode mode) {
  Vec3 wo_l, wi_l;
  if (!local_pair(v, v.wo, wi, wo_l, wi_l)) return Color(0.f);
  // The mode: a BTDF scales radiance by eta^2 and importance not [Veach 1997, sec. 5.2].
  const BsdfContext ctx{kAllFlags, mode};
  Color f = std::visit([&](const auto& b) { return b.eval(wo_l, wi_l, ctx); }, v.bsdf);
  if (mode == TransportMode::kImportance) {
    const float den = std::fabs(glm::dot(v.wo, v.ng)) * std::fabs(wi_l.z);
    if (!(den > 0.f)) return Color(0.f);
    f *= std::fabs(wo_l.z) * std::fabs(glm::dot(wi, v.ng)) / den;
  }
  return f;
}

SurfaceEval surface_eval(const Vertex& v, const Vec3& wi, TransportMode mode) {
  SurfaceEval e;
  Vec3 wo_l, wi_l;
  if (!local_pair(v, v.wo, wi, wo_l, wi_l)) return e;
  const BsdfContext ctx{kAllFlags, mode};
  std::visit(
      [&](const auto& b) {
        const BsdfEval fp = b.eval_pdf(wo_l, wi_l, ctx);
        e.f = fp.f, e.pdf_fwd = fp.pdf, e.pdf_rev = b.pdf(wi_l, wo_l);
      },
      v.bsdf);
  if (mode == TransportMode::kImportance) {  // the shading-normal correction, as surface_f
    const float den = std::fabs(glm::dot(v.wo, v.ng)) * std::fabs(wi_l.z);
    if (!(den > 0.f)) return SurfaceEval{};
    e.f *= std::fabs(wo_l.z) * std::fabs(glm::dot(wi, v.ng)) / den;
  }
  return e;
}

float emit_dir_pdf(const Light& l, const Vec3& n_front, const Vec3& w) {
  if (l.type == Light::Type::kPoint) return warp::uniform_sphere_pdf();
  const float c = glm::dot(n_front, w);
  if (l.two_sided) return 0.5f * std::fabs(c) * kInvPi;
  return c > 0.f ? c * kInvPi : 0.f;
}

float light_origin_pdf(const Scene& scene, int li) {
  const Light& l = scene.lights[li];
  const float pos = l.is_delta() ? 1.f : 1.f / l.area;
  return scene.light_pmf(li) * pos;
}

float light_dir_pdf_area(const Scene& scene, const Vertex& v, const Vertex& to) {
  const Light& l = scene.lights[v.light];
  const Vec3 n = v.kind == Vertex::Kind::kSurface ? v.ng_front : v.ng;
  const Vec3 d = to.p - v.p;
  const float len = glm::length(d);
  if (!(len > 0.f)) return 0.f;
  return to_area(emit_dir_pdf(l, n, d / len), v, to);
}

bool camera_is_pinhole(const Camera& cam) { return cam.type == Camera::Type::kPinhole; }

namespace {
// Area of the image rectangle on the plane at distance 1 in front of the pinhole.
float image_area(const Camera& cam) { return 4.f * cam.half_w * cam.half_h; }
}  // namespace

float camera_dir_pdf(const Camera& cam, const Vec3& w) {
  if (!camera_is_pinhole(cam)) return 1.f;  // delta direction: a placeholder never compared (docs/bdpt.md)
  const float c = glm::dot(w, cam.forward);
  if (!(c > 0.f)) return 0.f;
  return 1.f / (image_area(cam) * c * c * c);
}

bool camera_hit(const Camera& cam, const Vec3& p, CameraHit& ch) {
  if (!camera_is_pinhole(cam)) return false;
  const Vec3 d = p - cam.position;
  const float dist = glm::length(d);
  if (!(dist > 0.f)) return false;
  const Vec3 w = d / dist;
  const float z = glm::dot(w, cam.forward);
  if (!(z > 0.f)) return false;
  // The inverse of Camera::generate: the point's position on the image plane at distance 1.
  const float sx = glm::dot(w, cam.right) / z, sy = glm::dot(w, cam.upv) / z;
  ch.fx = (sx / cam.half_w + 1.f) * 0.5f * float(cam.width);
  ch.fy = (1.f - sy / cam.half_h) * 0.5f * float(cam.height);
  if (!(ch.fx >= 0.f && ch.fx < float(cam.width) && ch.fy >= 0.f && ch.fy < float(cam.height))) return false;
  const float We = 1.f / (image_area(cam) * z * z * z * z);
  ch.importance = We * z / (dist * dist);
  ch.wi = -w;
  ch.dist = dist;
  return std::isfinite(ch.importance);
}

float pdf(const Scene& scene, const Vertex* prev, const Vertex& v, const Vertex& next) {
  const Vec3 d = next.p - v.p;
  const float len = glm::length(d);
  if (!(len > 0.f)) return 0.f;
  const Vec3 wn = d / len;
  switch (v.kind) {
    case Vertex::Kind::kCamera: return to_area(camera_dir_pdf(scene.camera, wn), v, next);
    case Vertex::Kind::kLight: return light_dir_pdf_area(scene, v, next);
    case Vertex::Kind::kSurface: break;
  }
  const Vec3 wp = prev ? glm::normalize(prev->p - v.p) : v.wo;
  Vec3 wo_l, wi_l;
  if (!local_pair(v, wp, wn, wo_l, wi_l)) return 0.f;
  const float p = std::visit([&](const auto& b) { return b.pdf(wo_l, wi_l); }, v.bsdf);
  return to_area(p, v, next);
}

}  // namespace rendeq::bdpt
