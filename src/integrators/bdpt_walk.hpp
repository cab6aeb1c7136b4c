#pragma once
// The two subpaths of bidirectional path tracing: the camera subpath from the camera ray, the light
// subpath from a point and direction sampled on a light by power [Veach 1997, sec. 10.2; pbrt-v3,
// sec. 16.3.1-16.3.2, GenerateCameraSubpath, GenerateLightSubpath, RandomWalk].
//
// Random numbers: a camera-subpath vertex i >= 1 uses bounce i - 1 of the sample's BounceSampler,
// with the path tracer's slots (BSDF, roulette; the s = 1 connection takes the NEE slots), and the
// light subpath bounces kLightBounce0 + i (its origin: light pick, position, direction, side). So
// every number is a function of (seed, pixel, sample, bounce, slot) alone (docs/bdpt.md, "Random numbers").
#include "bdpt_vertex.hpp"

namespace rendeq::bdpt {

inline constexpr std::uint32_t kLightBounce0 = 1u << 20;
// The most vertices of a subpath: with no depth limit, paths longer than this are cut (a bias below
// kRouletteMaxSurvival^(kMaxVertices - 2), the roulette's survival, which the docs state).
inline constexpr int kMaxVertices = 256;

// Where a camera subpath left the scene (for the environment light).
struct Escape {
  bool escaped = false;
  Vec3 dir{0.f};
  Color beta{0.f};
  float pdf = 0.f;  // solid-angle density of the escaping direction (0: a delta lobe or the camera ray)
};

struct WalkContext {
  const Scene& scene;
  const KernelParams& kp;
  std::uint64_t pixel, sample;
  PathCounters& counters;
};

// Extends path[0] (set by the caller) by a random walk from `ray`, whose direction has solid-angle
// density pdf_dir; returns the number of vertices (at most max_vertices).
int random_walk(const WalkContext& c, Ray ray, Color beta, float pdf_dir, TransportMode mode, Vertex* path,
                int max_vertices, std::uint32_t bounce0, Escape* escape);

// The camera subpath of a camera ray (camera[0] is the camera).
int camera_subpath(const WalkContext& c, const Ray& ray, Vertex* camera, int max_vertices, Escape& escape);
// The emission a camera ray finds directly or through delta bounces only (area lights, the
// environment; at most --max-depth bounces), its random numbers those of `sample` from bounce0 on:
// paths that only the s = 0 strategy samples (MIS weight 1), split off by bdpt_kernel.
Color delta_chain_emission(const WalkContext& c, Ray ray, std::uint64_t sample, std::uint32_t bounce0);
// The emission that a BSDF sample of camera vertex v (path vertex `index`, not delta) finds through one
// or more delta bounces (not at the sample's first hit), its random numbers those of `sample` from
// bounce0 on: when every vertex before v is delta too, paths that only s = 0 samples (MIS weight 1),
// split off by bdpt_kernel (docs/bdpt.md, "The estimator"). Zero if the sample is a delta lobe.
Color caustic_probe(const WalkContext& c, const Vertex& v, int index, std::uint64_t sample, std::uint32_t bounce0);
// The light subpath (light[0] on the light); 0 vertices when the light picked is directional or the
// environment (those are reached by s <= 1 strategies only, docs/bdpt.md).
int light_subpath(const WalkContext& c, Vertex* light, int max_vertices);

}  // namespace rendeq::bdpt
