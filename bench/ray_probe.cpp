// The reference point of `scripts/bench.py rays` (docs/speed.md, "Ray-rate share"): Embree's raw
// single-ray traversal (rtcIntersect1, rtcOccluded1) for a render's own ray mix, nothing else, so that
// rendeq's rays/s can be read as a share of what pure traversal of the same rays reaches. Not installed,
// not a test; built on request: cmake --build build --target ray_probe.
//
//   ray_probe SCENE.json [--extension E] [--shadow S] [--spp N] [--threads T] [--seed K]
//
// What it does:
//  1. Loads the scene with rendeq's loader (rendeq_lib), so the RTCScene is the render's own: the same
//     geometry, build quality and scene flags (Scene::rtc()).
//  2. Untimed, generates path-like rays with the render's structure, in the render's order (16 x 16
//     tiles, pixels row by row inside a tile, the N samples of a pixel one after the other): a camera
//     ray through a uniform point of the pixel (rendeq's Camera::generate); at each hit that is not on a
//     light, a shadow ray to a point that rendeq's own sample_light draws on a light chosen by power
//     (origin and end offset as the path tracer does, tfar = 1 - kShadowEpsilon of the segment), skipped
//     where the light is below the surface; then a cosine-weighted diffuse extension ray about the
//     geometric normal (origin offset along it by offset_ray_origin), always after the first hit, after
//     that with a survival probability q. Hits are found with rendeq's intersect() (untimed).
//     q is set by bisection on a pilot of paths (common random numbers) so that the extension rays per
//     path equal --extension (the render's stats rays.extension / paths); a shadow ray is then cast with
//     probability (or, above 1, multiplicity) --shadow over the pilot's shadow rays per path, so that the
//     shadow rays per path match too. Without --extension / --shadow: q = 0.5 and one shadow ray per hit.
//  3. Stores them (RTCRayHit records, about 80 bytes a ray) and times only the traversal calls over them:
//     (a) all rays in path order (primary, shadow, extension, shadow, ...): the headline rays/s;
//     (b) the intersection rays alone, (c) the shadow rays alone, each in path order. Each pass runs
//     over a fresh copy of the stored rays (the copy untimed), with oneTBB's parallel_for over one chunk
//     per tile in a task_arena of --threads threads, after one untimed warm-up of (a).
//
// Where it differs from the render's rays: the directions are cosine-weighted about the geometric
// normal for every material (the render samples each BSDF about its shading normal: the same for
// Lambert surfaces, not for glossy or specular ones); path lengths follow one survival probability
// fitted to the render's mean, not the render's throughput-driven roulette (the same mean, another
// spread); a path ends at a light (the render continues from an emitter whose BSDF is not black);
// shadow rays go to the same light samples' distribution but are skipped only by the geometric test
// (the render also skips one whose BSDF value is zero); the random numbers are PCG32, not rendeq's Sobol
// points. Embree's calls and their RTCIntersectContext are exactly the render's (src/scene/scene.cpp).
//
// Prints one JSON object: paths, rays, intersect_rays, occlusion_rays, per-path counts, survival q,
// threads, seconds, rays_per_second, intersect_rays_per_second, occlusion_rays_per_second.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <pcg_random.hpp>
#include <string>
#include <vector>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include "rendeq/math/frame.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/math/warp.hpp"
#include "rendeq/scene/intersect.hpp"
#include "rendeq/scene/lights.hpp"
#include "rendeq/scene/loader.hpp"

using namespace rendeq;

namespace {

constexpr int kTile = 16;  // the render's tile (src/integrators/render_pass.cpp)
constexpr int kMaxDepth = 1000;

struct Options {
  std::string scene;
  double extension = -1.0, shadow = -1.0;
  int spp = 8, threads = 2;
  std::uint64_t seed = 1;
};

struct Counts {
  std::uint64_t paths = 0, extension = 0, shadow = 0;
};

RTCRayHit make_ray(const Vec3& o, const Vec3& d, float tfar, bool shadow) {
  RTCRayHit rh;
  std::memset(&rh, 0, sizeof rh);
  rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
  rh.ray.tnear = 0.f;
  rh.ray.tfar = tfar;
  rh.ray.mask = ~0u;
  rh.ray.id = shadow ? 1u : 0u;  // the kind, read by the timed loop
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

// One path from pixel (x, y), sample s: its rays appended to out (if not null), counted in c.
void trace_path(const Scene& sc, int x, int y, int s, float q, double shadow_mult, std::uint64_t seed,
                std::vector<RTCRayHit>* out, Counts& c) {
  const Camera& cam = sc.camera;
  pcg32 rng(mix64(seed ^ mix64((std::uint64_t(y) * cam.width + x) * 4096u + std::uint64_t(s))));
  auto u1 = [&] { return to_unit_float(rng()); };
  ++c.paths;
  Ray ray = cam.generate(float(x) + u1(), float(y) + u1());
  for (int depth = 0;; ++depth) {
    if (out) out->push_back(make_ray(ray.o, ray.d, ray.tmax, false));
    SurfaceHit hit;
    if (!intersect(sc, ray, hit) || hit.light >= 0 || depth == kMaxDepth) return;
    const Vec3 n = glm::dot(hit.ng, ray.d) < 0.f ? hit.ng : -hit.ng;
    // Shadow rays: floor(shadow_mult) of them, and one more with the fractional part's probability.
    int ns = int(shadow_mult);
    if (u1() < float(shadow_mult - ns)) ++ns;
    for (int k = 0; k < ns && !sc.lights.empty(); ++k) {
      const int li = sc.lights.size() == 1 ? 0 : sc.pick_light(u1());
      LightSample ls;
      const Vec2 u(u1(), u1());
      if (!sample_light(sc, li, hit.p, u, ls) || !(glm::dot(n, ls.wi) > 0.f)) continue;
      const Vec3 o = offset_ray_origin(hit.p, hit.p_err, hit.ng, ls.wi);
      ++c.shadow;
      if (!out) continue;
      if (ls.infinite) {
        out->push_back(make_ray(o, ls.wi, kInf, true));
      } else {
        const Vec3 pl = ls.delta ? ls.p : offset_ray_origin(ls.p, ls.p_err, ls.n, -ls.wi);
        out->push_back(make_ray(o, pl - o, 1.f - kShadowEpsilon, true));
      }
    }
    if (depth >= 1 && !(u1() < q)) return;  // roulette from the second vertex on, as the render
    const Vec3 d = Frame::from_z(n).to_world(warp::cosine_hemisphere(Vec2(u1(), u1())));
    ray = Ray{offset_ray_origin(hit.p, hit.p_err, hit.ng, d), glm::normalize(d)};
    ++c.extension;
  }
}

// Per-path counts of a pilot: every pixel, its first sample (the same paths as the stored rays' first).
Counts pilot(const Scene& sc, float q, double shadow_mult, std::uint64_t seed) {
  Counts c;
  for (int y = 0; y < sc.camera.height; ++y)
    for (int x = 0; x < sc.camera.width; ++x) trace_path(sc, x, y, 0, q, shadow_mult, seed, nullptr, c);
  return c;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Times the traversal of rays [begin[i], begin[i+1]) per chunk i, over a fresh copy of src.
double timed_pass(RTCScene scene, const std::vector<RTCRayHit>& src, const std::vector<std::size_t>& begin,
                  std::vector<RTCRayHit>& work, tbb::task_arena& arena) {
  work = src;  // untimed: the calls overwrite tfar and the hit
  const auto t0 = std::chrono::steady_clock::now();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, begin.size() - 1, 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        RTCIntersectContext ctx;
                        for (std::size_t c = r.begin(); c != r.end(); ++c) {
                          for (std::size_t i = begin[c]; i < begin[c + 1]; ++i) {
                            rtcInitIntersectContext(&ctx);
                            if (work[i].ray.id) rtcOccluded1(scene, &ctx, &work[i].ray);
                            else rtcIntersect1(scene, &ctx, &work[i]);
                          }
                        }
                      });
  });
  return seconds_since(t0);
}

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto val = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--extension" && (v = val())) o.extension = std::atof(v);
    else if (a == "--shadow" && (v = val())) o.shadow = std::atof(v);
    else if (a == "--spp" && (v = val())) o.spp = std::atoi(v);
    else if (a == "--threads" && (v = val())) o.threads = std::atoi(v);
    else if (a == "--seed" && (v = val())) o.seed = std::strtoull(v, nullptr, 10);
    else if (a[0] != '-' && o.scene.empty()) o.scene = a;
    else return false;
  }
  return !o.scene.empty() && o.spp > 0 && o.threads > 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse(argc, argv, opt)) {
    std::fprintf(stderr,
                 "usage: ray_probe SCENE.json [--extension E] [--shadow S] [--spp N] [--threads T] [--seed K]\n"
                 "  E, S: the render's extension and shadow rays per path (stats JSON rays / paths)\n");
    return 2;
  }
  std::unique_ptr<Scene> sc;
  try {
    sc = load_scene(opt.scene);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ray_probe: %s\n", e.what());
    return 1;
  }
  // The survival probability: bisection on the pilot's extension rays per path.
  float q = 0.5f;
  if (opt.extension >= 0.0) {
    float lo = 0.f, hi = 0.99f;
    for (int it = 0; it < 12; ++it) {
      q = 0.5f * (lo + hi);
      Counts c = pilot(*sc, q, 1.0, opt.seed);
      (double(c.extension) / double(c.paths) < opt.extension ? lo : hi) = q;
    }
    q = 0.5f * (lo + hi);
  }
  double shadow_mult = 1.0;
  if (opt.shadow >= 0.0) {
    Counts c = pilot(*sc, q, 1.0, opt.seed);
    const double per = double(c.shadow) / double(c.paths);
    shadow_mult = per > 0.0 ? opt.shadow / per : 0.0;
  }
  // The rays, in the render's order, one chunk per tile.
  const Camera& cam = sc->camera;
  const int W = cam.width, H = cam.height, tx = (W + kTile - 1) / kTile, ty = (H + kTile - 1) / kTile;
  std::vector<RTCRayHit> rays;
  rays.reserve(std::size_t(W) * H * opt.spp * 4);
  std::vector<std::size_t> begin{0};
  Counts c;
  for (int tile = 0; tile < tx * ty; ++tile) {
    const int x0 = (tile % tx) * kTile, y0 = (tile / tx) * kTile;
    for (int y = y0; y < std::min(y0 + kTile, H); ++y)
      for (int x = x0; x < std::min(x0 + kTile, W); ++x)
        for (int s = 0; s < opt.spp; ++s) trace_path(*sc, x, y, s, q, shadow_mult, opt.seed, &rays, c);
    begin.push_back(rays.size());
  }
  // The same rays split by kind, each kind still in path order (chunk bounds carried over).
  std::vector<RTCRayHit> isect, occl;
  std::vector<std::size_t> bi{0}, bo{0};
  for (std::size_t k = 0; k + 1 < begin.size(); ++k) {
    for (std::size_t i = begin[k]; i < begin[k + 1]; ++i) (rays[i].ray.id ? occl : isect).push_back(rays[i]);
    bi.push_back(isect.size()), bo.push_back(occl.size());
  }
  tbb::task_arena arena(opt.threads);
  std::vector<RTCRayHit> work;
  timed_pass(sc->rtc(), rays, begin, work, arena);  // warm-up
  const double t_all = timed_pass(sc->rtc(), rays, begin, work, arena);
  const double t_i = timed_pass(sc->rtc(), isect, bi, work, arena);
  const double t_o = timed_pass(sc->rtc(), occl, bo, work, arena);
  const double np = double(c.paths);
  std::printf(
      "{\"scene\": \"%s\", \"resolution\": [%d, %d], \"spp\": %d, \"threads\": %d, \"paths\": %llu, "
      "\"rays\": %zu, \"intersect_rays\": %zu, \"occlusion_rays\": %zu, "
      "\"per_path\": {\"primary\": 1.0, \"extension\": %.4f, \"shadow\": %.4f}, "
      "\"target_per_path\": {\"extension\": %.4f, \"shadow\": %.4f}, \"survival\": %.4f, "
      "\"seconds\": %.6f, \"rays_per_second\": %.1f, \"intersect_seconds\": %.6f, "
      "\"intersect_rays_per_second\": %.1f, \"occlusion_seconds\": %.6f, \"occlusion_rays_per_second\": %.1f}\n",
      opt.scene.c_str(), W, H, opt.spp, opt.threads, static_cast<unsigned long long>(c.paths), rays.size(),
      isect.size(), occl.size(), double(c.extension) / np, double(c.shadow) / np, opt.extension, opt.shadow,
      double(q), t_all, double(rays.size()) / t_all, t_i, double(isect.size()) / t_i, t_o,
      double(occl.size()) / t_o);
  return 0;
}
