// Bidirectional path tracing (docs/bdpt.md, "Tests"): agreement with the path tracer and with
// analytic oracles, the mirror-image oracle that only bdpt can render, broken variants caught.
// Every comparison is a Welch t-test per block and channel on replica means (bdpt_support.hpp) at
// overall level 0.01 with a Bonferroni correction over the blocks and channels of the test case.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>
#include "../src/integrators/bdpt_walk.hpp"
#include "bdpt_scenes.hpp"
#include "bdpt_support.hpp"
#include "bdpt_variants.hpp"
#include "rendeq/integrators/bdpt.hpp"
#include "rendeq/app/stats.hpp"
#include "rendeq/scene/lights.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {

// The smallest Welch p-value between bdpt and path over the blocks, and the Bonferroni level.
std::pair<WelchResult, double> compare(const Scene& scene, int spp_bdpt, int spp_path, int R, int block,
                                       PathKernel bdpt = nullptr, IntegratorKind kind = IntegratorKind::kBdpt) {
  const ReplicaBlocks rb = replica_blocks(scene, settings(kind, spp_bdpt, 101), R, block, bdpt);
  const ReplicaBlocks rp = replica_blocks(scene, settings(IntegratorKind::kPath, spp_path, 202), R, block);
  const WelchResult w = welch_blocks(rb, rp);
  return {w, 0.01 / double(w.tests)};
}

// One region (the whole image) against a known value: its t statistic's p-value.
double oracle_p(const Scene& scene, const RenderSettings& st, int R, const Color& expect, int c) {
  const ReplicaBlocks rb = replica_blocks(scene, st, R, std::max(scene.camera.width, scene.camera.height));
  return t_two_sided_p((rb.mean[std::size_t(c)] - expect[c]) / rb.se[std::size_t(c)], rb.dof);
}

}  // namespace

TEST_CASE("bdpt matches the analytic oracles: furnace, closed emitting sphere, point light in a sphere", "[bdpt][oracle]") {
  const double level = 0.01 / 9.0;  // Bonferroni over 3 scenes x 3 channels
  auto furnace = load_small(kFurnace, 16, 16);
  auto closed = load_small(kClosedSphere, 8, 8);
  auto point = load_small(kPointInSphere, 8, 8);
  for (int c = 0; c < 3; ++c) {
    // The furnace: the four central 4x4 blocks of the 16x16 image lie on the sphere (Bonferroni over them).
    const ReplicaBlocks q = replica_blocks(*furnace, settings(IntegratorKind::kBdpt, 32, 5), 4, 4);
    const Color f = Color(0.8f, 0.5f, 0.2f) * Color(1.f, 2.f, 0.5f);
    double pf = 1;
    for (int by = 1; by <= 2; ++by)
      for (int bx = 1; bx <= 2; ++bx) {
        const std::size_t j = (std::size_t(by) * q.nbx + bx) * 3 + c;
        pf = std::min(pf, 4.0 * t_two_sided_p((q.mean[j] - f[c]) / q.se[j], q.dof));
      }
    INFO("furnace channel " << c << " p " << pf);
    CHECK(pf > level);
    const double pc = oracle_p(*closed, settings(IntegratorKind::kBdpt, 64, 6), 4, Color(1.f, 0.5f, 2.f) / 0.5f, c);
    INFO("closed sphere channel " << c << " p " << pc);
    CHECK(pc > level);
    const double pp = oracle_p(*point, settings(IntegratorKind::kBdpt, 64, 7), 4, Color(1.f), c);
    INFO("point in sphere channel " << c << " p " << pp);
    CHECK(pp > level);
  }
}

TEST_CASE("bdpt and path agree on the Cornell box and the box with spheres", "[bdpt][estimators]") {
  for (const char* name : {"scenes/cornell-box.json", "scenes/cornell-box-spheres.json"}) {
    auto scene = load_small(scene_text(source_path(name)), 32, 32);
    const auto [w, level] = compare(*scene, 32, 64, 8, 8);
    INFO(name << ": smallest p " << w.p_min << " (t " << w.t << ", block*3+c " << w.where << ") of " << w.tests
              << " tests, level " << level);
    CHECK(w.p_min > level);
  }
}

TEST_CASE("bdpt and path agree with an orthographic camera, GGX, Phong, a mirror and every light type", "[bdpt][estimators]") {
  // No t = 1 strategy (the orthographic camera's direction is a delta); the directional light is
  // reached by s = 1 only, the environment by s <= 1, the point and the quad light by every strategy.
  const std::string json = R"({
    "camera": {"type": "orthographic", "position": [0,3,3], "look_at": [0,0,0], "height": 4, "resolution": [24,24]},
    "materials": {"floor": {"type": "lambert", "albedo": 0.6}, "ggx": {"type": "ggx", "roughness": 0.2},
                  "phong": {"type": "phong", "kd": 0.3, "ks": 0.5, "shininess": 50}, "mirror": {"type": "mirror"}},
    "shapes": [{"type": "quad", "vertices": [[-4,0,-4],[-4,0,4],[4,0,4],[4,0,-4]], "material": "floor"},
               {"type": "sphere", "center": [-0.8,0.6,0], "radius": 0.6, "material": "ggx"},
               {"type": "sphere", "center": [0.8,0.6,0], "radius": 0.6, "material": "phong"},
               {"type": "quad", "vertices": [[-2,0,-1.5],[-2,1.5,-1.5],[2,1.5,-1.5],[2,0,-1.5]], "material": "mirror"},
               {"type": "quad", "vertices": [[-0.5,2.5,-0.5],[0.5,2.5,-0.5],[0.5,2.5,0.5],[-0.5,2.5,0.5]], "material": "floor",
                "emission": {"radiance": 8}}],
    "lights": [{"type": "point", "position": [1.5,1.5,1.5], "intensity": 3},
               {"type": "directional", "direction": [0.3,-1,-0.2], "irradiance": 0.5},
               {"type": "environment", "radiance": 0.1}]})";
  auto scene = load_small(json, 24, 24);
  const auto [w, level] = compare(*scene, 32, 64, 8, 8);
  INFO("smallest p " << w.p_min << " (t " << w.t << ", block*3+c " << w.where << ") of " << w.tests << " tests, level " << level);
  CHECK(w.p_min > level);
}

TEST_CASE("broken bdpt variants are caught by the agreement test", "[bdpt][broken]") {
  auto scene = load_small(scene_text(source_path("scenes/cornell-box.json")), 32, 32);
  // kSplitMean: the emission seen directly (the light) 4/3 too bright (docs/bdpt.md, "The estimator").
  // The variants: bdpt_variants.hpp.
  const std::pair<const char*, PathKernel> variants[] = {{"no connection cosine", bdpt_variant<NoConnectionCosine>()},
                                                         {"no camera Jacobian", bdpt_variant<NoCameraJacobian>()},
                                                         {"split mean", bdpt_variant<SplitMean>()}};
  for (const auto& [name, broken] : variants) {
    const auto [w, level] = compare(*scene, 32, 64, 8, 8, broken);
    INFO("variant " << name << ": smallest p " << w.p_min << " level " << level);
    CHECK(w.p_min < level);
  }
}

namespace {

// A point light at height h = 1 over a Lambert floor (albedo 0.5), under a mirror ceiling at H = 2
// (reflectance 0.8); a pinhole at height 1.5 looks straight down at the floor. At depth <= 2 the floor
// receives the light directly and from its mirror image at height 2H - h = 3:
// E = I h / (h^2 + r^2)^(3/2) + R I h' / (h'^2 + r^2)^(3/2) [the inverse-square law with the cosine,
// pbrt-v4, sec. 12.1; the virtual source of a planar mirror], L = rho / pi E.
// The shipped scene scenes/point-light-mirror.json (128 x 128; the tests render it smaller).
const std::string kMirrorImage = scene_text(source_path("scenes/point-light-mirror.json"));

// The image's mean radiance by the formula above, averaged over each pixel (the box filter) with a
// 32 x 32 midpoint rule; `mirror` false: the direct term alone.
double mirror_image_expected(const Camera& cam, bool mirror) {
  const double rho = 0.5, I = 10, R = 0.8, h = 1, hv = 3;
  double sum = 0;
  const int q = 32;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x)
      for (int j = 0; j < q; ++j)
        for (int i = 0; i < q; ++i) {
          const Ray ray = cam.generate(float(x) + (i + 0.5f) / q, float(y) + (j + 0.5f) / q);
          const double t = -double(ray.o.y) / double(ray.d.y);
          const double px = ray.o.x + t * ray.d.x, pz = ray.o.z + t * ray.d.z, r2 = px * px + pz * pz;
          double E = I * h / std::pow(h * h + r2, 1.5);
          if (mirror) E += R * I * hv / std::pow(hv * hv + r2, 1.5);
          sum += rho / kPi * E;
        }
  return sum / (double(cam.width) * cam.height * q * q);
}

}  // namespace

TEST_CASE("point light over a mirror: bdpt renders the floor lit by the mirror image, path cannot", "[bdpt][oracle]") {
  auto scene = load_small(kMirrorImage, 16, 16);
  const double with_mirror = mirror_image_expected(scene->camera, true);
  const double direct = mirror_image_expected(scene->camera, false);
  const double level = 0.01 / 3.0;  // Bonferroni over the three checks
  RenderSettings st = settings(IntegratorKind::kBdpt, 64, 17);
  st.max_depth = 2;
  const ReplicaBlocks b = replica_blocks(*scene, st, 4, 16);
  const double pb = t_two_sided_p((b.mean[1] - with_mirror) / b.se[1], b.dof);
  INFO("bdpt " << b.mean[1] << " +- " << b.se[1] << ", expected " << with_mirror << " (direct alone " << direct << ")");
  CHECK(pb > level);
  // The path tracer finds the point light by NEE only: the mirror term is out of its reach.
  st.integrator = IntegratorKind::kPath;
  const ReplicaBlocks p = replica_blocks(*scene, st, 4, 16);
  INFO("path " << p.mean[1] << " +- " << p.se[1]);
  CHECK(t_two_sided_p((p.mean[1] - with_mirror) / p.se[1], p.dof) < level);
  CHECK(t_two_sided_p((p.mean[1] - direct) / p.se[1], p.dof) > level);
}

TEST_CASE("lighttrace: agrees with path on the Cornell box and renders the mirror image", "[bdpt][lighttrace]") {
  auto box = load_small(scene_text(source_path("scenes/cornell-box.json")), 32, 32);
  const auto [w, level] = compare(*box, 64, 64, 8, 8, nullptr, IntegratorKind::kLightTrace);
  INFO("Cornell box: smallest p " << w.p_min << " of " << w.tests << " tests, level " << level);
  CHECK(w.p_min > level);
  auto scene = load_small(kMirrorImage, 16, 16);
  RenderSettings st = settings(IntegratorKind::kLightTrace, 64, 23);
  st.max_depth = 2;
  const ReplicaBlocks b = replica_blocks(*scene, st, 4, 16);
  const double expect = mirror_image_expected(scene->camera, true);
  INFO("lighttrace " << b.mean[1] << " +- " << b.se[1] << ", expected " << expect);
  CHECK(t_two_sided_p((b.mean[1] - expect) / b.se[1], b.dof) > 0.01);
}

namespace {

using bdpt::Vertex;

// A full path x_0 (camera) .. x_k (on a light), from a camera subpath and a light point sampled from
// its last vertex; false if that connection carries nothing.
bool full_path(const Scene& scene, std::uint64_t pixel, std::uint64_t sample, std::vector<Vertex>& X) {
  KernelParams kp;
  kp.seed = 99;
  PathCounters counters;
  const bdpt::WalkContext c{scene, kp, pixel, sample, counters};
  std::vector<Vertex> cam(bdpt::kMaxVertices);
  bdpt::Escape esc;
  const Camera& cm = scene.camera;
  const int px = int(pixel % std::uint64_t(cm.width)), py = int(pixel / std::uint64_t(cm.width));
  const int n = bdpt::camera_subpath(c, cm.generate(px + 0.5f, py + 0.5f), cam.data(), 6, esc);
  const Vertex& last = cam[n - 1];
  if (n < 2 || last.delta) return false;
  LightSample ls;
  const Vec2 u(float((sample * 7919) % 1000) / 1000.f, float((sample * 104729) % 997) / 997.f);
  if (!sample_light(scene, 0, last.p, u, ls) || is_black(bdpt::surface_f(scene, last, ls.wi, TransportMode::kRadiance)))
    return false;
  X.assign(cam.begin(), cam.begin() + n);
  Vertex l;
  l.kind = Vertex::Kind::kLight;
  l.p = ls.p, l.ng = ls.delta ? Vec3(0.f) : ls.n, l.light = 0;
  X.push_back(l);
  return true;
}

// The densities of connection (s, t) passed to mis_weight, `known` = 1: as the kernel does, from
// surface_eval at its surface ends (ConnectionPdfs); 2: the same with forward and reverse swapped
// (the broken case); 0: none, mis_weight evaluates them.
bdpt::ConnectionPdfs known_pdfs(const std::vector<Vertex>& C, int t, const std::vector<Vertex>& L, int s, int known) {
  bdpt::ConnectionPdfs k;
  if (known == 0 || s == 0) return k;
  const Vertex* pt = t >= 2 ? &C[t - 1] : nullptr;
  const Vertex* qs = s >= 2 ? &L[s - 1] : nullptr;
  const Vec3 w = glm::normalize((s == 1 ? L[0].p : L[s - 1].p) - C[t - 1].p);  // from pt towards qs
  if (pt) {
    const bdpt::SurfaceEval e = bdpt::surface_eval(*pt, w, TransportMode::kRadiance);
    k.pt_fwd = e.pdf_fwd, k.pt_rev = e.pdf_rev;
  }
  if (qs) {
    const bdpt::SurfaceEval e = bdpt::surface_eval(*qs, -w, TransportMode::kImportance);
    k.qs_fwd = e.pdf_fwd, k.qs_rev = e.pdf_rev;
  }
  if (known == 2) std::swap(k.pt_fwd, k.pt_rev), std::swap(k.qs_fwd, k.qs_rev);
  return k;
}

// The sum over the strategies (s, t), s + t = k + 1, that can sample the path of their MIS weights.
// `broken`: the camera subpath's reverse densities left per unit solid angle, without the
// area-to-solid-angle Jacobian cos / d^2 (the broken case); `known`: as known_pdfs.
double weight_sum(const Scene& scene, const std::vector<Vertex>& X, bool broken = false, int known = 0) {
  const int N = int(X.size());
  double sum = 0;
  for (int s = 0; s < N; ++s) {
    const int t = N - s;
    std::vector<Vertex> C(X.begin(), X.begin() + t), L;
    if (s == 0) {  // the light point as a camera-subpath vertex on the emitter
      if (scene.lights[0].is_delta()) continue;
      Vertex& e = C[t - 1];
      e.kind = Vertex::Kind::kSurface, e.light = 0, e.ng_front = X[N - 1].ng, e.delta = false;
      e.wo = glm::normalize(C[t - 2].p - e.p);
      e.ng = glm::dot(e.ng_front, e.wo) > 0.f ? e.ng_front : -e.ng_front;
    }
    for (int j = 0; j < s; ++j) {
      Vertex v = X[N - 1 - j];
      if (j > 0) v.wo = glm::normalize(L[j - 1].p - v.p);
      L.push_back(v);
    }
    for (int i = 1; i < t; ++i) C[i].pdf_fwd = bdpt::pdf(scene, i >= 2 ? &C[i - 2] : nullptr, C[i - 1], C[i]);
    for (int i = 0; i + 2 < t; ++i) {
      C[i].pdf_rev = bdpt::pdf(scene, &C[i + 2], C[i + 1], C[i]);
      const Vec3 d = C[i].p - C[i + 1].p;
      if (broken && C[i].on_surface()) C[i].pdf_rev *= glm::dot(d, d) / std::fabs(glm::dot(C[i].ng, glm::normalize(d)));
    }
    if (s > 0) L[0].pdf_fwd = bdpt::light_origin_pdf(scene, 0);
    for (int j = 1; j < s; ++j) L[j].pdf_fwd = bdpt::pdf(scene, j >= 2 ? &L[j - 2] : nullptr, L[j - 1], L[j]);
    for (int j = 0; j + 2 < s; ++j) L[j].pdf_rev = bdpt::pdf(scene, &L[j + 2], L[j + 1], L[j]);
    if ((s == 1 && t == 1) || (t == 1 && !bdpt::camera_is_pinhole(scene.camera))) continue;
    if ((t > 0 && C[t - 1].kind == Vertex::Kind::kSurface && C[t - 1].delta) || (s > 1 && L[s - 1].delta)) continue;
    L.resize(std::max(s, 1));
    const Vertex sampled = s == 1 ? L[0] : C[0];
    sum += bdpt::mis_weight(scene, L.data(), s, C.data(), t, sampled, known_pdfs(C, t, L, s, known));
  }
  return sum;
}

}  // namespace

TEST_CASE("MIS: the weights of all strategies that can sample a path sum to 1", "[bdpt][mis]") {
  for (const std::string& json : {kMirrorImage, std::string(kPointInSphere)}) {
    auto scene = load_small(json, 16, 16);
    int paths = 0;
    double worst = 0;
    for (std::uint64_t k = 0; k < 400; ++k) {
      std::vector<Vertex> X;
      if (!full_path(*scene, (k * 37) % 256, k, X)) continue;
      ++paths;
      worst = std::max(worst, std::fabs(weight_sum(*scene, X) - 1.0));
      worst = std::max(worst, std::fabs(weight_sum(*scene, X, false, 1) - 1.0));
    }
    INFO(paths << " paths, largest |sum - 1| " << worst << " (densities evaluated by mis_weight and known)");
    CHECK(paths > 100);
    CHECK(worst < 1e-4);
  }
  auto box = load_small(scene_text(source_path("scenes/cornell-box-spheres.json")), 32, 32);
  int paths = 0;
  double worst = 0, skewed = 0, swapped = 0;
  for (std::uint64_t k = 0; k < 400; ++k) {
    std::vector<Vertex> X;
    if (!full_path(*box, (k * 131) % 1024, k, X)) continue;
    ++paths;
    worst = std::max(worst, std::fabs(weight_sum(*box, X) - 1.0));
    worst = std::max(worst, std::fabs(weight_sum(*box, X, false, 1) - 1.0));
    skewed = std::max(skewed, std::fabs(weight_sum(*box, X, true) - 1.0));
    swapped = std::max(swapped, std::fabs(weight_sum(*box, X, false, 2) - 1.0));
  }
  INFO("box with spheres: " << paths << " paths, largest |sum - 1| " << worst << ", without the Jacobian " << skewed
                            << ", known densities swapped " << swapped);
  CHECK(paths > 100);
  CHECK(worst < 1e-4);
  // The broken cases: reverse densities without the area-to-solid-angle Jacobian, or the known
  // densities of the connection's ends swapped (forward for reverse), no longer sum to 1.
  CHECK(skewed > 0.05);
  CHECK(swapped > 0.05);
}

TEST_CASE("bdpt and lighttrace images are bit-identical for any thread count and sample split", "[bdpt][determinism]") {
  auto scene = load_small(scene_text(source_path("scenes/cornell-box-spheres.json")), 24, 24);
  for (int run = 0; run < 3; ++run) {
    // bdpt with both samplers, then lighttrace (every contribution a splat) with sobol.
    const SamplerKind sampler = run == 1 ? SamplerKind::kIndependent : SamplerKind::kSobol;
    RenderSettings st = settings(run == 2 ? IntegratorKind::kLightTrace : IntegratorKind::kBdpt, 8, 3);
    st.sampler = sampler;
    st.threads = 1;
    const RenderResult one = render(*scene, st);
    st.threads = 2;
    const RenderResult two = render(*scene, st);
    st.spp = 3;
    const RenderResult a = render(*scene, st);
    st.sample_begin = 3, st.spp = 5;
    Film merged = a.film;
    merged.add_sums(render(*scene, st).film);
    int same_threads = 0, same_split = 0;
    for (std::size_t i = 0; i < one.film.size(); ++i) {
      const PixelSums &p = one.film.sums(i), &q = two.film.sums(i), &m = merged.sums(i);
      bool t = true, s = true;
      for (int c = 0; c < 3; ++c) {
        t = t && p.s[c] == q.s[c] && p.odd[c] == q.odd[c] && p.s2[c] == q.s2[c];
        s = s && p.s[c] == m.s[c] && p.odd[c] == m.odd[c] && p.s2[c] == m.s2[c];
      }
      same_threads += t, same_split += s;
    }
    INFO("run " << run << " sampler " << sampler_name(sampler));
    CHECK(same_threads == int(one.film.size()));
    CHECK(same_split == int(one.film.size()));
    CHECK(one.stats.path_vertex_bytes > 0);
    CHECK(stats_json(one.stats, st, *scene).value("path_vertex_bytes", 0) == one.stats.path_vertex_bytes);
  }
}
