// Bidirectional path tracing [Veach & Guibas 1995; Veach 1997, ch. 10], organised as pbrt-v3's
// BDPTIntegrator (sec. 16.3): a camera and a light subpath per sample, every connection (s, t) of
// their prefixes weighted by the balance heuristic (bdpt_mis.cpp), light-tracing connections to the
// camera (t = 1) splatted into the film's exact sums (film/splat.hpp). docs/bdpt.md describes it.
#include "rendeq/integrators/bdpt.hpp"
#include <stdexcept>
#include <variant>
#include <vector>
#include "bdpt_walk.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/math/warp.hpp"
#include "rendeq/scene/alpha.hpp"
#include "rendeq/scene/lights.hpp"

namespace rendeq {

namespace bdpt {
namespace {

// Balance heuristic for two strategies [Veach 1997, eq. 9.10].
float balance(float pa, float pb) { return pa + pb > 0.f ? pa / (pa + pb) : 0.f; }

// Whether the segment between two vertices is free (each end offset out of its surface's error box).
bool unoccluded(const Scene& scene, const Vertex& a, const Vertex& b, PathCounters& counters) {
  ++counters.shadow_rays;
  const Vec3 d = b.p - a.p;
  const Vec3 oa = a.on_surface() ? offset_ray_origin(a.p, a.p_err, a.ng, d) : a.p;
  const Vec3 ob = b.on_surface() ? offset_ray_origin(b.p, b.p_err, b.ng, -d) : b.p;
  return !occluded(scene, oa, ob - oa, 1.f - kShadowEpsilon);
}

class Connector {
 public:
  Connector(const WalkContext& c, Vertex* light, int nl, Vertex* camera, int nc)
      : c_(c), scene_(c.scene), light_(light), nl_(nl), camera_(camera), nc_(nc) {}

  // s = 0: the camera subpath's last vertex lies on a light.
  Color emitted(int t) {
    const Vertex& pt = camera_[t - 1];
    if (pt.kind != Vertex::Kind::kSurface || pt.light < 0) return Color(0.f);
    const Color Le = area_emission(scene_.lights[pt.light], pt.ng_front, pt.wo);
    if (is_black(Le)) return Color(0.f);
    return pt.beta * Le * weight(0, t, Vertex{});
  }

  // s = 1: a light sampled from the camera subpath's last vertex (next-event estimation).
  Color next_event(int t) {
    const Vertex& pt = camera_[t - 1];
    if (pt.kind != Vertex::Kind::kSurface || !pt.connectible()) return Color(0.f);
    const BounceSampler rng(c_.kp.sampler, c_.kp.seed, c_.pixel, c_.sample, std::uint32_t(t - 2));
    const int li = scene_.lights.size() == 1 ? 0 : scene_.pick_light(rng.get(kDimLightPick));
    LightSample ls;
    if (!sample_light(scene_, li, pt.p, rng.get2(kDimLightU), ls)) return Color(0.f);
    const SurfaceEval e = surface_eval(pt, ls.wi, TransportMode::kRadiance);
    if (is_black(e.f)) return Color(0.f);
    const float pmf = scene_.light_pmf(li);
    const Color L = pt.beta * e.f * (std::fabs(glm::dot(ls.wi, pt.frame.z)) / (pmf * ls.pdf)) * ls.Li;
    if (ls.infinite) {
      ++c_.counters.shadow_rays;
      if (occluded(scene_, offset_ray_origin(pt.p, pt.p_err, pt.ng, ls.wi), ls.wi, kInf)) return Color(0.f);
      // Directional: the only strategy; environment: against the escaping BSDF sample (s = 0).
      return ls.delta || !c_.kp.bdpt_strategy.all() ? L : L * balance(pmf * ls.pdf, e.pdf_fwd);
    }
    Vertex q;
    q.kind = Vertex::Kind::kLight;
    q.p = ls.p, q.p_err = ls.p_err, q.ng = ls.delta ? Vec3(0.f) : ls.n;
    q.light = li;
    q.pdf_fwd = light_origin_pdf(scene_, li);
    if (!unoccluded(scene_, pt, q, c_.counters)) return Color(0.f);
    return L * weight(1, t, q, ConnectionPdfs{e.pdf_fwd, e.pdf_rev, -1.f, -1.f});
  }

  // s >= 2, t >= 2: the two subpaths' last vertices joined by a segment.
  Color join(int s, int t) {
    const Vertex &qs = light_[s - 1], &pt = camera_[t - 1];
    if (!qs.connectible() || !pt.connectible()) return Color(0.f);
    const Vec3 d = qs.p - pt.p;
    const float d2 = glm::dot(d, d);
    if (!(d2 > 0.f)) return Color(0.f);
    const Vec3 w = d / std::sqrt(d2);
    const SurfaceEval ep = surface_eval(pt, w, TransportMode::kRadiance);
    if (is_black(ep.f)) return Color(0.f);
    const SurfaceEval eq = surface_eval(qs, -w, TransportMode::kImportance);
    const Color f = ep.f * eq.f;
    if (is_black(f)) return Color(0.f);
    // The geometry term |cos_pt| |cos_qs| / d^2 [Veach 1997, eq. 8.3], shading cosines as pbrt-v3's G.
    const float cos_qs = c_.kp.bdpt_broken == BdptBroken::kNoConnectionCosine ? 1.f : std::fabs(glm::dot(w, qs.frame.z));
    const float G = std::fabs(glm::dot(w, pt.frame.z)) * cos_qs / d2;
    const Color L = qs.beta * f * pt.beta * G;
    if (is_black(L) || !is_finite(L) || !unoccluded(scene_, pt, qs, c_.counters)) return Color(0.f);
    return L * weight(s, t, Vertex{}, ConnectionPdfs{ep.pdf_fwd, ep.pdf_rev, eq.pdf_fwd, eq.pdf_rev});
  }

  // t = 1: the light subpath's last vertex seen by the camera; returns the splat and its pixel.
  // `alone`: light tracing only (weight 1), where s = 1, the light itself seen, is a strategy too.
  Color to_camera(int s, std::size_t& pixel, bool alone = false) {
    const Vertex& qs = light_[s - 1];
    if (!qs.connectible() || (qs.kind != Vertex::Kind::kSurface && !alone)) return Color(0.f);
    const Camera& cam = scene_.camera;
    CameraHit ch;
    if (!camera_hit(cam, qs.p, ch)) return Color(0.f);
    Color f(1.f);  // a point light's vertex: beta is already I / p
    ConnectionPdfs known;
    if (qs.kind == Vertex::Kind::kSurface) {
      const SurfaceEval e = surface_eval(qs, ch.wi, TransportMode::kImportance);
      f = e.f, known.qs_fwd = e.pdf_fwd, known.qs_rev = e.pdf_rev;
    }
    else if (qs.on_surface() && is_black(area_emission(scene_.lights[qs.light], qs.ng, ch.wi))) return Color(0.f);
    if (is_black(f)) return Color(0.f);
    if (c_.kp.bdpt_broken == BdptBroken::kNoCameraJacobian) ch.importance *= ch.dist * ch.dist / std::fabs(glm::dot(ch.wi, cam.forward));
    const float cos_q = qs.kind == Vertex::Kind::kSurface ? glm::dot(ch.wi, qs.frame.z) : qs.on_surface() ? glm::dot(ch.wi, qs.ng) : 1.f;
    const Color L = qs.beta * f * (std::fabs(cos_q) * ch.importance);
    Vertex cv;
    cv.kind = Vertex::Kind::kCamera;
    cv.p = cam.position;
    cv.pdf_fwd = 1.f;
    if (is_black(L) || !unoccluded(scene_, qs, cv, c_.counters)) return Color(0.f);
    const int x = std::min(int(ch.fx), cam.width - 1), y = std::min(int(ch.fy), cam.height - 1);
    pixel = std::size_t(y) * std::size_t(cam.width) + std::size_t(x);
    return alone ? L : L * weight(s, 1, cv, known);
  }

  // The environment seen by an escaping camera subpath, against NEE of the environment (s = 1).
  Color environment(const Escape& e) const {
    if (!e.escaped || scene_.environment < 0 || !c_.kp.bdpt_strategy.all()) return Color(0.f);
    const Color Le = environment_radiance(scene_, e.dir);
    float w = 1.f;
    if (nc_ > 1 && e.pdf > 0.f)
      w = balance(e.pdf, scene_.light_pmf(scene_.environment) * light_pdf(scene_, scene_.environment, Vec3(0.f), e.dir, kInf, Vec3(0.f)));
    return e.beta * Le * w;
  }

 private:
  // The strategy's MIS weight, or 1 when it is rendered alone (RenderSettings::bdpt_strategy).
  // `known`: the densities the connection evaluated with f (surface_eval), not evaluated again.
  float weight(int s, int t, const Vertex& sampled, const ConnectionPdfs& known = {}) {
    return c_.kp.bdpt_strategy.all() ? mis_weight(scene_, light_, s, camera_, t, sampled, known) : 1.f;
  }

  const WalkContext& c_;
  const Scene& scene_;
  Vertex* light_;
  int nl_;
  Vertex* camera_;
  int nc_;
};

// The subpaths' storage, one pair per thread, reused by every sample (memory per thread, not per pixel).
struct Storage {
  std::vector<Vertex> camera = std::vector<Vertex>(kMaxVertices), light = std::vector<Vertex>(kMaxVertices);
};

// Splitting [Arvo & Kirk 1990, sec. 4; Veach 1997, sec. 10.4.1 on sample allocation]: the emission
// seen directly or through delta bounces is sampled by the pixel jitter alone (the light's edge, its
// mirror image) and only the s = 0 strategy reaches it (weight 1), so kDirectRays more camera rays,
// a fraction of a bdpt sample's cost, estimate it with the sample's own; the mean of the 1 +
// kDirectRays estimates is unbiased. The extra rays of sample i are the points kDirectRays * (i / 2)
// + j of one Sobol sequence per replica (bounces from kDirectBounce0), so the pixel's N samples
// place (1 + kDirectRays) N stratified points (docs/bdpt.md, "The estimator").
constexpr int kDirectRays = 3;
constexpr std::uint32_t kDirectBounce0 = 2u << 20;
Color split_direct(const WalkContext& c, const Color& own) {
  const Camera& cam = c.scene.camera;
  const int x = int(c.pixel % std::uint64_t(cam.width)), y = int(c.pixel / std::uint64_t(cam.width));
  Color sum = own;
  for (int j = 0; j < kDirectRays; ++j) {
    const std::uint64_t sj = ((c.sample / kReplicas) * kDirectRays + std::uint64_t(j)) * kReplicas + c.sample % kReplicas;
    const BounceSampler film(c.kp.sampler, c.kp.seed, c.pixel, sj, kDirectBounce0);
    const Vec2 u = film.get2(kDimFilmX);
    sum += delta_chain_emission(c, cam.generate(float(x) + u.x, float(y) + u.y), sj, kDirectBounce0 + 1u);
  }
  return sum / float(c.kp.bdpt_broken == BdptBroken::kSplitMean ? kDirectRays : 1 + kDirectRays);
}

// The same splitting one vertex on [Arvo & Kirk 1990]: a path camera, delta bounces (one or more), a
// vertex X that is not delta, delta bounces (one or more), an emitter (the light's image in a mirror,
// seen in a mirror) has every edge at a delta vertex, so only s = 0 samples it (MIS weight 1): a
// caustic seen through a mirror, the box with spheres' worst noise. At each camera vertex X with
// only delta vertices before it (j >= 2) whose BSDF has a lobe that is not delta, kCausticProbes more
// BSDF samples of X follow delta bounces and add the emission they find after the first; that term of
// the sample is the mean of its own estimate (the camera subpath's, nonzero only at the first vertex
// X it sampled with a lobe that is not delta) and the probes'. Each is unbiased, so the mean is. The
// probes of sample i are the points kCausticProbes * (i / 2) + q of one Sobol sequence per replica
// and vertex (bounces from kProbeBounce0 + 1024 j).
constexpr int kCausticProbes = 8;
constexpr std::uint32_t kProbeBounce0 = 3u << 20;
bool has_smooth_lobe(const Vertex& v) {
  return (std::visit([](const auto& b) { return unsigned(b.flags()); }, v.bsdf) & (kDiffuse | kGlossy)) != 0u;
}
Color split_caustic(const WalkContext& c, const Vertex* camera, int nc, int chain, const Color& own) {
  Color sum = own;
  for (int j = 2; j <= std::min(chain, nc - 1); ++j) {
    if (!has_smooth_lobe(camera[j])) continue;
    for (int q = 0; q < kCausticProbes; ++q) {
      const std::uint64_t sq = ((c.sample / kReplicas) * kCausticProbes + std::uint64_t(q)) * kReplicas + c.sample % kReplicas;
      sum += caustic_probe(c, camera[j], j, sq, kProbeBounce0 + (std::uint32_t(j) << 10));
    }
  }
  return sum / float(c.kp.bdpt_broken == BdptBroken::kSplitMean ? kCausticProbes : 1 + kCausticProbes);
}

bool valid(const Color& c) { return is_finite(c) && c.x >= 0.f && c.y >= 0.f && c.z >= 0.f; }

}  // namespace
}  // namespace bdpt

std::size_t bdpt_bytes_per_thread() { return 2 * bdpt::kMaxVertices * sizeof(bdpt::Vertex); }

std::vector<std::string> integrator_warnings(const Scene& scene, IntegratorKind k) {
  std::vector<std::string> w;
  const std::vector<bool> used = used_materials(scene);
  if (k == IntegratorKind::kLocal)
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
      const Material& m = scene.materials[i];
      if (!used[i]) continue;
      const unsigned flags = std::visit([](const auto& b) { return unsigned(b.flags()); }, m.bsdf);
      if (flags & kTransmission)
        w.push_back(scene.path + ": material '" + m.name + "' (" + std::string(bsdf_name(m.bsdf)) + ") transmits: " +
                    "the local models have no transmission and light it as its Fresnel reflection at normal " +
                    "incidence only (docs/local-models.md, \"The lighting models\")");
      if (const std::string loss = bsdf_local_model_loss(m.bsdf); !loss.empty())
        w.push_back(scene.path + ": material '" + m.name + "' (" + std::string(bsdf_name(m.bsdf)) + ") " + loss +
                    " (docs/local-models.md, \"The lighting models\")");
    }
  if (k == IntegratorKind::kLocal)
    for (const Sphere& sp : scene.spheres)
      if (const Material& m = scene.materials[sp.material]; m.alpha && m.alpha->needs_uv()) {
        w.push_back(scene.path + ": material '" + m.name + "' has an alpha texture on a sphere: the local models " +
                    "read it only with --shading phong and no --tessellation (a tessellated sphere has no texture " +
                    "coordinates: its mask is read at (0, 0); docs/textures.md, \"Alpha masks\")");
        break;
      }
  if (k != IntegratorKind::kLightTrace) return w;
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    if (!used[i]) continue;
    const unsigned flags = std::visit([](const auto& b) { return unsigned(b.flags()); }, m.bsdf);
    if (flags & kSpecular)
      w.push_back(scene.path + ": material '" + m.name + "' has a delta BSDF: --integrator lighttrace renders it " +
                  "black where the camera sees it (no light path connects to it; docs/bdpt.md, \"Light tracing\")");
  }
  return w;
}

namespace {
// Light tracing reaches the camera by t = 1 connections only: a pinhole camera, and lights that
// light subpaths start from (docs/bdpt.md, "Light tracing").
void check_light_traceable(const Scene& scene) {
  if (scene.camera.type != Camera::Type::kPinhole)
    throw std::invalid_argument(scene.path + ": --integrator lighttrace needs a pinhole camera (an orthographic "
                                "camera's direction is a delta that no light path can hit)");
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light::Type t = scene.lights[i].type;
    if (t == Light::Type::kDirectional || t == Light::Type::kEnvironment)
      throw std::invalid_argument(scene.path + ": light " + std::to_string(i) + " is " +
                                  (t == Light::Type::kDirectional ? "directional" : "the environment") +
                                  ": --integrator lighttrace starts paths on point and area lights only");
  }
}

}  // namespace

void check_bdpt_settings(const Scene& scene, const RenderSettings& st) {
  const std::string name = std::string("render(): --integrator ") + enum_name(st.integrator);
  if (st.adaptive) throw std::invalid_argument(name + " does not do adaptive sampling");
  if (st.general_kernel || !st.effects.shadows || st.effects.continue_lobes != EffectLimits{}.continue_lobes)
    throw std::invalid_argument(name + " renders every effect: no --effects or --kernel general");
  if (st.estimator != Estimator::kMis)
    throw std::invalid_argument(name + " weighs its own strategies: --estimator does not apply");
  if (st.integrator == IntegratorKind::kLightTrace) check_light_traceable(scene);
}

namespace {
// Light tracing [Veach 1997, sec. 10.2, the t = 1 strategies alone; Arvo 1986]: the light subpath's
// every vertex splatted to the camera with weight 1; the camera ray is not traced.
void light_trace(const bdpt::WalkContext& c, bdpt::Storage& st, std::uint64_t sample) {
  using namespace bdpt;
  const int depth = c.kp.max_depth;
  const int nl = light_subpath(c, st.light.data(), depth < 0 ? kMaxVertices : std::min(depth + 1, kMaxVertices));
  Connector con(c, st.light.data(), nl, st.camera.data(), 0);
  // A point light itself is not seen (as for camera rays, which never hit it): from s = 2 on.
  const int s0 = nl > 0 && c.scene.lights[st.light[0].light].is_delta() ? 2 : 1;
  for (int s = s0; s <= nl; ++s) {
    std::size_t px = 0;
    const Color splat = con.to_camera(s, px, true);
    if (is_black(splat)) continue;
    if (!valid(splat)) ++c.counters.dropped_splats;
    else c.counters.clamped_splats += c.kp.splats->add(px, splat, sample);
  }
}
}  // namespace

Color bdpt_kernel(const Scene& scene, const KernelParams& kp, std::uint64_t pixel, std::uint64_t sample,
                  const Ray& camera_ray, PathCounters& counters) {
  using namespace bdpt;
  thread_local Storage st;
  const WalkContext c{scene, kp, pixel, sample, counters};
  if (kp.light_only) {
    if (kp.splats && !scene.lights.empty()) light_trace(c, st, sample);
    return Color(0.f);
  }
  const int depth = kp.max_depth;
  const int max_cam = depth < 0 ? kMaxVertices : std::min(depth + 2, kMaxVertices);
  const int max_light = depth < 0 ? kMaxVertices : std::min(depth + 1, kMaxVertices);
  Escape escape;
  const int nc = camera_subpath(c, camera_ray, st.camera.data(), max_cam, escape);
  const int nl = scene.lights.empty() ? 0 : light_subpath(c, st.light.data(), max_light);
  Connector con(c, st.light.data(), nl, st.camera.data(), nc);
  // The emission seen directly or through delta bounces (camera[1 .. chain - 1] delta) goes to Ld,
  // averaged with that of kDirectRays more camera rays (split_direct); the rest to L.
  const int split = kp.bdpt_strategy.all() && (!kp.split_mask || kp.split_mask[pixel]) ? kDirectRays : 0;
  int chain = 1;
  while (chain < nc && st.camera[chain].delta) ++chain;
  // The caustic seen through delta bounces (split_caustic): the emission at camera[chain + 2 .. run],
  // after camera[chain] (not delta) and delta vertices only, goes to Lc (camera[1] delta: chain >= 2).
  int run = chain + 1;
  while (run < nc && st.camera[run].delta) ++run;
  const bool caustic = split > 0 && chain >= 2 && chain < nc;
  Color L(0.f), Ld(0.f), Lc(0.f);
  const auto term = [&](int m) -> Color& {  // the sum that the emission at camera[m] (m == nc: escaped) goes to
    if (split > 0 && m <= chain) return Ld;
    return caustic && m >= chain + 2 && m <= run ? Lc : L;
  };
  term(nc) += con.environment(escape);
  for (int t = 1; t <= nc; ++t) {
    for (int s = 0; s <= std::max(nl, 1); ++s) {
      const int d = s + t - 2;
      if ((s == 1 && t == 1) || d < 0 || (depth >= 0 && d > depth)) continue;
      if (!kp.bdpt_strategy.all() && (s != kp.bdpt_strategy.s || t != kp.bdpt_strategy.t)) continue;
      if (s == 0) {
        if (t >= 2) term(t - 1) += con.emitted(t);
      } else if (s == 1) {
        if (!scene.lights.empty()) L += con.next_event(t);
      } else if (s > nl) {
        continue;
      } else if (t == 1) {
        std::size_t px = 0;
        const Color splat = con.to_camera(s, px);
        if (is_black(splat) || !kp.splats) continue;
        if (!valid(splat)) ++counters.dropped_splats;
        else counters.clamped_splats += kp.splats->add(px, splat, sample);
      } else {
        L += con.join(s, t);
      }
    }
  }
  if (split > 0) L += split_direct(c, Ld) + (caustic ? split_caustic(c, st.camera.data(), nc, chain, Lc) : Lc);
  if (kp.debug_nan && counters.nan_vertex < 0 && !is_finite(L)) counters.nan_vertex = nc - 1;
  return L;
}

}  // namespace rendeq
