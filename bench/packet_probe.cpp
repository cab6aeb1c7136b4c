// Camera rays as Embree packets (docs/speed.md, "Camera-ray packets"): the 8 jittered samples of each
// pixel traced as one rtcIntersect8 packet (coherent context flag) against the same rays through
// rtcIntersect1, on the scene's own RTCScene (rendeq's loader), one thread; prints both rates and how
// many hits differ in t, u, v, primID or geomID (the render's determinism needs none to). Built on
// request (cmake --build B --target packet_probe), never installed, not a test.
//
//   packet_probe SCENE.json
#include <embree3/rtcore.h>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>
#include <pcg_random.hpp>
#include "rendeq/scene/intersect.hpp"
#include "rendeq/scene/loader.hpp"
using namespace rendeq;
int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: packet_probe SCENE.json\n");
    return 2;
  }
  auto sc = load_scene(argv[1]);
  const Camera& cam = sc->camera;
  const int W = cam.width, H = cam.height, S = 8;
  std::vector<Ray> rays;
  pcg32 rng(7);
  for (int y = 0; y < H; ++y) for (int x = 0; x < W; ++x) for (int s = 0; s < S; ++s)
    rays.push_back(cam.generate(x + (rng() >> 8) * 0x1p-24f, y + (rng() >> 8) * 0x1p-24f));
  const size_t n = rays.size();
  std::vector<RTCRayHit> one(n);
  auto fill = [&](RTCRayHit& rh, const Ray& r) {
    rh.ray.org_x = r.o.x, rh.ray.org_y = r.o.y, rh.ray.org_z = r.o.z; rh.ray.dir_x = r.d.x, rh.ray.dir_y = r.d.y, rh.ray.dir_z = r.d.z;
    rh.ray.tnear = 0; rh.ray.tfar = r.tmax; rh.ray.time = 0; rh.ray.mask = ~0u; rh.ray.id = 0; rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID; rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID; };
  double best1 = 1e9, best8 = 1e9;
  std::vector<RTCRayHit8> pk(n / 8);
  for (int rep = 0; rep < 5; ++rep) {
    for (size_t i = 0; i < n; ++i) fill(one[i], rays[i]);
    auto t0 = std::chrono::steady_clock::now();
    RTCIntersectContext ctx; rtcInitIntersectContext(&ctx);
    for (size_t i = 0; i < n; ++i) rtcIntersect1(sc->rtc(), &ctx, &one[i]);
    auto t1 = std::chrono::steady_clock::now();
    for (size_t p = 0; p < n / 8; ++p) {
      RTCRayHit8& h = pk[p];
      for (int k = 0; k < 8; ++k) { const Ray& r = rays[p * 8 + k];
        h.ray.org_x[k] = r.o.x; h.ray.org_y[k] = r.o.y; h.ray.org_z[k] = r.o.z; h.ray.dir_x[k] = r.d.x; h.ray.dir_y[k] = r.d.y; h.ray.dir_z[k] = r.d.z;
        h.ray.tnear[k] = 0; h.ray.tfar[k] = r.tmax; h.ray.time[k] = 0; h.ray.mask[k] = ~0u; h.ray.id[k] = 0; h.ray.flags[k] = 0;
        h.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID; h.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID; }
    }
    auto t2 = std::chrono::steady_clock::now();
    RTCIntersectContext ctx8; rtcInitIntersectContext(&ctx8); ctx8.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(32) int valid[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
    for (size_t p = 0; p < n / 8; ++p) rtcIntersect8(valid, sc->rtc(), &ctx8, &pk[p]);
    auto t3 = std::chrono::steady_clock::now();
    best1 = std::min(best1, std::chrono::duration<double>(t1 - t0).count());
    best8 = std::min(best8, std::chrono::duration<double>(t3 - t2).count());
  }
  size_t diff = 0;
  for (size_t i = 0; i < n; ++i) {
    const RTCRayHit8& h = pk[i / 8]; int k = i % 8;
    if (std::memcmp(&h.ray.tfar[k], &one[i].ray.tfar, 4) || std::memcmp(&h.hit.u[k], &one[i].hit.u, 4) ||
        std::memcmp(&h.hit.v[k], &one[i].hit.v, 4) || h.hit.primID[k] != one[i].hit.primID || h.hit.geomID[k] != one[i].hit.geomID) ++diff;
  }
  std::printf("%zu camera rays: rtcIntersect1 %.1f M rays/s, rtcIntersect8 %.1f M rays/s (%.2fx); hits differing in t/u/v/prim: %zu\n",
              n, n / best1 / 1e6, n / best8 / 1e6, best1 / best8, diff);
}
