// The MIS weight of one bidirectional strategy (bdpt_vertex.hpp, mis_weight).
//
// For a path x_0 .. x_k sampled by strategy (s, t), the balance heuristic weight is
// p_s / sum_i p_i, and p_i / p_s is a product of ratios pdf_rev / pdf_fwd of the vertices between
// the two connection points [Veach 1997, eq. 10.9-10.10]. Strategies that would have to hit a delta
// vertex (a point light, a mirror, the orthographic camera's direction) have p_i = 0 and are
// skipped; a delta density is stored as 0 and counts as 1 in the ratios [pbrt-v3, sec. 16.3.4].
#include "bdpt_vertex.hpp"

namespace rendeq::bdpt {

namespace {

float remap0(float f) { return f != 0.f ? f : 1.f; }

// What the densities and ratio_sum read of an endpoint (a camera or light vertex): swapped in for the
// vertex the s = 1 or t = 1 strategy sampled, instead of the whole Vertex (its BSDF, frame and
// throughput are not read for an endpoint).
struct Endpoint {
  Vertex::Kind kind;
  bool delta;
  Vec3 p, ng;
  std::int32_t light;
  float pdf_fwd, pdf_rev;
  static Endpoint of(const Vertex& v) { return {v.kind, v.delta, v.p, v.ng, v.light, v.pdf_fwd, v.pdf_rev}; }
  void put(Vertex& v) const {
    v.kind = kind, v.delta = delta, v.p = p, v.ng = ng, v.light = light, v.pdf_fwd = pdf_fwd, v.pdf_rev = pdf_rev;
  }
};

struct Saved {
  Vertex* v;
  float pdf_rev;
  bool delta;
};

// Sum over the other strategies of p_i / p_s, the vertices already set up for strategy (s, t).
float ratio_sum(const Scene& scene, const Vertex* light, int s, const Vertex* camera, int t) {
  float sum = 0.f, ri = 1.f;
  // The connection moved towards the camera: the camera subpath has i vertices, i = t-1 .. 1.
  for (int i = t - 1; i > 0; --i) {
    ri *= remap0(camera[i].pdf_rev) / remap0(camera[i].pdf_fwd);
    if (!camera[i].delta && !camera[i - 1].delta) sum += ri;
  }
  // ... or towards the light: the light subpath has i vertices, i = s-1 .. 0.
  ri = 1.f;
  for (int i = s - 1; i >= 0; --i) {
    ri *= remap0(light[i].pdf_rev) / remap0(light[i].pdf_fwd);
    const bool delta_before = i > 0 ? light[i - 1].delta : scene.lights[light[0].light].is_delta();
    if (!light[i].delta && !delta_before) sum += ri;
  }
  return sum;
}

}  // namespace

float mis_weight(const Scene& scene, Vertex* light, int s, Vertex* camera, int t, const Vertex& sampled,
                 const ConnectionPdfs& known) {
  if (s + t == 2) return 1.f;  // a light seen directly: only s = 0 renders it (no (1, 1) strategy)
  // The s = 1 and t = 1 strategies sampled their endpoint anew: put it in place.
  Vertex* replaced = s == 1 ? &light[0] : t == 1 ? &camera[0] : nullptr;
  Endpoint kept{};
  if (replaced) kept = Endpoint::of(*replaced), Endpoint::of(sampled).put(*replaced);
  Vertex* qs = s > 0 ? &light[s - 1] : nullptr;
  Vertex* pt = t > 0 ? &camera[t - 1] : nullptr;
  Vertex* qs_prev = s > 1 ? &light[s - 2] : nullptr;
  Vertex* pt_prev = t > 1 ? &camera[t - 2] : nullptr;
  Saved saved[4];
  int n = 0;
  for (Vertex* v : {pt, qs, pt_prev, qs_prev})
    if (v) saved[n++] = Saved{v, v->pdf_rev, v->delta};

  // The connection vertices are not delta (the connection reached them), and their reverse
  // densities, and those of their predecessors, are those of the other subpath continued.
  // A density the connection already evaluated (known, per solid angle) is only converted to area.
  const auto area = [&](float sa, const Vertex* prev, const Vertex& v, const Vertex& next) {
    return sa >= 0.f ? to_area(sa, v, next) : pdf(scene, prev, v, next);
  };
  float rev[4];
  rev[0] = pt ? (s > 0 ? area(known.qs_fwd, qs_prev, *qs, *pt) : light_origin_pdf(scene, pt->light)) : 0.f;
  rev[1] = pt_prev ? (s > 0 ? area(known.pt_rev, qs, *pt, *pt_prev) : light_dir_pdf_area(scene, *pt, *pt_prev)) : 0.f;
  rev[2] = qs ? area(known.pt_fwd, pt_prev, *pt, *qs) : 0.f;
  rev[3] = qs_prev ? area(known.qs_rev, pt, *qs, *qs_prev) : 0.f;
  if (pt) pt->pdf_rev = rev[0], pt->delta = false;
  if (pt_prev) pt_prev->pdf_rev = rev[1];
  if (qs) qs->pdf_rev = rev[2], qs->delta = false;
  if (qs_prev) qs_prev->pdf_rev = rev[3];

  const float sum = ratio_sum(scene, light, s, camera, t);

  for (int i = n - 1; i >= 0; --i) saved[i].v->pdf_rev = saved[i].pdf_rev, saved[i].v->delta = saved[i].delta;
  if (replaced) kept.put(*replaced);
  const float w = 1.f / (1.f + sum);
  return std::isfinite(w) ? w : 0.f;
}

}  // namespace rendeq::bdpt
