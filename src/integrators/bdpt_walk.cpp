// Camera and light subpaths (bdpt_walk.hpp).
#include "bdpt_walk.hpp"
#include <variant>
#include "rendeq/integrators/roulette.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/math/warp.hpp"
#include "rendeq/scene/lights.hpp"
#include "rendeq/scene/texcoord.hpp"

namespace rendeq::bdpt {

namespace {

// Russian roulette from the second bounce (integrators/roulette.hpp): survival min(throughput, 0.95).
// The path tracer's scale 2 was measured here too: 19-25 % more CPU time for 0.83-0.95 of the MSE,
// no gain at equal time (docs/bdpt.md, "Measured: path against bdpt"): bdpt keeps 1.
constexpr float kRouletteScale = 1.f;
constexpr int kRouletteStartBounce = 1;

// The surface vertex of a hit reached along `ray`; false if the ray meets it edge-on.
// A BSDF with transmission keeps the front face's frame (bsdf/dielectric.hpp: wo.z < 0 is inside).
// Its BRDF: the one at the hit (bsdf_at, as the path tracer).
bool make_surface_vertex(const WalkContext& c, const SurfaceHit& hit, const Ray& ray, const Color& beta, Vertex& v) {
  const Vec3 wo = -ray.d;
  const float side = glm::dot(hit.ng, wo);
  if (!(side != 0.f)) return false;
  v = Vertex{};
  v.kind = Vertex::Kind::kSurface;
  v.bsdf = bsdf_at(c.scene, hit);
  const bool transmits = std::visit([](const auto& b) { return (b.flags() & kTransmission) != 0u; }, v.bsdf);
  const float sign = transmits || side > 0.f ? 1.f : -1.f;
  v.p = hit.p, v.p_err = hit.p_err;
  v.ng = sign * hit.ng, v.ng_front = hit.ng;
  v.wo = wo;
  v.transmits = transmits;
  v.frame = Frame::from_z_tangent(sign * hit.ns, hit.dpdu);
  v.beta = beta;
  v.material = hit.material;
  v.light = hit.light;
  return true;
}

// The BSDF sample that continues the walk at v; its world direction, scattering weight (with the
// shading-normal correction for importance, Veach 1997, eq. 5.19) and the forward and reverse
// solid-angle densities (0 for a delta lobe).
struct Scatter {
  Vec3 wi{0.f};
  Color weight{0.f};
  float pdf_fwd = 0.f, pdf_rev = 0.f;
  bool delta = false;
  float eta_scale = 1.f;  // radiance through a refraction: eta_p^2, which roulette undoes (random_walk)
};
bool scatter(const Vertex& v, TransportMode mode, const BounceSampler& rng, Scatter& sc) {
  const Vec3 wo_l = v.frame.to_local(v.wo);
  if (!(wo_l.z * glm::dot(v.wo, v.ng) > 0.f)) return false;  // wo below the shading horizon
  // The mode: a BTDF scales radiance by eta^2 and importance not [Veach 1997, sec. 5.2].
  const BsdfContext ctx{kAllFlags, mode};
  return std::visit(
      [&](const auto& b) {
        if (b.flags() == kNone) return false;
        const BsdfSample bs = b.sample(wo_l, rng.get(kDimLobe), rng.get2(kDimBsdfU), ctx);
        if (!bs) return false;
        sc.wi = v.frame.to_world(bs.wi);
        Vec3 o_l, i_l;
        if (!local_pair(v, v.wo, sc.wi, o_l, i_l)) return false;  // would leave through the geometric surface
        sc.weight = bs.weight;
        if (mode == TransportMode::kImportance) {
          const float den = std::fabs(glm::dot(v.wo, v.ng)) * std::fabs(bs.wi.z);
          if (!(den > 0.f)) return false;
          sc.weight *= std::fabs(wo_l.z) * std::fabs(glm::dot(sc.wi, v.ng)) / den;
        }
        if constexpr (requires { b.relative_ior(); })
          if (mode == TransportMode::kRadiance && bs.wi.z * wo_l.z < 0.f) {
            const float e = float(b.relative_ior()), etap = wo_l.z > 0.f ? e : 1.f / e;
            sc.eta_scale = etap * etap;
          }
        sc.delta = bs.is_delta();
        sc.pdf_fwd = sc.delta ? 0.f : bs.pdf;
        sc.pdf_rev = sc.delta ? 0.f : b.pdf(bs.wi, wo_l);
        return true;
      },
      v.bsdf);
}

}  // namespace

int random_walk(const WalkContext& c, Ray ray, Color beta, float pdf_dir, TransportMode mode, Vertex* path,
                int max_vertices, std::uint32_t bounce0, Escape* escape) {
  int n = 1;
  float pdf_fwd = pdf_dir;
  Color throughput(1.f);  // the scattering weights alone (beta without the endpoint's)
  // Roulette sees the throughput without the radiance scaling of refraction (1/eta^2 inside glass,
  // undone on leaving) [pbrt-v4, sec. 13.4.4, PathIntegrator's etaScale].
  float eta_scale = 1.f;
  for (int b = 0; n < max_vertices; ++b) {
    SurfaceHit hit;
    if (!intersect(c.scene, ray, hit)) {
      if (escape) *escape = Escape{true, ray.d, beta, pdf_fwd};
      break;
    }
    Vertex& v = path[n];
    Vertex& prev = path[n - 1];
    if (!make_surface_vertex(c, hit, ray, beta, v)) break;
    v.pdf_fwd = to_area(pdf_fwd, prev, v);
    if (++n >= max_vertices) break;
    const BounceSampler rng(c.kp.sampler, c.kp.seed, c.pixel, c.sample, bounce0 + std::uint32_t(b));
    Scatter sc;
    if (!scatter(v, mode, rng, sc)) break;
    v.delta = sc.delta;
    pdf_fwd = sc.pdf_fwd;
    prev.pdf_rev = to_area(sc.pdf_rev, v, prev);
    beta *= sc.weight;
    throughput *= sc.weight;
    eta_scale *= sc.eta_scale;
    if (b >= kRouletteStartBounce) {
      const float q = roulette_survival(max_component(throughput) * eta_scale, kRouletteScale);
      if (!(rng.get(kDimRoulette) < q)) break;
      beta /= q;
      throughput /= q;
    }
    if (is_black(beta)) break;
    ++c.counters.extension_rays;
    ray = Ray{offset_ray_origin(v.p, v.p_err, v.ng, sc.wi), sc.wi, kInf};
  }
  return n;
}

namespace {

// The emission along a chain of delta bounces from `ray`, whose first hit is path vertex `first`
// (path length first - 1); with count_first false the first hit's own emission is left out.
Color chain_emission(const WalkContext& c, Ray ray, Color beta, int first, bool count_first, std::uint64_t sample,
                     std::uint32_t bounce0) {
  const Scene& scene = c.scene;
  const int depth = c.kp.max_depth;
  Color L(0.f);
  for (int m = first, d = 0; m < kMaxVertices - 1; ++m, ++d) {
    const bool counts = count_first || m > first;
    SurfaceHit hit;
    if (!intersect(scene, ray, hit)) {
      if (counts && scene.environment >= 0) L += beta * environment_radiance(scene, ray.d);
      break;
    }
    if (counts && hit.light >= 0) L += beta * area_emission(scene.lights[hit.light], hit.ng, -ray.d);
    if (depth >= 0 && m - 1 >= depth) break;
    // A material with no delta lobe ends the chain, as its BSDF sample would (textured ones are
    // sampled: their lobes may vary over the surface); the same images, without the sample's cost.
    const Material& mat = scene.materials[hit.material];
    if (!mat.textures && !(std::visit([](const auto& b) { return unsigned(b.flags()); }, mat.bsdf) & kSpecular)) break;
    Vertex v;
    if (!make_surface_vertex(c, hit, ray, beta, v)) break;
    const BounceSampler rng(c.kp.sampler, c.kp.seed, c.pixel, sample, bounce0 + std::uint32_t(d));
    Scatter sc;
    if (!scatter(v, TransportMode::kRadiance, rng, sc) || !sc.delta) break;
    beta *= sc.weight;
    if (is_black(beta)) break;
    ++c.counters.extension_rays;
    ray = Ray{offset_ray_origin(v.p, v.p_err, v.ng, sc.wi), sc.wi, kInf};
  }
  return L;
}

}  // namespace

Color delta_chain_emission(const WalkContext& c, Ray ray, std::uint64_t sample, std::uint32_t bounce0) {
  return chain_emission(c, ray, Color(1.f), 1, true, sample, bounce0);
}

Color caustic_probe(const WalkContext& c, const Vertex& v, int index, std::uint64_t sample, std::uint32_t bounce0) {
  if (c.kp.max_depth >= 0 && index >= c.kp.max_depth) return Color(0.f);  // no room for a delta bounce
  const BounceSampler rng(c.kp.sampler, c.kp.seed, c.pixel, sample, bounce0);
  Scatter sc;
  if (!scatter(v, TransportMode::kRadiance, rng, sc) || sc.delta) return Color(0.f);
  const Color beta = v.beta * sc.weight;
  if (is_black(beta)) return Color(0.f);
  ++c.counters.extension_rays;
  return chain_emission(c, Ray{offset_ray_origin(v.p, v.p_err, v.ng, sc.wi), sc.wi, kInf}, beta, index + 1, false,
                        sample, bounce0 + 1u);
}

int camera_subpath(const WalkContext& c, const Ray& ray, Vertex* camera, int max_vertices, Escape& escape) {
  const Camera& cam = c.scene.camera;
  Vertex& v = camera[0];
  v = Vertex{};
  v.kind = Vertex::Kind::kCamera;
  v.p = ray.o;
  v.delta = !camera_is_pinhole(cam);
  v.beta = Color(1.f);  // We / pdf of the pixel's own camera ray
  v.pdf_fwd = 1.f;      // a point (pinhole) or a placeholder (orthographic, never a connection)
  escape = Escape{};
  return random_walk(c, ray, Color(1.f), camera_dir_pdf(cam, ray.d), TransportMode::kRadiance, camera, max_vertices,
                     0u, &escape);
}

namespace {

// A point on an area light, uniform by area (pdf 1 / area), with its front normal and error bound.
void sample_area_point(const Light& l, Vec2 u, Vec3& p, Vec3& err, Vec3& n) {
  if (l.type == Light::Type::kSphere) {
    n = warp::uniform_sphere(u);
    p = l.p + l.radius * n;
    err = interpolation_error(glm::abs(p), Vec3(0.f), Vec3(0.f));
    return;
  }
  n = l.n;
  float w0, w1, w2;
  const Vec3 *q1 = &l.p1, *q2 = &l.p2;
  if (l.type == Light::Type::kTriangle) {
    const Vec2 b = warp::uniform_triangle(u);
    w0 = b.x, w1 = b.y, w2 = 1.f - b.x - b.y;
  } else {  // quad: v0 + a e0 + b e1, on the mesh triangle that holds it (lights.cpp, sample_quad_light)
    const float a = u.x, bb = u.y;
    if (a >= bb) w0 = 1.f - a, w1 = a - bb, w2 = bb;
    else w0 = 1.f - bb, w1 = a, w2 = bb - a, q1 = &l.p2, q2 = &l.p3;
  }
  p = w0 * l.p + w1 * *q1 + w2 * *q2;
  err = interpolation_error(glm::abs(w0 * l.p), glm::abs(w1 * *q1), glm::abs(w2 * *q2));
}

}  // namespace

int light_subpath(const WalkContext& c, Vertex* light, int max_vertices) {
  if (max_vertices <= 0) return 0;
  const Scene& scene = c.scene;
  const BounceSampler rng(c.kp.sampler, c.kp.seed, c.pixel, c.sample, kLightBounce0);
  const int li = scene.lights.size() == 1 ? 0 : scene.pick_light(rng.get(kDimLightPick));
  const Light& l = scene.lights[li];
  if (l.type == Light::Type::kDirectional || l.type == Light::Type::kEnvironment) return 0;
  Vertex& v = light[0];
  v = Vertex{};
  v.kind = Vertex::Kind::kLight;
  v.light = li;
  v.pdf_fwd = light_origin_pdf(scene, li);
  if (!(v.pdf_fwd > 0.f)) return 0;
  Vec3 w;
  float cos_l = 1.f;
  if (l.type == Light::Type::kPoint) {
    v.p = l.p;
    w = warp::uniform_sphere(rng.get2(kDimBsdfU));
  } else {
    sample_area_point(l, rng.get2(kDimLightU), v.p, v.p_err, v.ng);
    // Cosine-weighted about the normal; a two-sided light picks its side with probability 1/2.
    const Vec3 n = l.two_sided && rng.get(kDimLobe) < 0.5f ? -v.ng : v.ng;
    w = Frame::from_z(n).to_world(warp::cosine_hemisphere(rng.get2(kDimBsdfU)));
    cos_l = std::fabs(glm::dot(w, v.ng));
  }
  const float pdf_dir = emit_dir_pdf(l, v.ng, w);
  const Color Le = l.type == Light::Type::kPoint ? l.value : area_emission(l, v.ng, w);
  if (!(pdf_dir > 0.f) || is_black(Le)) return 0;
  v.beta = Le / v.pdf_fwd;
  // Le cos / (p_pos p_dir) [Veach 1997, sec. 10.2; pbrt-v3, GenerateLightSubpath].
  const Color beta = Le * (cos_l / (v.pdf_fwd * pdf_dir));
  const Vec3 o = l.type == Light::Type::kPoint ? v.p : offset_ray_origin(v.p, v.p_err, v.ng, w);
  return random_walk(c, Ray{o, w, kInf}, beta, pdf_dir, TransportMode::kImportance, light, max_vertices,
                     kLightBounce0 + 1u, nullptr);
}

}  // namespace rendeq::bdpt
