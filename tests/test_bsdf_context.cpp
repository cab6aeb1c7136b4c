// The query context of every BRDF in the list (bsdf/common.hpp, BsdfContext): a lobe mask splits f
// into its lobes' terms; eval_pdf is eval and pdf; sample and pdf under a mask are the masked
// mixture's and consistent with each other; the reflection/transmission flags. Each test iterates
// bsdf/list.hpp, so a new BRDF is tested without a line here.
#include <catch2/catch.hpp>
#include <pcg_random.hpp>
#include <cstring>
#include "rendeq/bsdf/list.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/math/warp.hpp"

using namespace rendeq;

namespace {

// The lobe masks to query: each lobe alone, every pair, all, none, and all lobes without a side.
std::vector<unsigned> lobe_masks() {
  std::vector<unsigned> m;
  for (unsigned l = 0; l <= kAllLobes; ++l) m.push_back(l | kReflection | kTransmission);
  m.push_back(kAllLobes);  // no side: nothing
  return m;
}
struct Pairs {
  pcg32 rng{7};
  float u() { return to_unit_float(rng()); }
  Vec3 dir() { return warp::cosine_hemisphere(Vec2(u(), u())); }
};
bool same_bits(const Color& a, const Color& b) { return std::memcmp(&a, &b, sizeof(Color)) == 0; }

}  // namespace

TEST_CASE("bsdf context: a lobe mask splits f into its lobes' terms, which add up to f", "[bsdf][context]") {
  for_each_bsdf_type([]<class B>() {
    for (const Params& p : B::test_grid()) {
      const B b = B::from_params(p);
      const unsigned lobes = b.flags() & kAllLobes;
      INFO(B::kName << " " << p.to_string());
      Pairs r;
      for (int i = 0; i < 500; ++i) {
        const Vec3 wo = r.dir(), wi = r.dir();
        const Color f = b.eval(wo, wi);
        Color sum(0.f);
        for (unsigned lobe = 1; lobe <= kSpecular; lobe <<= 1)
          if (lobes & lobe) sum += b.eval(wo, wi, BsdfContext{lobe | kReflection});
        for (int c = 0; c < 3; ++c) CHECK(sum[c] == Approx(f[c]).epsilon(1e-6));  // float rounding only
        CHECK(same_bits(b.eval(wo, wi, BsdfContext{lobes | kReflection}), f));
        CHECK(is_black(b.eval(wo, wi, BsdfContext{kReflection})));     // no lobe
        CHECK(is_black(b.eval(wo, wi, BsdfContext{kAllLobes})));       // no side
        CHECK(is_black(b.eval(wo, wi, BsdfContext{kAllLobes | kTransmission})));  // reflection only
      }
    }
  });
}

TEST_CASE("bsdf context: eval_pdf is eval and pdf, bit for bit, under every mask", "[bsdf][context]") {
  for_each_bsdf_type([]<class B>() {
    for (const Params& p : B::test_grid()) {
      const B b = B::from_params(p);
      INFO(B::kName << " " << p.to_string());
      Pairs r;
      for (unsigned mask : lobe_masks())
        for (int i = 0; i < 100; ++i) {
          const Vec3 wo = r.dir(), wi = r.dir();
          const BsdfContext ctx{mask};
          const BsdfEval e = b.eval_pdf(wo, wi, ctx);
          CHECK(same_bits(e.f, b.eval(wo, wi, ctx)));
          CHECK(e.pdf == b.pdf(wo, wi, ctx));
        }
    }
  });
}

// Under a mask, sample() draws only masked lobes and its record agrees with pdf() and eval() under
// the same mask (the consistency check of the BRDF tester, for every mask); a mask whose lobes the
// BRDF has gives a pdf that integrates to at most 1 and is 0 where no masked lobe reaches.
TEST_CASE("bsdf context: masked sampling is the masked mixture's, consistent with its pdf", "[bsdf][context]") {
  for_each_bsdf_type([]<class B>() {
    for (const Params& p : B::test_grid()) {
      const B b = B::from_params(p);
      INFO(B::kName << " " << p.to_string());
      Pairs r;
      for (unsigned mask : lobe_masks()) {
        const BsdfContext ctx{mask};
        INFO("mask " << mask);
        const bool any = (b.flags() & mask & kAllLobes) && (mask & kReflection);
        int returned = 0;
        for (int i = 0; i < 400; ++i) {
          const Vec3 wo = r.dir();
          const BsdfSample s = b.sample(wo, r.u(), Vec2(r.u(), r.u()), ctx);
          if (!s) continue;
          ++returned;
          REQUIRE(any);
          CHECK((s.lobe & mask) != 0u);
          if (s.is_delta()) continue;
          const float pdf = b.pdf(wo, s.wi, ctx);
          CHECK(s.pdf == Approx(pdf).epsilon(1e-5));
          const Color w = b.eval(wo, s.wi, ctx) * (s.wi.z / pdf);
          for (int c = 0; c < 3; ++c) CHECK(s.weight[c] == Approx(w[c]).epsilon(1e-4).margin(1e-6));
        }
        if (!any) CHECK(returned == 0);
      }
    }
  });
}

// The masked pdf is the density of masked sampling: its integral over the hemisphere (stratified
// quadrature in (cos theta, phi), at exponents <= 10 where 256x256 cells resolve the lobe) equals the
// fraction of sample() calls under the same mask that return a direction (1 for lobes wholly above
// the horizon; less for Blinn-Phong's half-vector lobe, whose wide tail reflects below it), within
// 4 binomial sigma (fixed seed) plus the quadrature's 2e-3.
TEST_CASE("bsdf context: the masked pdf integrates to the masked sampler's mass", "[bsdf][context]") {
  for_each_bsdf_type([]<class B>() {
    for (const Params& p : B::test_grid()) {
      const B b = B::from_params(p);
      if (b.flags() & kSpecular) continue;  // a delta pdf has no density
      if (p.has("shininess") && p.values().at("shininess")[0] > 10.0) continue;
      INFO(B::kName << " " << p.to_string());
      const Vec3 wo = glm::normalize(Vec3(0.3f, 0.1f, 0.9f));
      for (unsigned lobe : {unsigned(kDiffuse), unsigned(kGlossy), unsigned(kDiffuse | kGlossy)}) {
        if ((b.flags() & lobe) != lobe) continue;
        const BsdfContext ctx{lobe | kReflection};
        const int n = 256, m = 20000;
        double sum = 0.0;
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            const double z = (i + 0.5) / n, phi = 2.0 * M_PI * (j + 0.5) / n, s = std::sqrt(1.0 - z * z);
            sum += b.pdf(wo, Vec3(float(s * std::cos(phi)), float(s * std::sin(phi)), float(z)), ctx);
          }
        Pairs r;
        int returned = 0;
        for (int k = 0; k < m; ++k) returned += bool(b.sample(wo, r.u(), Vec2(r.u(), r.u()), ctx));
        const double mass = double(returned) / m, sigma = std::sqrt(std::max(mass * (1.0 - mass), 1e-12) / m);
        INFO("lobes " << lobe << ": sampled mass " << mass);
        CHECK(sum * 2.0 * M_PI / (double(n) * n) == Approx(mass).margin(4.0 * sigma + 2e-3));
      }
    }
  });
}

TEST_CASE("bsdf context: every BRDF of the list reflects and none transmits (yet)", "[bsdf][context]") {
  for_each_bsdf_type([]<class B>() {
    for (const Params& p : B::test_grid()) {
      const B b = B::from_params(p);
      INFO(B::kName << " " << p.to_string());
      CHECK((b.flags() & kReflection) != 0u);
      CHECK((b.flags() & kTransmission) == 0u);
    }
  });
}
