// Packets beyond camera rays (docs/speed.md, "Per-path cost"): the rays of a path's first two bounces
// on the scene's own RTCScene, grouped as the render would group them (8 neighbouring pixels of a row at
// one sample index), traced one by one (rtcIntersect1/rtcOccluded1) and as rtcIntersect8/rtcOccluded8
// packets with the incoherent and the coherent context flag; prints each rate and the ratios. Shadow
// rays go to a uniform point of the scene's first quad light; continuations are cosine-distributed
// about the geometric normal (Lambert's lobe). One thread; built on request (cmake --build B --target
// bounce_probe), never installed, not a test.
//
//   bounce_probe SCENE.json [non-robust]   (non-robust: Embree's scene flags without ROBUST)
#include <embree3/rtcore.h>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <vector>
#include <pcg_random.hpp>
#include "rendeq/scene/intersect.hpp"
#include "rendeq/scene/loader.hpp"
#include "rendeq/scene/scene.hpp"
using namespace rendeq;
using clk = std::chrono::steady_clock;
struct R { float o[3], d[3], tfar; bool valid; };
static float rnd(pcg32& g) { return (g() >> 8) * 0x1p-24f; }
static void fill1(RTCRayHit& rh, const R& r) {
  rh.ray.org_x = r.o[0]; rh.ray.org_y = r.o[1]; rh.ray.org_z = r.o[2]; rh.ray.dir_x = r.d[0]; rh.ray.dir_y = r.d[1]; rh.ray.dir_z = r.d[2];
  rh.ray.tnear = 0; rh.ray.tfar = r.tfar; rh.ray.time = 0; rh.ray.mask = ~0u; rh.ray.id = 0; rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID; rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID; }
static void fill8(RTCRayHit8& h, const R* rs) {
  for (int k = 0; k < 8; ++k) { const R& r = rs[k];
    h.ray.org_x[k] = r.o[0]; h.ray.org_y[k] = r.o[1]; h.ray.org_z[k] = r.o[2]; h.ray.dir_x[k] = r.d[0]; h.ray.dir_y[k] = r.d[1]; h.ray.dir_z[k] = r.d[2];
    h.ray.tnear[k] = 0; h.ray.tfar[k] = r.tfar; h.ray.time[k] = 0; h.ray.mask[k] = ~0u; h.ray.id[k] = 0; h.ray.flags[k] = 0;
    h.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID; h.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID; } }
struct Res { double t1, t8, t8c; };
// intersect: returns hits via one[]
static Res bench_isect(RTCScene s, const std::vector<R>& rays, std::vector<RTCRayHit>& one) {
  size_t n = rays.size(); Res best{1e9, 1e9, 1e9}; one.resize(n);
  std::vector<RTCRayHit8> pk(n / 8);
  for (int rep = 0; rep < 5; ++rep) {
    for (size_t i = 0; i < n; ++i) fill1(one[i], rays[i]);
    RTCIntersectContext c; rtcInitIntersectContext(&c);
    auto t0 = clk::now();
    for (size_t i = 0; i < n; ++i) if (rays[i].valid) rtcIntersect1(s, &c, &one[i]);
    auto t1 = clk::now();
    for (int coh = 0; coh < 2; ++coh) {
      for (size_t p = 0; p < n / 8; ++p) fill8(pk[p], &rays[p * 8]);
      RTCIntersectContext c8; rtcInitIntersectContext(&c8); c8.flags = coh ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
      auto t2 = clk::now();
      for (size_t p = 0; p < n / 8; ++p) { alignas(32) int v[8]; int any = 0; for (int k = 0; k < 8; ++k) { v[k] = rays[p*8+k].valid ? -1 : 0; any |= v[k]; }
        if (any) rtcIntersect8(v, s, &c8, &pk[p]); }
      auto t3 = clk::now();
      double dt = std::chrono::duration<double>(t3 - t2).count();
      if (coh) best.t8c = std::min(best.t8c, dt); else best.t8 = std::min(best.t8, dt);
    }
    best.t1 = std::min(best.t1, std::chrono::duration<double>(t1 - t0).count());
  }
  return best;
}
static Res bench_occl(RTCScene s, const std::vector<R>& rays) {
  size_t n = rays.size(); Res best{1e9, 1e9, 1e9};
  std::vector<RTCRay> one(n); std::vector<RTCRay8> pk(n / 8);
  for (int rep = 0; rep < 5; ++rep) {
    for (size_t i = 0; i < n; ++i) { RTCRayHit rh; fill1(rh, rays[i]); one[i] = rh.ray; }
    RTCIntersectContext c; rtcInitIntersectContext(&c);
    auto t0 = clk::now();
    for (size_t i = 0; i < n; ++i) if (rays[i].valid) rtcOccluded1(s, &c, &one[i]);
    auto t1 = clk::now();
    for (int coh = 0; coh < 2; ++coh) {
      for (size_t p = 0; p < n / 8; ++p) { RTCRayHit8 h; fill8(h, &rays[p * 8]); pk[p] = h.ray; }
      RTCIntersectContext c8; rtcInitIntersectContext(&c8); c8.flags = coh ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
      auto t2 = clk::now();
      for (size_t p = 0; p < n / 8; ++p) { alignas(32) int v[8]; int any = 0; for (int k = 0; k < 8; ++k) { v[k] = rays[p*8+k].valid ? -1 : 0; any |= v[k]; }
        if (any) rtcOccluded8(v, s, &c8, &pk[p]); }
      auto t3 = clk::now();
      double dt = std::chrono::duration<double>(t3 - t2).count();
      if (coh) best.t8c = std::min(best.t8c, dt); else best.t8 = std::min(best.t8, dt);
    }
    best.t1 = std::min(best.t1, std::chrono::duration<double>(t1 - t0).count());
  }
  return best;
}
static void next_rays(const std::vector<R>& in, const std::vector<RTCRayHit>& hits, pcg32& g, std::vector<R>& shadow, std::vector<R>& ext, const Light& L) {
  size_t n = in.size(); shadow.assign(n, R{}); ext.assign(n, R{});
  for (size_t i = 0; i < n; ++i) {
    const RTCRayHit& h = hits[i];
    if (!in[i].valid || h.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
    float p[3]; for (int a = 0; a < 3; ++a) p[a] = in[i].o[a] + h.ray.tfar * in[i].d[a];
    float N[3] = {h.hit.Ng_x, h.hit.Ng_y, h.hit.Ng_z}; float l = std::sqrt(N[0]*N[0]+N[1]*N[1]+N[2]*N[2]); for (float& x : N) x /= l;
    if (N[0]*in[i].d[0]+N[1]*in[i].d[1]+N[2]*in[i].d[2] > 0) for (float& x : N) x = -x;
    for (int a = 0; a < 3; ++a) p[a] += 1e-2f * N[a];
    const float a = rnd(g), b = rnd(g);
    const Vec3 lp = L.p + a * (L.p1 - L.p) + b * (L.p3 - L.p);
    float q[3] = {lp.x, lp.y, lp.z};
    R s; for (int a = 0; a < 3; ++a) { s.o[a] = p[a]; s.d[a] = q[a] - p[a]; } s.tfar = 0.999f; s.valid = true; shadow[i] = s;
    // cosine direction about N
    float u1 = rnd(g), u2 = rnd(g), r = std::sqrt(u1), ph = 6.2831853f * u2;
    float lx = r * std::cos(ph), ly2 = r * std::sin(ph), lz = std::sqrt(std::max(0.f, 1 - u1));
    float T[3]; if (std::fabs(N[0]) > 0.5f) { T[0] = N[1]; T[1] = -N[0]; T[2] = 0; } else { T[0] = 0; T[1] = N[2]; T[2] = -N[1]; }
    float tl = std::sqrt(T[0]*T[0]+T[1]*T[1]+T[2]*T[2]); for (float& x : T) x /= tl;
    float B[3] = {N[1]*T[2]-N[2]*T[1], N[2]*T[0]-N[0]*T[2], N[0]*T[1]-N[1]*T[0]};
    R e; for (int a = 0; a < 3; ++a) { e.o[a] = p[a]; e.d[a] = lx * T[a] + ly2 * B[a] + lz * N[a]; } e.tfar = 1e30f; e.valid = true; ext[i] = e;
  }
}
int main(int argc, char** argv) {
  if (argc < 2) { std::fprintf(stderr, "usage: bounce_probe SCENE.json [non-robust]\n"); return 2; }
  auto sc = load_scene(argv[1]);
  const Light* quad = nullptr;
  for (const Light& l : sc->lights) if (l.type == Light::Type::kQuad) { quad = &l; break; }
  if (!quad) { std::fprintf(stderr, "bounce_probe: %s has no quad light\n", argv[1]); return 2; }
  if (argc > 2) { rtcSetSceneFlags(sc->rtc(), RTC_SCENE_FLAG_NONE); rtcCommitScene(sc->rtc()); std::printf("non-robust\n"); }
  const Camera& cam = sc->camera; const int W = cam.width, H = cam.height, S = 4;
  pcg32 g(7); std::vector<R> cr;
  for (int s = 0; s < S; ++s) for (int y = 0; y < H; ++y) for (int x = 0; x < W; ++x) {
    Ray r = cam.generate(x + rnd(g), y + rnd(g)); R q; q.o[0]=r.o.x;q.o[1]=r.o.y;q.o[2]=r.o.z;q.d[0]=r.d.x;q.d[1]=r.d.y;q.d[2]=r.d.z;q.tfar=r.tmax;q.valid=true; cr.push_back(q); }
  std::vector<RTCRayHit> h0, h1, h2; std::vector<R> s1, e1, s2, e2;
  auto pr = [](const char* what, size_t n, Res r) { std::printf("%-22s %8zu rays: 1: %6.2f M/s  8 incoh: %6.2f M/s (%.2fx)  8 coh: %6.2f M/s (%.2fx)\n", what, n, n/r.t1/1e6, n/r.t8/1e6, r.t1/r.t8, n/r.t8c/1e6, r.t1/r.t8c); };
  size_t nv; auto cnt = [&](const std::vector<R>& v) { nv = 0; for (auto& x : v) nv += x.valid; return nv; };
  pr("camera", cnt(cr), bench_isect(sc->rtc(), cr, h0));
  next_rays(cr, h0, g, s1, e1, *quad);
  pr("shadow bounce 1", cnt(s1), bench_occl(sc->rtc(), s1));
  pr("extension bounce 1", cnt(e1), bench_isect(sc->rtc(), e1, h1));
  next_rays(e1, h1, g, s2, e2, *quad);
  pr("shadow bounce 2", cnt(s2), bench_occl(sc->rtc(), s2));
  pr("extension bounce 2", cnt(e2), bench_isect(sc->rtc(), e2, h2));
}
