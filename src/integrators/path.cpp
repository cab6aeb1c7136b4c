// The path integrator: unbiased estimator of L_o = L_e + \int f_r L_i cos dw [Kajiya 1986], with
// next-event estimation, BSDF sampling and multiple importance sampling (power heuristic)
// [Veach 1997, ch. 9], Russian roulette on the path throughput [Arvo & Kirk 1990], organised as
// pbrt-v4's PathIntegrator::Li (sec. 13.4). Template parameters switch whole features off at
// compile time for the effect plan (docs/effects.md, "Effect plan").
#include "rendeq/integrators/render.hpp"
#include "rendeq/integrators/roulette.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/math/warp.hpp"
#include "rendeq/scene/footprint.hpp"
#include "rendeq/scene/intersect.hpp"
#include "rendeq/scene/texcoord.hpp"
#include "rendeq/scene/lights.hpp"

namespace rendeq {

namespace {

// Russian roulette from the second vertex on: survival probability kRouletteScale times the
// throughput, capped so that even albedo-1 surfaces end their paths; dividing by it keeps the
// estimator unbiased [pbrt-v4, sec. 13.4.4]. The first continuation ray is never cut, so direct
// lighting is not noisier. Survival = throughput (pbrt-v4's rule) cuts paths whose expected
// contribution is still worth their cost [Rath et al. 2022, "EARS: Efficiency-Aware Russian Roulette
// and Splitting", sec. 3]; the factor 2 was measured (docs/path-tracer.md, "Russian roulette").
// The rule is integrators/roulette.hpp's, shared with bdpt.
constexpr float kRouletteScale = 2.f;
constexpr int kRouletteStartVertex = 1;

// The shading frame of a hit (z the shading normal, x along the surface tangent dp/du). A BSDF
// without transmission sees it flipped to the side the ray arrives from (two-sided reflection); one
// with transmission sees the front face's frame, outside = +z, so wo.z < 0 means wo is inside
// (bsdf/dielectric.hpp).
struct ShadingPoint {
  Frame frame;
  Vec3 ng;  // geometric normal on the side of the frame's z (that of wo for a reflection-only BSDF)
  Vec3 wo_local;
  bool transmits = false;
};

inline bool make_shading_point(const SurfaceHit& hit, const Vec3& wo, bool transmits, ShadingPoint& sp) {
  float side = glm::dot(hit.ng, wo);
  if (!(side != 0.f)) return false;  // grazing exactly, or a degenerate (zero-normal) triangle
  float sign = transmits || side > 0.f ? 1.f : -1.f;
  sp.ng = sign * hit.ng;
  sp.frame = Frame::from_z_tangent(sign * hit.ns, hit.dpdu);
  sp.wo_local = sp.frame.to_local(wo);
  sp.transmits = transmits;
  // wo on the same side of the shading surface as of the geometric one (below the shading horizon
  // of a reflection-only BSDF: no reflection)
  return sp.wo_local.z * (sign * side) > 0.f;
}

// Whether a world direction w, of local z `wz`, lies on the same side of the geometric and of the
// shading surface, and on wo's side for a BSDF without transmission: otherwise light would leak
// through a surface whose shading normal is tilted (docs/robustness.md, "Shading normals").
inline bool consistent_side(const ShadingPoint& sp, const Vec3& w, float wz) {
  const float g = glm::dot(w, sp.ng);
  return sp.transmits ? g * wz > 0.f : g > 0.f && wz > 0.f;
}

// The BSDF times |cos| in the shading frame for a world direction wi, and with kPdf its pdf (for
// MIS), from one query (eval_pdf); directions failing consistent_side are rejected.
template <bool kPdf, class B>
inline BsdfEval eval_cos(const B& b, const ShadingPoint& sp, const Vec3& wi_world) {
  const Vec3 wi = sp.frame.to_local(wi_world);
  if (!consistent_side(sp, wi_world, wi.z)) return {};
  BsdfEval e = kPdf ? b.eval_pdf(sp.wo_local, wi) : BsdfEval{b.eval(sp.wo_local, wi), 0.f};
  e.f *= std::fabs(wi.z);
  return e;
}

// The throughput factor of the path after a BSDF sample, counting only the lobes that continue
// (docs/effects.md, "Effect plan"): f_c cos / p, with f_c the continuing lobes' terms of f (eval with
// the continuation's lobe mask) and p the mixture pdf that drew the direction, the one-sample
// estimate of the integral of f_c L_i cos [pbrt-v4, sec. 2.1.3]. Every lobe continuing, that is the
// sample's weight; none, zero; a delta lobe's weight is all or nothing.
template <class B>
inline Color continuation_weight(const B& b, unsigned flags, const Vec3& wo, const BsdfSample& bs,
                                 const BsdfContext& cont) {
  const unsigned kinds = flags & kAllLobes;
  if ((kinds & ~cont.lobes) == 0u) return bs.weight;
  if ((kinds & cont.lobes) == 0u) return Color(0.f);
  if (bs.is_delta()) return (cont.lobes & kSpecular) ? bs.weight : Color(0.f);
  return b.eval(wo, bs.wi, cont) * (std::fabs(bs.wi.z) / bs.pdf);
}

// One camera path, vertex by vertex. kNee: next-event estimation. kMis: weight NEE and BSDF-found
// emission by the power heuristic (without it, BSDF-found emission counts fully when !kNee and not
// at all when kNee). kShadows: trace shadow rays (otherwise every light is visible).
template <bool kNee, bool kMis, bool kShadows>
class PathTracer {
 public:
  PathTracer(const Scene& scene, const KernelParams& kp, PathCounters& counters)
      : scene_(scene), kp_(kp), counters_(counters), cont_{kp.continue_lobes | kReflection | kTransmission} {}

  // `traced`: the camera ray's first hit was traced beforehand, `first` (null: it missed).
  Color trace(std::uint64_t pixel, std::uint64_t sample, const Ray& camera_ray, bool traced = false,
              const SurfaceHit* first = nullptr) {
    ray_ = camera_ray;
    const SampleKey key(kp_.sampler, kp_.seed, pixel, sample);
    for (int depth = 0;; ++depth) {
      SurfaceHit hit;
      const bool found = depth == 0 && traced ? first && (hit = *first, true) : intersect(scene_, ray_, hit);
      if (!found) {
        add_environment(depth);
        break;
      }
      const Vec3 wo = -ray_.d;
      if (hit.light >= 0) add_emission(hit, wo, depth);
      if (kp_.debug_nan && counters_.nan_vertex < 0 && !is_finite(L_)) counters_.nan_vertex = depth;
      if (depth == kp_.max_depth) break;
      if (is_black(beta_)) break;  // sampled by a lobe that does not continue: traced for its emission only

      // A textured material's BRDF at the hit's texture coordinates (scene/texcoord.hpp); else its own.
      const Material& mat = scene_.materials[hit.material];
      Bsdf textured;
      const Bsdf& bsdf = mat.textures ? (textured = textured_bsdf(*mat.textures, hit, depth)) : mat.bsdf;
      const bool transmits = std::visit([](const auto& b) { return (b.flags() & kTransmission) != 0u; }, bsdf);
      ShadingPoint sp;
      if (!make_shading_point(hit, wo, transmits, sp)) break;
      BounceSampler rng(key, std::uint32_t(depth));
      const bool goes_on = std::visit([&](const auto& b) { return scatter(b, hit, sp, rng); }, bsdf);
      if (kp_.debug_nan && counters_.nan_vertex < 0 && (!is_finite(L_) || !is_finite(beta_) || !is_finite(beta_le_)))
        counters_.nan_vertex = depth;
      if (!goes_on || is_black(beta_le_)) break;
      if (depth >= kRouletteStartVertex && !survives_roulette(rng)) break;
      ++counters_.extension_rays;
    }
    return L_;
  }

 private:
  // The MIS weight of emission found by BSDF sampling, against the light sampling that could have
  // found it [Veach 1997, sec. 9.2.4].
  template <class F> float hit_weight(int depth, F&& light_pdf) const {
    if (depth == 0 || specular_bounce_) return 1.f;
    if constexpr (!kNee) return 1.f;
    else if constexpr (!kMis) return 0.f;
    else return warp::power_heuristic(prev_bsdf_pdf_, light_pdf());
  }
  // The BRDF at the hit's texture coordinates: trilinear over the camera ray's footprint at the first hit
  // when the render asks for it (docs/textures.md, "Mip-mapping"), bilinear elsewhere.
  Bsdf textured_bsdf(const MaterialTextures& t, const SurfaceHit& hit, int depth) const {
    const Vec2 st = hit_st(scene_, hit);
    if (depth > 0 || !kp_.texture_footprint) return t.at(st);
    const TexFootprint fp = camera_footprint(scene_, hit, ray_, st);
    return t.at(st, &fp);
  }
  void add_environment(int depth) {
    if (scene_.environment < 0) return;
    const Color Le = environment_radiance(scene_, ray_.d);
    if (is_black(Le)) return;
    const float w = hit_weight(depth, [&] {
      return scene_.light_pmf(scene_.environment) * light_pdf(scene_, scene_.environment, prev_p_, ray_.d, kInf, Vec3(0.f));
    });
    L_ += beta_le_ * Le * w;
  }
  void add_emission(const SurfaceHit& hit, const Vec3& wo, int depth) {
    const Color Le = area_emission(scene_.lights[hit.light], hit.ng, wo);
    if (is_black(Le)) return;
    const float w = hit_weight(depth, [&] {
      return scene_.light_pmf(hit.light) * light_pdf(scene_, hit.light, prev_p_, ray_.d, hit.t, hit.ng);
    });
    L_ += beta_le_ * Le * w;
  }

  // NEE, then BSDF sampling of the continuation; false when the path ends here.
  template <class B> bool scatter(const B& b, const SurfaceHit& hit, const ShadingPoint& sp, BounceSampler& rng) {
    const BsdfFlags flags = b.flags();
    if (flags == kNone) return false;
    if constexpr (kNee)
      if (flags & (kDiffuse | kGlossy)) next_event(b, hit, sp, rng);
    const float u_lobe = reads_lobe_number<B>() ? rng.get(kDimLobe) : 0.f;
    const BsdfSample bs = b.sample(sp.wo_local, u_lobe, rng.get2(kDimBsdfU));
    if (!bs) return false;
    const Vec3 wi = sp.frame.to_world(bs.wi);
    if (!consistent_side(sp, wi, bs.wi.z)) return false;  // would leave through the geometric surface
    beta_le_ = beta_ * bs.weight;
    beta_ *= continuation_weight(b, flags, sp.wo_local, bs, cont_);
    specular_bounce_ = bs.is_delta();
    // Russian roulette sees the throughput without the radiance scaling of refraction: inside glass
    // beta carries the 1/eta^2 that leaving it undoes, and cutting on that would end paths that still
    // carry their whole expected value [pbrt-v4, sec. 13.4.4, PathIntegrator's etaScale].
    if constexpr (requires { b.relative_ior(); })
      if (bs.wi.z * sp.wo_local.z < 0.f) {
        const float e = float(b.relative_ior()), etap = sp.wo_local.z > 0.f ? e : 1.f / e;
        eta_scale_ *= etap * etap;
      }
    prev_bsdf_pdf_ = bs.pdf;
    prev_p_ = hit.p;
    ray_ = Ray{offset_ray_origin(hit.p, hit.p_err, sp.ng, wi), wi, kInf};
    return true;
  }

  // Next-event estimation: one light chosen by power (none to choose with one light, and no number
  // drawn), sampled from this point, weighted against BSDF sampling by the power heuristic.
  template <class B> void next_event(const B& b, const SurfaceHit& hit, const ShadingPoint& sp, BounceSampler& rng) {
    const int li = scene_.lights.size() == 1 ? 0 : scene_.pick_light(rng.get(kDimLightPick));
    LightSample ls;
    if (!sample_light(scene_, li, hit.p, rng.get2(kDimLightU), ls)) return;
    const BsdfEval fe = eval_cos<kMis>(b, sp, ls.wi);
    if (is_black(fe.f) || !visible(hit, sp, ls)) return;
    const float pmf = scene_.light_pmf(li);
    float w = 1.f;
    if constexpr (kMis)
      if (!ls.delta) w = warp::power_heuristic(pmf * ls.pdf, fe.pdf);
    L_ += beta_ * fe.f * ls.Li * (w / (pmf * ls.pdf));
  }
  bool visible(const SurfaceHit& hit, const ShadingPoint& sp, const LightSample& ls) {
    if constexpr (!kShadows) return true;
    ++counters_.shadow_rays;
    const Vec3 o = offset_ray_origin(hit.p, hit.p_err, sp.ng, ls.wi);
    if (ls.infinite) return !occluded(scene_, o, ls.wi, kInf);
    const Vec3 pl = ls.delta ? ls.p : offset_ray_origin(ls.p, ls.p_err, ls.n, -ls.wi);
    return !occluded(scene_, o, pl - o, 1.f - kShadowEpsilon);
  }

  // From beta_le, not beta: a ray traced only for its emission (beta 0) must survive too.
  bool survives_roulette(BounceSampler& rng) {
    const float q = roulette_survival(max_component(beta_le_) * eta_scale_, kRouletteScale);
    if (!(rng.get(kDimRoulette) < q)) return false;
    beta_ /= q;
    beta_le_ /= q;
    return true;
  }

  const Scene& scene_;
  const KernelParams& kp_;
  PathCounters& counters_;
  const BsdfContext cont_;  // the lobes the path continues by (both sides): the continuation's eval mask
  // beta: the throughput to the current vertex (its NEE and its continuation); beta_le: that of the
  // emission the current ray finds, more than beta when only some lobes continue (docs/effects.md, "Effect plan").
  Color L_{0.f}, beta_{1.f}, beta_le_{1.f};
  Ray ray_{};
  bool specular_bounce_ = false;
  float prev_bsdf_pdf_ = 0.f;
  float eta_scale_ = 1.f;  // the product of eta_p^2 over the refractions so far (survives_roulette)
  Vec3 prev_p_{0.f};
};

template <bool kNee, bool kMis, bool kShadows>
Color trace(const Scene& scene, const KernelParams& kp, std::uint64_t pixel, std::uint64_t sample,
            const Ray& camera_ray, PathCounters& counters) {
  return PathTracer<kNee, kMis, kShadows>(scene, kp, counters).trace(pixel, sample, camera_ray);
}

template <bool kNee, bool kMis, bool kShadows>
Color trace_from(const Scene& scene, const KernelParams& kp, std::uint64_t pixel, std::uint64_t sample,
                 const Ray& camera_ray, const SurfaceHit* first, PathCounters& counters) {
  return PathTracer<kNee, kMis, kShadows>(scene, kp, counters).trace(pixel, sample, camera_ray, true, first);
}

}  // namespace

FirstHitKernel select_first_hit_kernel(bool nee, bool mis, bool shadows) {
  static constexpr FirstHitKernel table[8] = {
      trace_from<false, false, false>, trace_from<false, false, true>, trace_from<false, true, false>,
      trace_from<false, true, true>,   trace_from<true, false, false>,  trace_from<true, false, true>,
      trace_from<true, true, false>,   trace_from<true, true, true>};
  return table[(nee ? 4 : 0) | (mis && nee ? 2 : 0) | (shadows ? 1 : 0)];
}

PathKernel select_path_kernel(bool nee, bool mis, bool shadows) {
  static constexpr PathKernel table[8] = {
      trace<false, false, false>, trace<false, false, true>, trace<false, true, false>, trace<false, true, true>,
      trace<true, false, false>,  trace<true, false, true>,  trace<true, true, false>,  trace<true, true, true>};
  return table[(nee ? 4 : 0) | (mis && nee ? 2 : 0) | (shadows ? 1 : 0)];
}

}  // namespace rendeq
