#pragma once
// Statistical tests of a BRDF type: the harness behind `rendeq brdf-test` and tests/test_bsdf_*.cpp.
// docs/brdf-tests.md explains the method, the numbers and how to test a new BRDF.
//
// run_bsdf_tests<B>() takes any value type with the BRDF interface of include/rendeq/bsdf/common.hpp
// (kName, kParams, from_params, test_grid, params, flags, eval, pdf, sample) and, for every parameter
// set of its grid and every outgoing direction theta_o of the grid, checks:
//   1. chi-square goodness of fit of sample() against pdf() on a lobe-centred histogram,
//   2. mass: the pdf integrates to the fraction of sample() calls that return a direction,
//   3. consistency: sample().pdf == pdf(wo, wi), sample().weight == eval cos / pdf, no sample where pdf = 0,
//   4. reciprocity: eval(wo, wi) == eval(wi, wo) to a relative kReciprocityTol; on the same pairs,
//      support: pdf(wo, wi) > 0 wherever eval(wo, wi) > 0,
//   5. energy: the directional albedo (mean sample weight, with its error bar; 4x the samples at
//      grazing, and a second look with 10x when the first cannot tell it from 1) <= 1 per channel,
//      and equal to reference_albedo(wo) where the BRDF provides one,
//   6. delta BRDFs (flags() & kSpecular): exact reflection, constant weight, eval = pdf = 0 elsewhere.
//
// Optional hooks a BRDF type may define (detected with requires-expressions, none is required):
//   Vec3 lobe_axis(const Vec3& wo) const;   axis of the histogram frame (default: the normal, +z)
//   static constexpr bool kHalfVectorLobe;  true: histogram the half vector h = normalize(wo + wi)
//                                          around lobe_axis instead of wi (Blinn-Phong-like lobes)
//   std::optional<Color> reference_albedo(const Vec3& wo) const;  exact albedo where known
#include <pcg_random.hpp>
#include <tbb/parallel_for.h>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>
#include "rendeq/bsdf/list.hpp"
#include "rendeq/bsdf/test_stats.hpp"
#include "rendeq/math/rng.hpp"
#include "rendeq/math/warp.hpp"

namespace rendeq::bsdftest {

// ---------------------------------------------------------------- fixed levels and tolerances
inline constexpr double kAlpha = 0.01;              // family-wise significance level (Sidak-corrected)
inline constexpr double kReciprocityTol = 1e-5;     // relative |f(wo,wi) - f(wi,wo)| / max
inline constexpr double kConsistencyTol = 1e-5;     // relative, sample() weight and pdf vs eval/pdf
inline constexpr double kMassTol = 1e-4;  // |int pdf - sampled mass| <= this + quadrature error + z sigma
inline constexpr double kAlbedoTol = 1e-5;          // float rounding allowance on albedo bounds
inline constexpr double kDeltaTol = 1e-6;           // delta BRDFs: direction and weight, absolute
inline constexpr double kGrazingThetaDeg = 80.0;    // at and above: kGrazingAlbedoFactor x samples
inline constexpr int kGrazingAlbedoFactor = 4;

// The outgoing polar angles of the grid, degrees, normal incidence to grazing.
inline std::vector<double> default_thetas() { return {0.0, 30.0, 60.0, 80.0, 89.9}; }
// The larger sweep (rendeq brdf-test --sweep).
inline std::vector<double> sweep_thetas() {
  return {0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 75.0, 80.0, 85.0, 88.0, 89.0, 89.5, 89.9};
}
// The azimuth of wo: any value works for isotropic BRDFs; not 0 so that no axis is special.
inline constexpr double kPhiODeg = 40.0;

// ---------------------------------------------------------------- histogram (src/bsdftest/histogram.cpp)
// Chart of the sphere of directions around an axis: s = 1 - cos(theta') in [0, 2] and phi' in
// [0, 2 pi), so that d(omega) = ds dphi (equal area in (cos theta', phi')). With half_vector the
// chart coordinates are those of h = normalize(wo + wi) and d(omega_i) = 4 |wo.h| d(omega_h)
// [Walter et al. 2007, eq. 14].
struct Chart {
  DVec3 wo{0.0}, axis{0.0, 0.0, 1.0}, ex{1.0, 0.0, 0.0}, ey{0.0, 1.0, 0.0};
  bool half_vector = false;
  static Chart make(const Vec3& wo, const Vec3& axis, bool half_vector);
  // Coordinates of a direction wi; false if it has none (half vector of wi = -wo).
  bool coords(const Vec3& wi, double& s, double& phi) const;
  // The direction at (s, phi) and d(omega_i) / (ds dphi); false where the point is no direction.
  bool direction(double s, double phi, Vec3& wi, double& jacobian) const;
};

using Density = std::function<double(double s, double phi)>;

// Adaptive tensor Gauss-Legendre quadrature of f over [x0,x1]x[y0,y1] to an absolute tolerance.
// *error (if given) is increased by the estimated absolute error.
double integrate_rect(const Density& f, double x0, double x1, double y0, double y1, double tol,
                      int max_depth = 14, double* error = nullptr);

// Globally adaptive quadrature over [x_cuts[0], x_cuts.back()] x [y0, y1], pieces between the cuts
// refined until the summed error estimate is below tol; adds that estimate to error.
double integrate_cell(const Density& f, const std::vector<double>& x_cuts, double y0, double y1, double tol,
                      double& error);

// Rings x sectors cells: ring edges in s at equal quantiles of the pdf's mass (so that a lobe of
// any width spreads over all rings), sectors of equal width in phi (so cells of a ring have equal
// area). expected[] holds the probability of each cell, integrated adaptively.
struct Histogram {
  int rings = 0, sectors = 0;
  std::vector<double> s_edges;   // rings + 1 values from 0 to 2
  std::vector<double> expected;  // rings * sectors, ring-major
  std::vector<double> observed;  // sample counts
  double pdf_mass = 0.0;         // sum of expected: the integral of the pdf over the sphere
  double quad_error = 0.0;       // estimated absolute quadrature error of pdf_mass
  std::uint64_t samples = 0, rejected = 0;
  int cell(double s, double phi) const;
};
// Cells are integrated to 0.05 standard deviations of their expected count for `samples` samples.
Histogram make_histogram(const Density& density, int rings, int sectors, std::uint64_t samples);

struct ChiSquare {
  double statistic = 0.0, dof = 0.0, p_value = 1.0;
  int pooled_cells = 0;
};
// Pearson's statistic over the cells and one "rejected" bin (expected 1 - pdf_mass), cells with an
// expected count below 5 pooled; p from the chi-square distribution with (bins - 1) dof.
ChiSquare chi_square(const Histogram& h);

// Observed | expected | (observed - expected)/sqrt(expected), rings as rows, sectors as columns.
void write_histogram_png(const std::string& path, const Histogram& h);

// ---------------------------------------------------------------- results
struct CaseResult {
  std::string brdf, params;
  double theta_deg = 0.0;
  bool delta = false;
  double chi2 = 0.0, dof = 0.0, p_value = 1.0;
  double pdf_mass = 0.0, sampled_mass = 0.0;  // integral of pdf; fraction of samples returned
  double mass_tolerance = 0.0;                 // kMassTol + quadrature error + z sigma (binomial)
  Color albedo{0.f}, albedo_sigma{0.f};        // mean sample weight and its standard error
  std::uint64_t albedo_samples = 0;
  std::optional<Color> reference;              // reference_albedo(wo) when the BRDF has it
  double reciprocity_error = 0.0;              // max relative |f(wo,wi) - f(wi,wo)|
  double weight_error = 0.0, pdf_error = 0.0;  // max relative consistency errors of sample()
  std::uint64_t zero_pdf_samples = 0, bad_values = 0;
  std::uint64_t unsampled_support = 0;         // reciprocity pairs with f > 0 but pdf == 0
  double delta_error = 0.0;                    // delta BRDFs: max deviation found
  std::vector<std::string> failures;           // names of the failed checks, empty if all pass
  std::string png;                             // histogram image written (failed chi-square, or all_histograms)
  double seconds = 0.0;
  bool pass() const { return failures.empty(); }
  float max_albedo() const { return max_component(albedo); }
};

struct TestOptions {
  std::uint64_t samples = 100000;         // chi-square samples per case
  std::uint64_t albedo_samples = 100000;  // albedo samples per case (x4 at theta_o >= 80 degrees),
  int albedo_escalation = 10;             // times as many when the first look cannot tell it from 1
  std::uint64_t seed = 1;
  std::vector<double> thetas_deg = default_thetas();
  int rings = 16, sectors = 24;
  int reciprocity_pairs = 2000;
  // The number T of statistical tests of the whole fixed grid (suite_test_count()); each test is
  // run at the Sidak level 1 - (1 - kAlpha)^(1/T), whatever subset of the grid is actually run.
  std::size_t family_size = 0;
  std::string png_dir;             // where failed chi-square histograms go; empty: none written
  bool all_histograms = false;     // also write the histograms of the chi-square tests that pass
  bool parallel = true;
};

std::string table_header();
std::string table_row(const CaseResult& r);
std::string results_json(const std::vector<CaseResult>& results, const TestOptions& opt);

// ---------------------------------------------------------------- hooks
template <class B>
concept HasLobeAxis = requires(const B& b, const Vec3& w) {
  { b.lobe_axis(w) } -> std::convertible_to<Vec3>;
};
template <class B>
concept HasHalfVectorLobe = requires {
  { B::kHalfVectorLobe } -> std::convertible_to<bool>;
};
template <class B>
concept HasReferenceAlbedo = requires(const B& b, const Vec3& w) {
  { b.reference_albedo(w) } -> std::convertible_to<std::optional<Color>>;
};

template <class B> Vec3 lobe_axis(const B& b, const Vec3& wo) {
  if constexpr (HasLobeAxis<B>) return b.lobe_axis(wo);
  else return Vec3(0.f, 0.f, 1.f);
}
template <class B> constexpr bool half_vector_lobe() {
  if constexpr (HasHalfVectorLobe<B>) return bool(B::kHalfVectorLobe);
  else return false;
}
template <class B> std::optional<Color> reference_albedo(const B& b, const Vec3& wo) {
  if constexpr (HasReferenceAlbedo<B>) return b.reference_albedo(wo);
  else return std::nullopt;
}

// ---------------------------------------------------------------- helpers
// wo from spherical coordinates (theta_o, kPhiODeg) [pbrt-v4, sec. 3.8.3].
inline Vec3 outgoing_direction(double theta_deg) {
  double t = theta_deg * M_PI / 180.0, p = kPhiODeg * M_PI / 180.0;
  DVec3 w(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
  return Vec3(glm::normalize(w));
}
inline std::uint64_t name_hash(std::string_view s) {  // FNV-1a [Fowler, Noll, Vo 1991]
  std::uint64_t h = 1469598103934665603ULL;
  for (char c : s) h = (h ^ std::uint64_t(static_cast<unsigned char>(c))) * 1099511628211ULL;
  return h;
}
inline float next_float(pcg32& rng) { return to_unit_float(rng()); }
inline double rel_diff(double a, double b) {
  double m = std::max(std::fabs(a), std::fabs(b));
  return m > 0.0 ? std::fabs(a - b) / m : 0.0;
}
inline bool finite_color(const Color& c) { return is_finite(c); }

// Number of statistical tests of one parameter set at one theta_o: chi-square, mass, albedo <= 1 in
// each of 3 channels, and albedo == reference in each channel where a reference exists. Delta BRDFs
// are tested deterministically (0).
template <class B> std::size_t case_test_count(const B& b, const Vec3& wo) {
  if (b.flags() & kSpecular) return 0;
  return 1 + 1 + 3 + (reference_albedo(b, wo) ? 3 : 0);
}
template <class B> std::size_t statistical_test_count(const std::vector<Params>& grid, const std::vector<double>& thetas) {
  std::size_t n = 0;
  for (const Params& p : grid) {
    B b = B::from_params(p);
    for (double t : thetas) n += case_test_count(b, outgoing_direction(t));
  }
  return n;
}
// T for the whole list of BRDFs and their test_grid()s: the documented, fixed family size.
inline std::size_t suite_test_count(const std::vector<double>& thetas = default_thetas()) {
  std::size_t n = 0;
  for_each_bsdf_type([&]<class B>() { n += statistical_test_count<B>(B::test_grid(), thetas); });
  return n;
}

// ---------------------------------------------------------------- one case
template <class B>
CaseResult run_case(const B& b, const std::string& params_label, double theta_deg, const TestOptions& opt,
                    std::uint64_t case_seed) {
  auto t0 = std::chrono::steady_clock::now();
  CaseResult r;
  r.brdf = std::string(B::kName);
  r.params = params_label;
  r.theta_deg = theta_deg;
  const Vec3 wo = outgoing_direction(theta_deg);
  const std::size_t family = opt.family_size ? opt.family_size : suite_test_count();
  const double level = sidak_level(kAlpha, family);
  const double z2 = normal_upper_quantile(level / 2.0);
  auto fail = [&](const char* what) {
    if (std::find(r.failures.begin(), r.failures.end(), what) == r.failures.end()) r.failures.emplace_back(what);
  };
  auto finish = [&] {
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  r.reference = reference_albedo(b, wo);

  if (b.flags() & kSpecular) {  // 6. delta BRDFs
    r.delta = true;
    pcg32 rng(case_seed, 4);
    const DVec3 refl(-wo.x, -wo.y, wo.z);  // reflection about the normal [pbrt-v4, sec. 9.3]
    std::optional<Color> first;
    for (int i = 0; i < 256; ++i) {
      float ul = next_float(rng);
      Vec2 u(next_float(rng), next_float(rng));
      BsdfSample s = b.sample(wo, ul, u);
      if (!s || !s.is_delta()) {
        fail("delta");
        continue;
      }
      double d = std::max({std::fabs(s.wi.x - refl.x), std::fabs(s.wi.y - refl.y), std::fabs(s.wi.z - refl.z)});
      if (!first) first = s.weight;
      for (int c = 0; c < 3; ++c) d = std::max(d, double(std::fabs(s.weight[c] - (*first)[c])));
      if (r.reference)
        for (int c = 0; c < 3; ++c) d = std::max(d, double(std::fabs(s.weight[c] - (*r.reference)[c])));
      r.delta_error = std::max(r.delta_error, d);
      if (!(d <= kDeltaTol)) fail("delta");
      // eval and pdf of the reflection itself and of any other direction are 0
      Vec3 other = warp::uniform_sphere(Vec2(next_float(rng), next_float(rng)));
      for (const Vec3& wi : {s.wi, other, Vec3(std::fabs(other.x), other.y, std::fabs(other.z))})
        if (!is_black(b.eval(wo, wi)) || b.pdf(wo, wi) != 0.f) fail("delta");
    }
    if (first) {
      r.albedo = *first;
      r.albedo_samples = 256;
      for (int c = 0; c < 3; ++c)
        if (!(r.albedo[c] <= 1.0 + kAlbedoTol) || !(r.albedo[c] >= 0.f)) fail("energy");
    }
    r.sampled_mass = first ? 1.0 : 0.0;
    r.pdf_mass = 1.0;
    return finish();
  }

  // 1-3. chi-square, mass and consistency from one set of samples
  Chart chart = Chart::make(wo, lobe_axis(b, wo), half_vector_lobe<B>());
  std::uint64_t bad_pdf = 0;
  Density density = [&](double s, double phi) -> double {
    Vec3 wi;
    double jac;
    if (!chart.direction(s, phi, wi, jac)) return 0.0;
    double p = b.pdf(wo, wi);
    if (!std::isfinite(p) || p < 0.0) {
      ++bad_pdf;
      return 0.0;
    }
    return p * jac;
  };
  Histogram h = make_histogram(density, opt.rings, opt.sectors, opt.samples);
  if (bad_pdf) {
    r.bad_values += bad_pdf;
    fail("finite");
  }
  pcg32 rng(case_seed, 1);
  h.samples = opt.samples;
  for (std::uint64_t i = 0; i < opt.samples; ++i) {
    float ul = next_float(rng);
    Vec2 u(next_float(rng), next_float(rng));
    BsdfSample s = b.sample(wo, ul, u);
    if (!s) {
      ++h.rejected;
      continue;
    }
    if (!is_finite(s.wi) || !finite_color(s.weight) || !std::isfinite(s.pdf) ||
        std::fabs(glm::length(DVec3(s.wi)) - 1.0) > 1e-5) {
      ++r.bad_values;
      fail("finite");
      ++h.rejected;
      continue;
    }
    float p = b.pdf(wo, s.wi);
    if (!(p > 0.f)) {  // a sample where the pdf is 0 fails at once
      ++r.zero_pdf_samples;
      fail("zero-pdf");
    } else {
      r.pdf_error = std::max(r.pdf_error, rel_diff(s.pdf, p));
      Color f = b.eval(wo, s.wi);
      for (int c = 0; c < 3; ++c) {
        double expect = double(f[c]) * std::fabs(double(s.wi.z)) / double(p);  // f cos / pdf [pbrt-v4, sec. 9.1]
        r.weight_error = std::max(r.weight_error, rel_diff(s.weight[c], expect));
      }
    }
    double cs, cphi;
    if (chart.coords(s.wi, cs, cphi)) h.observed[h.cell(cs, cphi)] += 1.0;
    else ++h.rejected;
  }
  if (r.pdf_error > kConsistencyTol || r.weight_error > kConsistencyTol) fail("consistency");
  ChiSquare cs = chi_square(h);
  r.chi2 = cs.statistic;
  r.dof = cs.dof;
  r.p_value = cs.p_value;
  const bool chi2_failed = !(cs.p_value >= level);
  if (chi2_failed) fail("chi2");
  if ((chi2_failed || opt.all_histograms) && !opt.png_dir.empty()) {
    char name[64];
    std::snprintf(name, sizeof name, "-theta%05.1f-seed%016llx.png", theta_deg, (unsigned long long)case_seed);
    r.png = opt.png_dir + "/brdf-test-" + r.brdf + name;
    try {
      write_histogram_png(r.png, h);
    } catch (const std::exception&) {
      r.png = "(could not write " + r.png + ")";
    }
  }
  // 2. mass: binomial test of the fraction of returned samples against the pdf's integral
  r.pdf_mass = h.pdf_mass;
  r.sampled_mass = double(opt.samples - h.rejected) / double(opt.samples);
  {
    double m = std::clamp(h.pdf_mass, 0.0, 1.0);
    double sigma = std::sqrt(m * (1.0 - m) / double(opt.samples));  // binomial [Press et al., NR, sec. 6.4]
    r.mass_tolerance = kMassTol + h.quad_error + z2 * sigma;
    if (!(std::fabs(h.pdf_mass - r.sampled_mass) <= r.mass_tolerance)) fail("mass");
  }

  // 5. energy: directional albedo = E[weight], more samples near grazing. Two looks: if the first
  // cannot tell the albedo from 1 (mean + z sigma > 1 in a channel) it goes on to
  // kAlbedoEscalation times the samples. Each look tests at half the per-test level, so the two
  // together keep the level (Bonferroni over the looks) [Pocock 1977, group sequential designs].
  {
    pcg32 arng(case_seed, 2);
    const double za = normal_upper_quantile(level / 2.0), zr = normal_upper_quantile(level / 4.0);
    std::uint64_t n = 0;
    DVec3 sum(0.0), sum2(0.0), mean(0.0), se(0.0);
    auto draw = [&](std::uint64_t count) {
      for (std::uint64_t i = 0; i < count; ++i) {
        float ul = next_float(arng);
        Vec2 u(next_float(arng), next_float(arng));
        BsdfSample s = b.sample(wo, ul, u);
        if (!s) continue;
        DVec3 w(s.weight);
        if (!is_finite(s.weight) || w.x < 0.0 || w.y < 0.0 || w.z < 0.0) {
          ++r.bad_values;
          fail("finite");
          continue;
        }
        sum += w;
        sum2 += w * w;
      }
      n += count;
      mean = sum / double(n);
      // Sample variance and standard error of the mean [Press et al., Numerical Recipes, sec. 14.1].
      DVec3 var = glm::max(sum2 / double(n) - mean * mean, DVec3(0.0)) * (double(n) / double(std::max<std::uint64_t>(n - 1, 1)));
      se = glm::sqrt(var / double(n));
    };
    // Energy conservation: directional albedo int f cos <= 1 [Veach 1997, sec. 6.3].
    auto exceeds = [&](double z) {
      for (int c = 0; c < 3; ++c)
        if (!(mean[c] - 1.0 <= z * se[c] + kAlbedoTol)) return true;
      return false;
    };
    draw(opt.albedo_samples * (theta_deg >= kGrazingThetaDeg ? kGrazingAlbedoFactor : 1));
    bool over = exceeds(za);
    bool undecided = false;
    for (int c = 0; c < 3; ++c) undecided |= mean[c] + za * se[c] > 1.0 - kAlbedoTol;
    if (!over && undecided && opt.albedo_escalation > 1) {
      draw(n * (opt.albedo_escalation - 1));
      over = exceeds(za);
    }
    if (over) fail("energy");
    r.albedo = Color(mean);
    r.albedo_sigma = Color(se);
    r.albedo_samples = n;
    if (r.reference)
      for (int c = 0; c < 3; ++c)
        if (!(std::fabs(mean[c] - (*r.reference)[c]) <= zr * se[c] + kAlbedoTol)) fail("reference");
  }

  // 4. reciprocity on pairs (wo, wi): wi uniform on the hemisphere or drawn from sample()
  {
    pcg32 rrng(case_seed, 3);
    for (int i = 0; i < opt.reciprocity_pairs; ++i) {
      float ul = next_float(rrng);
      Vec2 u(next_float(rrng), next_float(rrng));
      Vec3 wi = warp::uniform_sphere(u);
      wi.z = std::fabs(wi.z);
      if (i & 1) {
        BsdfSample s = b.sample(wo, ul, Vec2(next_float(rrng), next_float(rrng)));
        if (s) wi = s.wi;
      }
      Color f1 = b.eval(wo, wi), f2 = b.eval(wi, wo);
      if (!is_finite(f1) || !is_finite(f2)) {
        ++r.bad_values;
        fail("finite");
        continue;
      }
      // Support: where f > 0 the sampler must be able to go (pdf > 0), or the estimator is biased.
      if (max_component(f1) > 0.f && !(b.pdf(wo, wi) > 0.f)) {
        ++r.unsampled_support;
        fail("support");
      }
      // Helmholtz reciprocity f(wo, wi) = f(wi, wo) [Veach 1997, sec. 6.2].
      for (int c = 0; c < 3; ++c) r.reciprocity_error = std::max(r.reciprocity_error, rel_diff(f1[c], f2[c]));
    }
    if (r.reciprocity_error > kReciprocityTol) fail("reciprocity");
  }
  return finish();
}

// ---------------------------------------------------------------- a BRDF type over a parameter grid
// Runs every (parameter set, theta_o) case; results in grid order (parameter-major). Each case has
// its own seed, so results do not depend on threads, order or which subset runs.
template <class B>
std::vector<CaseResult> run_bsdf_tests(const std::vector<Params>& grid, const TestOptions& opt) {
  TestOptions o = opt;
  if (!o.family_size) o.family_size = suite_test_count();
  struct Job {
    std::size_t param, theta;
  };
  std::vector<Job> jobs;
  for (std::size_t p = 0; p < grid.size(); ++p)
    for (std::size_t t = 0; t < o.thetas_deg.size(); ++t) jobs.push_back({p, t});
  std::vector<B> instances;
  for (const Params& p : grid) instances.push_back(B::from_params(p));
  std::vector<CaseResult> out(jobs.size());
  auto one = [&](std::size_t j) {
    const Job& job = jobs[j];
    std::string label = grid[job.param].to_string();
    // The seed depends on the BRDF, the parameters and theta_o, not on the position in a filtered run.
    std::uint64_t seed = mix64(o.seed ^ mix64(name_hash(B::kName) ^ mix64(name_hash(label) + name_hash(
        std::to_string(o.thetas_deg[job.theta])))));
    out[j] = run_case(instances[job.param], label, o.thetas_deg[job.theta], o, seed);
  };
  if (o.parallel)
    tbb::parallel_for(std::size_t(0), jobs.size(), one);
  else
    for (std::size_t j = 0; j < jobs.size(); ++j) one(j);
  return out;
}
template <class B> std::vector<CaseResult> run_bsdf_tests(const TestOptions& opt) {
  return run_bsdf_tests<B>(B::test_grid(), opt);
}

}  // namespace rendeq::bsdftest
