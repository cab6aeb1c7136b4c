// Hard cases, BRDFs: every BRDF of the list at grazing and degenerate direction pairs; shininess
// 1e4, 1e5, 1e6 for Phong and Blinn-Phong (pow underflow/overflow,
// sampling precision near the lobe axis). The albedo stays <= 1 and matches its large-exponent
// limit: ks cos(theta_o) for modified Phong, ks cos^2(theta_o) for Giesen-normalized Blinn-Phong;
// rendered highlights stay finite.
#include <catch2/catch.hpp>
#include <pcg_random.hpp>
#include <algorithm>
#include <nlohmann/json.hpp>
#include "rendeq/bsdf/list.hpp"
#include "rendeq/integrators/render.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/scene/loader.hpp"

#include "hard_support.hpp"

using namespace rendeq;
using namespace rendeq::testing;

namespace {

Bsdf glossy(const std::string& type, double n, double kd = 0.0, double ks = 1.0) {
  Params p;
  p.set("kd", {kd});
  p.set("ks", {ks});
  p.set("shininess", {n});
  return make_bsdf(type, p);
}

Vec3 dir_from_theta(double theta_deg) {
  double t = theta_deg * M_PI / 180.0;
  return Vec3(float(std::sin(t)), 0.f, float(std::cos(t)));
}

struct Estimate {
  double mean, se;
  std::size_t bad;  // non-finite or negative weights
};

// Albedo (directional-hemispherical reflectance [Nicodemus et al. 1977, NBS Monograph 160]) by
// importance sampling: the mean of the weights f cos / pdf [Veach 1997, sec. 2.5.2], with its standard error.
Estimate sampled_albedo(const Bsdf& b, const Vec3& wo, int n_samples, std::uint64_t seed) {
  double sum = 0, sum2 = 0;
  std::size_t bad = 0;
  for (int i = 0; i < n_samples; ++i) {
    BounceSampler rng(SamplerKind::kIndependent, seed, 0, std::uint64_t(i), 0);
    BsdfSample s = std::visit([&](const auto& x) { return x.sample(wo, rng.get(kDimLobe), rng.get2(kDimBsdfU)); }, b);
    double w = s ? double(s.weight.y) : 0.0;
    if (!std::isfinite(w) || w < 0.0) {
      ++bad;
      continue;
    }
    sum += w, sum2 += w * w;
  }
  double m = sum / n_samples;
  return {m, std::sqrt(std::max(0.0, sum2 / n_samples - m * m) / (n_samples - 1)), bad};
}

// Albedo by deterministic quadrature of eval() * cos(theta_i) over the lobe, in polar coordinates
// (alpha, phi) around the lobe axis, independent of sample() and pdf(): for Phong the axis is the
// mirror direction and the measure sin(alpha) dalpha dphi; for Blinn-Phong the axis is the normal in
// half-vector space and dw_i = 4 |wo.h| dw_h [Walter et al. 2007, eq. 14]. The lobe cos^n ~
// exp(-n alpha^2 / 2) is negligible (< e^-40) beyond alpha_max = sqrt(80/n).
double quadrature_albedo(const Bsdf& b, const Vec3& wo, double n, bool blinn) {
  const int na = 1200, np = 256;
  const double amax = std::sqrt(80.0 / n);
  const DVec3 wod(wo);
  const DVec3 axis = blinn ? DVec3(0, 0, 1) : DVec3(-wo.x, -wo.y, wo.z);
  Frame f = Frame::from_z(Vec3(axis));
  double sum = 0;
  for (int i = 0; i < na; ++i) {
    double a = (i + 0.5) * amax / na;
    for (int j = 0; j < np; ++j) {
      double phi = (j + 0.5) * 2.0 * M_PI / np;
      DVec3 local(std::sin(a) * std::cos(phi), std::sin(a) * std::sin(phi), std::cos(a));
      DVec3 d = DVec3(f.x) * local.x + DVec3(f.y) * local.y + DVec3(f.z) * local.z;
      DVec3 wi = d, jac(1.0);
      double jacobian = 1.0;
      if (blinn) {
        wi = 2.0 * glm::dot(wod, d) * d - wod;  // reflect wo about h = d
        jacobian = 4.0 * std::fabs(glm::dot(wod, d));
      }
      if (wi.z <= 0.0) continue;
      Vec3 wif = Vec3(glm::normalize(wi));
      double fv = std::visit([&](const auto& x) { return double(x.eval(wo, wif).y); }, b);
      sum += fv * wif.z * jacobian * std::sin(a);
    }
  }
  return sum * (amax / na) * (2.0 * M_PI / np);
}

}  // namespace

TEST_CASE("glossy albedo at shininess 1e4..1e6 matches the large-exponent limit", "[hard][brdf][sanitize]") {
  for (std::string type : {"phong", "blinn_phong"}) {
    const bool blinn = type == "blinn_phong";
    for (double n : {1e4, 1e5, 1e6}) {
      Bsdf b = glossy(type, n);
      for (double theta : {0.0, 30.0, 60.0, 80.0}) {
        Vec3 wo = dir_from_theta(theta);
        double c = wo.z;
        double limit = blinn ? c * c : c;  // ks = 1
        // The limit's own error: 0 for Phong while the lobe stays above the horizon (the lobe mean
        // of cos(theta_i) is cos(theta_o)(n+1)/(n+2), cancelling the (n+2)/(n+1) of the
        // normalization); for Blinn-Phong 0 at normal incidence (Giesen's c(n) is exact there) and
        // O(sin^2(theta_o)/n) elsewhere, bounded by 10 sin^2(theta_o)/n (docs/robustness.md).
        double bias = blinn ? 10.0 * (1.0 - c * c) / n : 1e-6;
        Estimate e = sampled_albedo(b, wo, 20000, 7);
        double q = quadrature_albedo(b, wo, n, blinn);
        INFO(type << " n=" << n << " theta=" << theta << ": sampled " << e.mean << " +- " << e.se
                  << ", quadrature " << q << ", limit " << limit);
        CHECK(e.bad == 0);
        CHECK(e.mean <= 1.0 + 4.0 * e.se);
        CHECK(std::fabs(e.mean - limit) <= 4.0 * e.se + bias);
        // Quadrature error of the midpoint rule on this grid: < 1e-3 relative.
        CHECK(std::fabs(q - limit) <= 1e-3 * limit + bias);
      }
    }
  }
}

TEST_CASE("glossy BRDFs stay finite and <= 1 in albedo at grazing angles up to 89.999 degrees", "[hard][brdf][sanitize]") {
  for (std::string type : {"phong", "blinn_phong"})
    for (double n : {1.0, 1e2, 1e4, 1e6})
      for (double theta : {89.0, 89.9, 89.99, 89.999}) {
        Bsdf b = glossy(type, n, 0.5, 0.5);
        Vec3 wo = dir_from_theta(theta);
        REQUIRE(wo.z > 0.f);
        Estimate e = sampled_albedo(b, wo, 4000, 3);
        INFO(type << " n=" << n << " theta=" << theta << ": albedo " << e.mean << " +- " << e.se);
        CHECK(e.bad == 0);
        CHECK(e.mean <= 1.0 + 4.0 * e.se);
        // eval and pdf at grazing pairs: finite, non-negative.
        for (double ti : {0.0, 45.0, 89.999}) {
          for (double phi : {0.0, 180.0}) {
            double t = ti * M_PI / 180.0, p = phi * M_PI / 180.0;
            Vec3 wi(float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t)));
            std::visit([&](const auto& x) {
              Color f = x.eval(wo, wi);
              float pdf = x.pdf(wo, wi);
              CHECK(is_finite(f));
              CHECK(std::isfinite(pdf));
              CHECK(f.x >= 0.f);
              CHECK(pdf >= 0.f);
            }, b);
          }
        }
      }
}

// Every BRDF of the list, at every parameter set of its grid (the extremes of each parameter), at
// grazing and degenerate direction pairs: wo at 89.999 degrees, wi at the horizon (z = 0), wi = wo,
// wi = -wo's reflection, wi below the surface: eval, pdf, eval_pdf and sample stay finite and
// non-negative, and nothing is returned below the horizon. A new BRDF is tested without a line here.
TEST_CASE("every BRDF of the list stays finite at grazing and degenerate direction pairs", "[hard][brdf][sanitize]") {
  for_each_bsdf_type([]<class B>() {
    for (const Params& p : B::test_grid()) {
      const B b = B::from_params(p);
      INFO(B::kName << " " << p.to_string());
      for (double to : {0.0, 60.0, 89.9, 89.999}) {
        const Vec3 wo = dir_from_theta(to);
        const Vec3 pairs[] = {wo, Vec3(-wo.x, -wo.y, wo.z), Vec3(1.f, 0.f, 0.f), Vec3(0.f, 1.f, 0.f),
                              Vec3(0.f, 0.f, 1.f), Vec3(wo.x, wo.y, -wo.z), Vec3(-wo.x, -wo.y, -wo.z)};
        for (const Vec3& wi : pairs) {
          const BsdfEval e = b.eval_pdf(wo, wi);
          CHECK(is_finite(e.f));
          CHECK(std::isfinite(e.pdf));
          CHECK(std::min({e.f.x, e.f.y, e.f.z}) >= 0.f);
          CHECK(e.pdf >= 0.f);
          if (wi.z < 0.f && !(b.flags() & kTransmission)) CHECK((is_black(e.f) && e.pdf == 0.f));  // reflection only
        }
        pcg32 rng(11);
        for (int i = 0; i < 2000; ++i) {
          const BsdfSample s = b.sample(wo, to_unit_float(rng()), Vec2(to_unit_float(rng()), to_unit_float(rng())));
          if (!s) continue;
          CHECK(is_finite(s.weight));
          CHECK(std::min({s.weight.x, s.weight.y, s.weight.z}) >= 0.f);
          if (!(b.flags() & kTransmission)) CHECK(s.wi.z > 0.f);
          CHECK(std::isfinite(s.pdf));
        }
      }
    }
  });
}

TEST_CASE("rendered highlights at shininess 1e6 are finite and match the limit", "[hard][brdf][sanitize]") {
  // A large glossy quad under a constant environment of radiance 1, seen by an orthographic camera
  // at 60 degrees from the normal: every pixel is the albedo, ks cos(60) = 0.5 for Phong and
  // ks cos^2(60) = 0.25 for Blinn-Phong (+ O(1/n)).
  for (std::string type : {"phong", "blinn_phong"})
    for (double n : {1e4, 1e6}) {
      nlohmann::json j = {
          {"camera", {{"type", "orthographic"}, {"position", {0.0, 1.0, std::sqrt(3.0)}}, {"look_at", {0, 0, 0}},
                      {"up", {0, 0, 1}}, {"height", 0.5}}},
          {"materials", {{"g", {{"type", type}, {"kd", 0}, {"ks", 1}, {"shininess", n}}}}},
          {"shapes", {{{"type", "quad"}, {"vertices", {{-10, 0, -10}, {-10, 0, 10}, {10, 0, 10}, {10, 0, -10}}}, {"material", "g"}}}},
          {"lights", {{{"type", "environment"}, {"radiance", 1}}}}};
      if (n == 1e6) keep_scene(j, type + "-1e6-furnace-plane", 16, 16);
      auto scene = scene_from_json(j, 16, 16, "highlight");
      RenderSettings st;
      st.spp = 16;
      st.seed = 5;
      RenderResult r = render(*scene, st);
      check_sane(r, 10.0);
      double sum = 0, var = 0;
      for (std::size_t i = 0; i < r.image.px.size(); ++i) sum += r.image.px[i].y, var += r.variance.px[i].y;
      double k = double(r.image.px.size()), mean = sum / k, se = std::sqrt(var) / k;
      double limit = type == "phong" ? 0.5 : 0.25, bias = type == "phong" ? 1e-6 : 10.0 / n;
      INFO(type << " n=" << n << ": image mean " << mean << " +- " << se << ", limit " << limit);
      CHECK(std::fabs(mean - limit) <= 4.0 * se + bias + 1e-6);
    }
}

TEST_CASE("a point-lit highlight at shininess 1e6 stays finite", "[hard][brdf]") {
  // The mirror direction of a point light hits pixel centres exactly at no sample; the highlight is a
  // few very bright samples. They must be finite and none may be dropped as NaN/Inf.
  for (std::string type : {"phong", "blinn_phong"}) {
    nlohmann::json j = {
        {"camera", {{"position", {0, 0, 4}}, {"look_at", {0, 0, 0}}, {"fov", 30}}},
        {"materials", {{"g", {{"type", type}, {"kd", 0.2}, {"ks", 0.8}, {"shininess", 1e6}}}}},
        {"shapes", {{{"type", "sphere"}, {"radius", 1}, {"material", "g"}},
                    {{"type", "sphere"}, {"center", {2, 2, 3}}, {"radius", 0.05}, {"emission", {{"radiance", 1000}}}}}},
        {"lights", {{{"type", "point"}, {"position", {-2, 2, 3}}, {"intensity", 50}}}}};
    keep_scene(j, type + "-1e6-point-highlight", 32, 32);
    auto scene = scene_from_json(j, 32, 32, "point highlight");
    RenderSettings st;
    st.spp = 16;
    RenderResult r = render(*scene, st);
    check_sane(r, 10.0);
  }
}
