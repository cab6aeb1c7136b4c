#pragma once
// Bidirectional path tracing (docs/bdpt.md): the vertices of camera and light subpaths and the
// densities between them, after Veach 1997, ch. 10, and pbrt-v3, sec. 16.3 (Vertex, ConvertDensity,
// Pdf, PdfLight, PdfLightOrigin). Densities are per unit area (pdf_fwd: of this vertex as its own
// subpath sampled it; pdf_rev: as the other direction would have), 0 for a delta scattering.
#include <cstdint>
#include "rendeq/integrators/render.hpp"
#include "rendeq/math/frame.hpp"
#include "rendeq/scene/intersect.hpp"

namespace rendeq::bdpt {

struct Vertex {
  enum class Kind : std::uint8_t { kCamera, kLight, kSurface };
  Kind kind = Kind::kSurface;
  bool delta = false;  // surface: left by a delta lobe; camera: orthographic (a delta direction)
  bool transmits = false;  // surface: its BSDF transmits, so ng and frame are the front face's (not flipped to wo)
  Vec3 p{0.f}, p_err{0.f};
  Vec3 ng{0.f};  // surface: geometric normal on the side of wo (transmits: the front face's); light: emitting normal (0: point light)
  Vec3 ng_front{0.f};  // surface: the front-face normal (the emission side of an area light)
  Vec3 wo{0.f};  // surface: unit direction towards the previous vertex of its subpath
  Frame frame{};  // surface: shading frame flipped to the side of wo (transmits: the front face's, wo.z < 0 inside)
  Color beta{0.f};
  float pdf_fwd = 0.f, pdf_rev = 0.f;
  std::uint32_t material = 0;
  std::int32_t light = -1;  // surface: the emitter it lies on (or -1); light vertex: its light
  // surface: the BRDF at the hit, a textured material's at the hit's texture coordinates (bsdf_at,
  // scene/texcoord.hpp, the path tracer's own); every evaluation at the vertex uses it.
  Bsdf bsdf{};

  bool on_surface() const { return kind == Kind::kSurface || (kind == Kind::kLight && ng != Vec3(0.f)); }
  // A connection can end here: not a delta-lobe surface vertex.
  bool connectible() const { return kind != Kind::kSurface || !delta; }
};

// Solid-angle density at `from` towards `to` converted to area density at `to`: p cos_to / d^2
// [Veach 1997, eq. 8.10]; no cosine for a point (camera, point light).
float to_area(float pdf_solid_angle, const Vertex& from, const Vertex& to);

// The local directions of wo and wi at the surface vertex v, and whether its BSDF can scatter between
// them: each on the same side of the geometric and of the shading surface (no leak through a tilted
// shading normal; docs/robustness.md, "Shading normals"), both on wo's side unless it transmits.
// Inline: it is called at every scattering, connection and density (4.6 % of bdpt's instructions
// as a call; callgrind).
inline bool local_pair(const Vertex& v, const Vec3& wo, const Vec3& wi, Vec3& wo_l, Vec3& wi_l) {
  wo_l = v.frame.to_local(wo), wi_l = v.frame.to_local(wi);
  const float go = glm::dot(wo, v.ng), gi = glm::dot(wi, v.ng);
  if (v.transmits) return go * wo_l.z > 0.f && gi * wi_l.z > 0.f;
  return go > 0.f && gi > 0.f && wo_l.z > 0.f && wi_l.z > 0.f;
}

// f (no cosine) at a surface vertex from its wo to direction `wi`, zero across the geometric
// surface; for light subpaths (importance) with the shading-normal correction
// |wo.ns||wi.ng| / (|wo.ng||wi.ns|) [Veach 1997, sec. 5.3, eq. 5.19].
Color surface_f(const Scene& scene, const Vertex& v, const Vec3& wi, TransportMode mode);

// surface_f with the BSDF's solid-angle densities of the same direction pair, from one query
// (eval_pdf): pdf_fwd of sampling wi from v.wo, pdf_rev of sampling v.wo from wi; all zero where
// surface_f is. The MIS weight of a connection needs exactly these two at each surface end
// (ConnectionPdfs), so they are not evaluated again [pbrt-v3, sec. 16.3.4 recomputes them by Pdf].
struct SurfaceEval {
  Color f{0.f};
  float pdf_fwd = 0.f, pdf_rev = 0.f;
};
SurfaceEval surface_eval(const Vertex& v, const Vec3& wi, TransportMode mode);

// The densities a connection (s, t) already has from surface_eval at its surface ends, pt = camera[t-1]
// and qs = light[s-1]: towards the other end (fwd) and back towards their own subpath (rev), per unit
// solid angle; negative: not known, mis_weight evaluates it.
struct ConnectionPdfs {
  float pt_fwd = -1.f, pt_rev = -1.f, qs_fwd = -1.f, qs_rev = -1.f;
};

// The area density at `next` of sampling it from v, given the vertex `prev` before v (null for a
// camera or light endpoint): BSDF, camera or emission sampling [pbrt-v3, sec. 16.3.2, Vertex::Pdf].
float pdf(const Scene& scene, const Vertex* prev, const Vertex& v, const Vertex& next);

// Emission-direction density (solid angle) of light `li` at a point with front normal n towards w:
// cos/pi (two-sided: cos/(2 pi)) for area lights [pbrt-v4, sec. 12.5.1], 1/(4 pi) for a point light.
float emit_dir_pdf(const Light& l, const Vec3& n_front, const Vec3& w);
// The area density of the light subpath's origin at a point of light li: pmf / area (1 for a point).
float light_origin_pdf(const Scene& scene, int li);
// The emission of the vertex v (an emitter: light vertex or surface on a light) towards `to`, as area
// density at `to` [pbrt-v3, Vertex::PdfLight].
float light_dir_pdf_area(const Scene& scene, const Vertex& v, const Vertex& to);

// The pinhole camera's importance [pbrt-v3, sec. 16.1.1, PerspectiveCamera::We, image plane at
// distance 1, of area A]: We = 1 / (A cos^4), direction density 1 / (A cos^3). Orthographic cameras
// have a delta direction and no t = 1 connection.
struct CameraHit {
  float fx = 0.f, fy = 0.f;  // continuous film position
  float importance = 0.f;    // We cos / d^2: the camera's share of a connection to it [pbrt-v3, Sample_Wi]
  Vec3 wi{0.f};              // unit direction from the point to the camera
  float dist = 0.f;
};
bool camera_hit(const Camera& cam, const Vec3& p, CameraHit& ch);
float camera_dir_pdf(const Camera& cam, const Vec3& w);
bool camera_is_pinhole(const Camera& cam);

// The multiple-importance weight of strategy (s, t), s light and t camera vertices, by the balance
// heuristic over every strategy that could have sampled the same path [Veach 1997, sec. 10.2-10.3;
// pbrt-v3, sec. 16.3.4, MISWeight]. `sampled` is the vertex the s = 1 or t = 1 strategy sampled in
// place of light[0] or camera[0]. The vertices are changed while it runs and restored.
// `known`: the connection's densities already evaluated (the others are computed).
float mis_weight(const Scene& scene, Vertex* light, int s, Vertex* camera, int t, const Vertex& sampled,
                 const ConnectionPdfs& known = {});

}  // namespace rendeq::bdpt
