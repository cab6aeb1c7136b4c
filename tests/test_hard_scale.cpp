// Hard cases, scale: the same scene in millimetres, scaled by 1e-4 and by 1e5, renders the same image
// within noise. This is the test of the ray-offset mechanism (intersect.hpp, scene.cpp, lights.cpp):
// offsets come from floating-point error bounds, not one fixed epsilon, so there is no shadow acne
// and no light leak at any scale, also on surfaces lit at grazing angles.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include "rendeq/integrators/render.hpp"
#include "rendeq/scene/loader.hpp"
#include "rendeq/scene/intersect.hpp"
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "hard_support.hpp"

using namespace rendeq;
using namespace rendeq::testing;

namespace {

RenderResult render_scaled(const std::string& scene_file, double s, int res, int spp, std::uint64_t seed,
                           bool keep = true) {
  auto j = nlohmann::json::parse(read_text(source_path(scene_file)));
  nlohmann::json scaled = scale_scene(j, s);
  if (s != 1.0 && keep) {
    std::string stem = scene_file.substr(scene_file.rfind('/') + 1);
    stem = stem.substr(0, stem.size() - 5) + (s < 1.0 ? "-x1e-4" : "-x1e5");
    keep_scene(scaled, stem, res, res);
  }
  auto scene = scene_from_json(scaled, res, res, scene_file + " x" + std::to_string(s));
  RenderSettings st;
  st.spp = spp;
  st.seed = seed;
  return render(*scene, st);
}

// Block z-scores between independent renders (different seeds). 48 blocks x 3 channels: |z| < 5
// for all is a 1-in-~10^4 false alarm under the null; chi^2 per degree of freedom near 1.
void compare(const RenderResult& ref, const RenderResult& other, int block) {
  double chi2 = 0.0;
  double z = max_block_z(ref, other, block, &chi2);
  INFO("max block |z| = " << z << ", chi2/dof = " << chi2);
  CHECK(z < 5.0);
  CHECK(chi2 < 2.0);
}

// Mean of a pixel rectangle, one channel.
double region_mean(const Image& im, int x0, int y0, int x1, int y1, int c) {
  double s = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) s += im.at(x, y)[c];
  return s / double((x1 - x0) * (y1 - y0));
}

// |z| of the difference of two independent renders' means over a pixel rectangle, worst channel.
double region_z(const RenderResult& a, const RenderResult& b, int x0, int y0, int x1, int y1) {
  double zmax = 0.0;
  const double n = double(x1 - x0) * (y1 - y0);
  for (int c = 0; c < 3; ++c) {
    double va = 0, vb = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) va += a.variance.at(x, y)[c], vb += b.variance.at(x, y)[c];
    double d = region_mean(a.image, x0, y0, x1, y1, c) - region_mean(b.image, x0, y0, x1, y1, c);
    zmax = std::max(zmax, std::fabs(d) / std::sqrt((va + vb) / (n * n)));
  }
  return zmax;
}

}  // namespace

TEST_CASE("Cornell box renders the same in mm and x1e-4 and x1e5", "[hard][scale]") {
  const int res = 48, spp = 256;  // 48x48 at 256 spp: about 0.6 M paths per render, < 1 s each
  RenderResult mm = render_scaled("scenes/cornell-box.json", 1.0, res, spp, 1);
  check_sane(mm, 20.0);
  for (double s : {1e-4, 1e5}) {
    INFO("scale " << s);
    RenderResult r = render_scaled("scenes/cornell-box.json", s, res, spp, 2);
    check_sane(r, 20.0);
    compare(mm, r, 6);   // 8x8 blocks of 6x6 pixels
    compare(mm, r, 16);  // 3x3 blocks: small biases over large areas
    // The walls lit at grazing angles just below the ceiling (the top third of the left and right
    // edges of the image): the darkening a fixed epsilon produces shows up here first.
    for (int x0 : {0, res - res / 8}) {
      double zr = region_z(mm, r, x0, 0, x0 + res / 8, res / 3);
      INFO("grazing-lit wall strip at x0 = " << x0 << ": |z| = " << zr);
      CHECK(zr < 5.0);
    }
  }
}

TEST_CASE("Cornell box with spheres renders the same in mm and x1e-4 and x1e5", "[hard][scale]") {
  const int res = 48, spp = 256;
  RenderResult mm = render_scaled("scenes/cornell-box-spheres.json", 1.0, res, spp, 1);
  check_sane(mm, 20.0);
  for (double s : {1e-4, 1e5}) {
    INFO("scale " << s);
    RenderResult r = render_scaled("scenes/cornell-box-spheres.json", s, res, spp, 2);
    check_sane(r, 20.0);
    compare(mm, r, 6);
    compare(mm, r, 16);
  }
}

// The longer version, for measurements (hidden: run with rendeq_tests "[scale-long]"): 128x128 at
// 1024 spp, about 17 M paths per render.
TEST_CASE("Cornell box scale long", "[.][scale-long]") {
  const int res = 128, spp = 1024;
  RenderResult mm = render_scaled("scenes/cornell-box.json", 1.0, res, spp, 1, false);
  check_sane(mm, 600.0);
  for (double s : {1e-4, 1e5}) {
    RenderResult r = render_scaled("scenes/cornell-box.json", s, res, spp, 2, false);
    check_sane(r, 600.0);
    for (int block : {8, 32}) {
      double chi2 = 0.0;
      double z = max_block_z(mm, r, block, &chi2);
      WARN("scale " << s << ", blocks of " << block << " px: max |z| " << z << ", chi2/dof " << chi2);
      CHECK(z < 5.5);
    }
    for (int x0 : {0, res - res / 8}) {
      double zr = region_z(mm, r, x0, 0, x0 + res / 8, res / 3);
      double a = region_mean(mm.image, x0, 0, x0 + res / 8, res / 3, 1), b = region_mean(r.image, x0, 0, x0 + res / 8, res / 3, 1);
      WARN("scale " << s << ", wall strip x0=" << x0 << ": green mm " << a << ", scaled " << b << ", |z| " << zr);
      CHECK(zr < 5.0);
    }
  }
}

// The ray offset's one-float step (intersect.hpp, next_float_towards) is IEEE nextafter towards
// +-infinity [IEEE 754-2008, 5.3.1 nextUp/nextDown], checked on signed zeros, subnormals, the largest
// finites, infinities and 200,000 random bit patterns; its select-based form must not drift from it.
TEST_CASE("the ray offset's float step is nextafter towards +-infinity", "[hard][scale]") {
  std::vector<float> v = {0.f, -0.f, 0x1p-149f, -0x1p-149f, 0x1p-126f, -0x1p-126f, 1.f, -1.f,
                          std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                          std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
  std::uint32_t x = 12345u;
  for (int i = 0; i < 200000; ++i) {
    x = x * 1664525u + 1013904223u;  // Numerical Recipes' LCG [Press et al., 2nd ed., sec. 7.1]
    float f;
    std::memcpy(&f, &x, 4);
    if (!std::isnan(f)) v.push_back(f);
  }
  int bad = 0;
  for (float f : v)
    for (bool up : {false, true}) {
      const float got = next_float_towards(f, up);
      const float want = std::nextafter(f, up ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity());
      if (std::memcmp(&got, &want, 4) != 0) ++bad;
    }
  CHECK(bad == 0);
}
