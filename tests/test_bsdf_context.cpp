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
        const bool any = (b.flags() & mask & kAllLobes) && (mask & b.flags() & (kReflection | kTransmission));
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
          const Color w = b.eval(wo, s.wi, ctx) * (std::fabs(s.wi.z) / pdf);
          for (int c = 0; c < 3; ++c) CHECK(s.weight[c] == Approx(w[c]).epsilon(1e-4).margin(1e-6));
        }
        if (!any) CHECK(returned == 0);
      }
    }
  });
}

// The masked pdf is the density of masked sampling: for every mask that keeps some but not all of a
// BRDF's lobes, its integral over the sphere equals the fraction of masked sample() calls that return a
// direction. The integral is estimated by importance sampling from the whole BRDF's sampler (whose pdf
// the chi-square tests check), E[pdf_mask(wi) / pdf(wi)], so no grid has to resolve the lobe and any
// lobe width works; the ratio is bounded (at most 1 / the masked lobes' share), so its variance is
// small. Agreement within 4 sigma of the two estimates combined (fixed seeds), at four outgoing angles.
TEST_CASE("bsdf context: the masked pdf integrates to the masked sampler's mass", "[bsdf][context]") {
  for_each_bsdf_type([]<class B>() {
    for (const Params& p : B::test_grid()) {
      const B b = B::from_params(p);
      const unsigned lobes = b.flags() & kAllLobes;
      INFO(B::kName << " " << p.to_string());
      for (unsigned mask = 1; mask < lobes; ++mask) {
        if ((mask & ~lobes) || (mask & kSpecular)) continue;  // a strict subset of the BRDF's non-delta lobes
        const BsdfContext ctx{mask | kReflection};
        for (double theta : {0.0, 40.0, 75.0, 89.0}) {
          const Vec3 wo(float(std::sin(theta * M_PI / 180.0)), 0.f, float(std::cos(theta * M_PI / 180.0)));
          const int m = 40000;
          Pairs r;
          double sum = 0.0, sum2 = 0.0;
          for (int k = 0; k < m; ++k) {
            const BsdfSample s = b.sample(wo, r.u(), Vec2(r.u(), r.u()));
            const double x = s && !s.is_delta() ? double(b.pdf(wo, s.wi, ctx)) / s.pdf : 0.0;
            sum += x, sum2 += x * x;
          }
          const double integral = sum / m, var_i = std::max(sum2 / m - integral * integral, 0.0) / m;
          int returned = 0;
          for (int k = 0; k < m; ++k) returned += bool(b.sample(wo, r.u(), Vec2(r.u(), r.u()), ctx));
          const double mass = double(returned) / m, var_m = mass * (1.0 - mass) / m;
          INFO("lobes " << mask << ", theta_o " << theta << ": integral " << integral << ", sampled mass " << mass);
          CHECK(std::abs(integral - mass) <= 4.0 * std::sqrt(var_i + var_m) + 1e-6);
        }
      }
    }
  });
}

// A BSDF says in flags() which sides it scatters to: one without kTransmission never samples a
// direction below the surface, and a transmitting one is tested from below too.
TEST_CASE("bsdf context: every BSDF of the list reflects or transmits, to the sides its flags name", "[bsdf][context]") {
  for_each_bsdf_type([]<class B>() {
    for (const Params& p : B::test_grid()) {
      const B b = B::from_params(p);
      INFO(B::kName << " " << p.to_string());
      CHECK((b.flags() & (kReflection | kTransmission)) != 0u);
      Pairs r;
      for (int i = 0; i < 400; ++i) {
        Vec3 wo = r.dir();
        if (b.flags() & kTransmission) wo.z = i % 2 ? -wo.z : wo.z;
        const BsdfSample s = b.sample(wo, r.u(), Vec2(r.u(), r.u()));
        if (!s) continue;
        const bool same_side = s.wi.z * wo.z > 0.f;
        CHECK((same_side ? (b.flags() & kReflection) : (b.flags() & kTransmission)) != 0u);
      }
    }
  });
}
