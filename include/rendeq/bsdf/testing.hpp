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
//   6. delta BRDFs (flags() & kSpecular): exact reflection, constant weight, eval = pdf = 0 elsewhere;
//      delta BSDFs with transmission (src/bsdftest/transmission.cpp): from both sides, the exact
//      reflected and refracted directions, their discrete probabilities against the tester's own
//      Fresnel reflectance, the eta^2 radiance scaling and its absence for importance, generalised
//      reciprocity, the lobe frequencies (binomial) and energy.
//
// Optional hooks a BRDF type may define (detected with requires-expressions, none is required):
//   Vec3 lobe_axis(const Vec3& wo) const;   axis of the histogram frame (default: the normal, +z)
//   static constexpr bool kHalfVectorLobe;  true: histogram the half vector h = normalize(wo + wi)
//                                          around lobe_axis instead of wi (Blinn-Phong-like lobes)
//   std::optional<Color> reference_albedo(const Vec3& wo) const;  exact albedo where known
//   double relative_ior() const;            a BSDF with transmission: eta = eta_inside / eta_outside
#include <pcg_random.hpp>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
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
// With half_vector and eta > 0 (a BSDF with transmission, eta = eta_inside / eta_outside, axis the
// normal) the chart covers both sides: a reflected wi at the point h = normalize(wo + wi) of the
// upper half (h.z > 0) and a refracted one at -h, h = normalize(eta_p wi + wo) turned to h.z > 0,
// on the lower half, with d(omega_i) / d(omega_h) = 4 |wo.h| or (wi.h + wo.h / eta_p)^2 / |wi.h|
// [Walter et al. 2007, eq. 14 and 17].
struct Chart {
  DVec3 wo{0.0}, axis{0.0, 0.0, 1.0}, ex{1.0, 0.0, 0.0}, ey{0.0, 1.0, 0.0};
  bool half_vector = false;
  double eta = 0.0;
  static Chart make(const Vec3& wo, const Vec3& axis, bool half_vector, double eta = 0.0);
  // Coordinates of a direction wi; false if it has none (half vector of wi = -wo).
  bool coords(const Vec3& wi, double& s, double& phi) const;
  // The direction at (s, phi) and d(omega_i) / (ds dphi); false where the point is no direction.
  bool direction(double s, double phi, Vec3& wi, double& jacobian) const;
  bool dielectric_direction(const DVec3& v, Vec3& wi, double& jacobian) const;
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
// two_sided: the fine grid is log-spaced towards both poles s = 0 and s = 2 (the two-sided chart).
Histogram make_histogram(const Density& density, int rings, int sectors, std::uint64_t samples, bool two_sided = false);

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

template <class B>
concept HasRelativeIor = requires(const B& b) {
  { b.relative_ior() } -> std::convertible_to<double>;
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
inline float next_float(pcg32& rng) { return to_unit_float(rng()); }

// Number of statistical tests of one parameter set at one theta_o: chi-square, mass, albedo <= 1 in
// each of 3 channels, and albedo == reference in each channel where a reference exists. Delta BRDFs
// are tested deterministically (0).
template <class B> std::size_t case_test_count(const B& b, const Vec3& wo) {
  if ((b.flags() & kSpecular) && (b.flags() & kTransmission)) return 2;  // the lobe frequency, from each side
  if (b.flags() & kSpecular) return 0;
  return 1 + 1 + 3 + (reference_albedo(b, wo) ? 3 : 0);
}
// The outgoing angles of the cases of a BSDF with the given flags: a non-delta BSDF with
// transmission is also tested from inside, at theta_o' = 180 - theta_o (wo.z < 0); a delta one
// tests both sides within each case.
inline std::vector<double> case_thetas(unsigned flags, const std::vector<double>& thetas) {
  std::vector<double> t = thetas;
  if ((flags & kTransmission) && !(flags & kSpecular))
    for (double x : thetas) t.push_back(180.0 - x);
  return t;
}
template <class B> std::size_t statistical_test_count(const std::vector<Params>& grid, const std::vector<double>& thetas) {
  std::size_t n = 0;
  for (const Params& p : grid) {
    B b = B::from_params(p);
    for (double t : case_thetas(b.flags(), thetas)) n += case_test_count(b, outgoing_direction(t));
  }
  return n;
}
// T for the whole list of BRDFs and their test_grid()s: the documented, fixed family size.
inline std::size_t suite_test_count(const std::vector<double>& thetas = default_thetas()) {
  std::size_t n = 0;
  for_each_bsdf_type([&]<class B>() { n += statistical_test_count<B>(B::test_grid(), thetas); });
  return n;
}

// ---------------------------------------------------------------- one case (src/bsdftest/checks.cpp)
// A BRDF under test behind one interface, so that the checks are compiled once (one function per
// check in src/bsdftest/checks.cpp): BrdfAdapter<B> wraps any type with the BRDF interface and its
// optional hooks.
class BrdfView {
 public:
  virtual ~BrdfView() = default;
  virtual std::string_view name() const = 0;
  virtual unsigned flags() const = 0;
  virtual Color eval(const Vec3& wo, const Vec3& wi, TransportMode mode = TransportMode::kRadiance) const = 0;
  virtual float pdf(const Vec3& wo, const Vec3& wi) const = 0;
  virtual BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u, TransportMode mode = TransportMode::kRadiance) const = 0;
  virtual std::optional<double> relative_ior() const = 0;
  virtual Vec3 lobe_axis(const Vec3& wo) const = 0;
  virtual bool half_vector_lobe() const = 0;
  virtual std::optional<Color> reference_albedo(const Vec3& wo) const = 0;
};

template <class B> class BrdfAdapter final : public BrdfView {
 public:
  explicit BrdfAdapter(const B& b) : b_(b) {}
  std::string_view name() const override { return B::kName; }
  unsigned flags() const override { return unsigned(b_.flags()); }
  // The transport mode reaches BSDFs that take a context (the broken variants of the tests may not).
  Color eval(const Vec3& wo, const Vec3& wi, TransportMode mode) const override {
    if constexpr (requires { b_.eval(wo, wi, BsdfContext{}); }) return b_.eval(wo, wi, BsdfContext{kAllFlags, mode});
    else return b_.eval(wo, wi);
  }
  float pdf(const Vec3& wo, const Vec3& wi) const override { return b_.pdf(wo, wi); }
  BsdfSample sample(const Vec3& wo, float u_lobe, Vec2 u, TransportMode mode) const override {
    if constexpr (requires { b_.sample(wo, u_lobe, u, BsdfContext{}); })
      return b_.sample(wo, u_lobe, u, BsdfContext{kAllFlags, mode});
    else return b_.sample(wo, u_lobe, u);
  }
  std::optional<double> relative_ior() const override {
    if constexpr (HasRelativeIor<B>) return b_.relative_ior();
    else return std::nullopt;
  }
  Vec3 lobe_axis(const Vec3& wo) const override { return bsdftest::lobe_axis(b_, wo); }
  bool half_vector_lobe() const override { return bsdftest::half_vector_lobe<B>(); }
  std::optional<Color> reference_albedo(const Vec3& wo) const override { return bsdftest::reference_albedo(b_, wo); }

 private:
  const B& b_;
};

// 6 for a delta BSDF with transmission (src/bsdftest/transmission.cpp): fills r.delta_error, the
// albedo and the failures; `level` is the per-test (Sidak) level of its two binomial tests.
void check_delta_transmission(const BrdfView& b, const Vec3& wo, std::uint64_t seed, double level, CaseResult& r);

// Every check of one (parameter set, theta_o) case with its own seed.
CaseResult run_case(const BrdfView& b, const std::string& params_label, double theta_deg, const TestOptions& opt,
                    std::uint64_t case_seed);

// Runs every (parameter set, theta_o) case of the instances of one BRDF type (labels[i] names the
// parameters of instances[i]); results in grid order (parameter-major). Each case has its own seed,
// so results do not depend on threads, order or which subset runs.
std::vector<CaseResult> run_grid(const std::vector<const BrdfView*>& instances, const std::vector<std::string>& labels,
                                 const TestOptions& opt);

// ---------------------------------------------------------------- a BRDF type over a parameter grid
// run_grid over B::from_params of every parameter set of the grid.
template <class B>
std::vector<CaseResult> run_bsdf_tests(const std::vector<Params>& grid, const TestOptions& opt) {
  std::vector<B> instances;
  std::vector<BrdfAdapter<B>> adapters;
  std::vector<std::string> labels;
  instances.reserve(grid.size());
  adapters.reserve(grid.size());
  for (const Params& p : grid) {
    instances.push_back(B::from_params(p));
    labels.push_back(p.to_string());
  }
  std::vector<const BrdfView*> views;
  for (const B& b : instances) views.push_back(&adapters.emplace_back(b));
  return run_grid(views, labels, opt);
}
template <class B> std::vector<CaseResult> run_bsdf_tests(const TestOptions& opt) {
  return run_bsdf_tests<B>(B::test_grid(), opt);
}

}  // namespace rendeq::bsdftest
