// The three estimators (MIS, NEE only, BSDF only) are unbiased for area lights and must agree.
// This checks the MIS weights, the light pdfs and the emission handling against each other.
#include <catch2/catch.hpp>
#include "rendeq/analysis/convergence.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {
// Compares two renders block by block (support.hpp, block_z) at level 0.01 with a Sidak correction
// over all blocks and channels. Returns the largest |z| and the threshold.
std::pair<double, double> estimator_z(const RenderResult& a, const RenderResult& b, int block) {
  const int bx = a.image.width / block, by = a.image.height / block;
  return {block_z(a, b, block).z, z_threshold(sidak(0.01, double(bx) * by * 3))};
}
}  // namespace

TEST_CASE("MIS, NEE-only and BSDF-only estimators converge to the same image", "[estimators][render]") {
  auto scene = load_scene(source_path("scenes/cornell-box.json"), {std::make_pair(32, 32)});
  RenderSettings st;
  // Both samplers; sobol as four independently seeded renders of 64 spp (7 degrees of freedom per
  // pixel for the block standard errors; the two-replica variance alone has one, too few where
  // BSDF-only sampling's rare light hits dominate a block).
  st.sampler = GENERATE(SamplerKind::kSobol, SamplerKind::kIndependent);
  INFO("sampler " << sampler_name(st.sampler));
  st.spp = 256;
  st.seed = 1;
  st.estimator = Estimator::kMis;
  RenderResult mis = render_randomized(*scene, st, 4);
  st.seed = 2;
  st.estimator = Estimator::kNee;
  RenderResult nee = render_randomized(*scene, st, 4);
  st.seed = 3;
  st.estimator = Estimator::kBsdf;
  RenderResult bsdf = render_randomized(*scene, st, 4);
  auto [z1, t1] = estimator_z(mis, nee, 8);
  auto [z2, t2] = estimator_z(mis, bsdf, 8);
  INFO("max |z| MIS vs NEE " << z1 << ", MIS vs BSDF " << z2 << ", threshold " << t1);
  CHECK(z1 < t1);
  CHECK(z2 < t2);

  // Power: the same comparison flags a light 5% too bright.
  auto bright = load_scene(source_path("scenes/cornell-box.json"), {std::make_pair(32, 32)});
  for (auto& l : bright->lights) l.value *= 1.05f;
  st.seed = 4;
  st.estimator = Estimator::kMis;
  RenderResult wrong = render_randomized(*bright, st, 4);
  CHECK(estimator_z(wrong, nee, 8).first > t1);
}

TEST_CASE("each estimator's error falls as spp^-1/2 (fitted slope in [-0.6, -0.4])", "[estimators][converge]") {
  // Inside a closed emitting Lambert sphere the exact radiance is Le/(1-rho) = 2 everywhere: an
  // area-lit scene without mirrors whose reference is exact.
  auto scene = load_scene_from_string(R"({
    "camera": {"position": [0,0,0.2], "look_at": [0,0,-1], "fov": 60, "resolution": [16,16]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5}},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m",
                "emission": {"radiance": 1, "two_sided": true}}]})", "sphere.json");
  Image exact(16, 16);
  for (auto& p : exact.px) p = Color(2.f);
  for (Estimator e : {Estimator::kMis, Estimator::kNee, Estimator::kBsdf}) {
    std::vector<ConvergencePoint> pts;
    for (int spp = 4; spp <= 256; spp *= 2) {
      RenderSettings st;
      st.sampler = SamplerKind::kIndependent;  // the MC rate; sobol's is below
      st.estimator = e;
      st.spp = spp;
      st.seed = 100 + spp;
      ConvergencePoint p = measure_error(render(*scene, st).image, exact, Image());
      p.seconds = spp;  // fit against spp
      pts.push_back(p);
    }
    EstimatorSummary s = summarize("e", pts, "");
    INFO("estimator " << int(e) << " slope " << s.slope);
    CHECK(s.slope >= -0.6);
    CHECK(s.slope <= -0.4);
  }
  // Power: an estimator with a fixed bias (a light 10% too bright) levels off: its slope is shallower.
  auto biased = load_scene_from_string(R"({
    "camera": {"position": [0,0,0.2], "look_at": [0,0,-1], "fov": 60, "resolution": [16,16]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5}},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m",
                "emission": {"radiance": 1.1, "two_sided": true}}]})", "sphere.json");
  std::vector<ConvergencePoint> pts;
  for (int spp = 4; spp <= 256; spp *= 2) {
    RenderSettings st;
    st.sampler = SamplerKind::kIndependent;
    st.spp = spp;
    st.seed = 100 + spp;
    ConvergencePoint p = measure_error(render(*biased, st).image, exact, Image());
    p.seconds = spp;
    pts.push_back(p);
  }
  CHECK(summarize("biased", pts, "").slope > -0.4);
}

TEST_CASE("sobol converges faster than spp^-1/2 on a smooth direct-light scene (slope < -0.6)", "[estimators][converge][sampler]") {
  // A Lambert floor under a large square area light, seen from between them with an orthographic
  // camera: direct lighting only, no shadows, smooth over every pixel. Reference: 64x the largest spp.
  const std::string json = R"({
    "camera": {"type": "orthographic", "position": [0,0.5,0], "look_at": [0,0,0], "up": [0,0,-1],
               "height": 2, "resolution": [16,16]},
    "materials": {"m": {"type": "lambert", "albedo": 0.8}, "black": {"type": "lambert", "albedo": 0}},
    "shapes": [{"type": "quad", "vertices": [[-10,0,-10],[-10,0,10],[10,0,10],[10,0,-10]], "material": "m"},
               {"type": "quad", "vertices": [[-1.5,1,-1.5],[1.5,1,-1.5],[1.5,1,1.5],[-1.5,1,1.5]],
                "material": "black", "emission": {"radiance": 5}}]})";
  auto scene = load_scene_from_string(json, "smooth.json");
  RenderSettings rs;
  rs.spp = 1 << 14;
  rs.seed = 5;
  rs.max_depth = 1;
  RenderResult ref = render(*scene, rs);
  auto slope = [&](SamplerKind k) {
    std::vector<ConvergencePoint> pts;
    for (int spp = 4; spp <= 256; spp *= 2) {
      RenderSettings st;
      st.sampler = k;
      st.spp = spp;
      st.seed = 200 + spp;
      st.max_depth = 1;
      ConvergencePoint p = measure_error(render(*scene, st).image, ref.image, ref.variance);
      p.seconds = spp;
      pts.push_back(p);
    }
    return summarize("s", pts, "").slope;
  };
  const double sobol = slope(SamplerKind::kSobol), indep = slope(SamplerKind::kIndependent);
  INFO("slope sobol " << sobol << ", independent " << indep);
  CHECK(sobol < -0.6);
  CHECK(indep > -0.6);
  CHECK(indep < -0.4);
}
