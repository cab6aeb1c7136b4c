// The checks of one BRDF test case (include/rendeq/bsdf/testing.hpp, docs/brdf-tests.md), one
// function each, and the runner over a parameter grid.
#include <tbb/parallel_for.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include "rendeq/bsdf/testing.hpp"

namespace rendeq::bsdftest {

namespace {

std::uint64_t name_hash(std::string_view s) {  // FNV-1a [Fowler, Noll, Vo 1991]
  std::uint64_t h = 1469598103934665603ULL;
  for (char c : s) h = (h ^ std::uint64_t(static_cast<unsigned char>(c))) * 1099511628211ULL;
  return h;
}

double rel_diff(double a, double b) {
  double m = std::max(std::fabs(a), std::fabs(b));
  return m > 0.0 ? std::fabs(a - b) / m : 0.0;
}

// What the checks of one case share: the BRDF, wo, the options, the seed, the per-test level and
// the result they fill in.
struct Case {
  const BrdfView& b;
  Vec3 wo;
  double theta_deg;
  const TestOptions& opt;
  std::uint64_t seed;
  double level;  // Sidak per-test level
  CaseResult& r;
  void fail(const char* what) {  // each failed check named once, in the order found
    if (std::find(r.failures.begin(), r.failures.end(), what) == r.failures.end()) r.failures.emplace_back(what);
  }
};

// 6. Delta BRDFs: every sample is the exact reflection with one constant weight (the reference
// albedo where there is one), eval and pdf are 0 there and elsewhere, and the albedo is <= 1.
void check_delta(Case& c) {
  CaseResult& r = c.r;
  const Vec3& wo = c.wo;
  r.delta = true;
  pcg32 rng(c.seed, 4);
  const DVec3 refl(-wo.x, -wo.y, wo.z);  // reflection about the normal [pbrt-v4, sec. 9.3]
  std::optional<Color> first;
  for (int i = 0; i < 256; ++i) {
    float ul = next_float(rng);
    Vec2 u(next_float(rng), next_float(rng));
    BsdfSample s = c.b.sample(wo, ul, u);
    if (!s || !s.is_delta()) {
      c.fail("delta");
      continue;
    }
    double d = std::max({std::fabs(s.wi.x - refl.x), std::fabs(s.wi.y - refl.y), std::fabs(s.wi.z - refl.z)});
    if (!first) first = s.weight;
    for (int k = 0; k < 3; ++k) d = std::max(d, double(std::fabs(s.weight[k] - (*first)[k])));
    if (r.reference)
      for (int k = 0; k < 3; ++k) d = std::max(d, double(std::fabs(s.weight[k] - (*r.reference)[k])));
    r.delta_error = std::max(r.delta_error, d);
    if (!(d <= kDeltaTol)) c.fail("delta");
    // eval and pdf of the reflection itself and of any other direction are 0
    Vec3 other = warp::uniform_sphere(Vec2(next_float(rng), next_float(rng)));
    for (const Vec3& wi : {s.wi, other, Vec3(std::fabs(other.x), other.y, std::fabs(other.z))})
      if (!is_black(c.b.eval(wo, wi)) || c.b.pdf(wo, wi) != 0.f) c.fail("delta");
  }
  if (first) {
    r.albedo = *first;
    r.albedo_samples = 256;
    for (int k = 0; k < 3; ++k)
      if (!(r.albedo[k] <= 1.0 + kAlbedoTol) || !(r.albedo[k] >= 0.f)) c.fail("energy");
  }
  r.sampled_mass = first ? 1.0 : 0.0;
  r.pdf_mass = 1.0;
}

// 1 and 3: the expected histogram of pdf() on the lobe-centred chart, filled with opt.samples
// samples; on the same samples, the consistency of sample() (pdf and weight against pdf() and
// eval(), no sample where the pdf is 0, nothing non-finite).
Histogram sample_histogram(Case& c) {
  CaseResult& r = c.r;
  const BrdfView& b = c.b;
  const Vec3& wo = c.wo;
  const TestOptions& opt = c.opt;
  const bool transmits = b.flags() & kTransmission;
  Chart chart = Chart::make(wo, b.lobe_axis(wo), b.half_vector_lobe(), transmits ? b.relative_ior().value_or(0.0) : 0.0);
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
  Histogram h = make_histogram(density, opt.rings, opt.sectors, opt.samples, chart.eta > 0.0);
  if (bad_pdf) {
    r.bad_values += bad_pdf;
    c.fail("finite");
  }
  pcg32 rng(c.seed, 1);
  h.samples = opt.samples;
  for (std::uint64_t i = 0; i < opt.samples; ++i) {
    float ul = next_float(rng);
    Vec2 u(next_float(rng), next_float(rng));
    BsdfSample s = b.sample(wo, ul, u);
    if (!s) {
      ++h.rejected;
      continue;
    }
    if (!is_finite(s.wi) || !is_finite(s.weight) || !std::isfinite(s.pdf) ||
        std::fabs(glm::length(DVec3(s.wi)) - 1.0) > 1e-5) {
      ++r.bad_values;
      c.fail("finite");
      ++h.rejected;
      continue;
    }
    float p = b.pdf(wo, s.wi);
    if (!(p > 0.f)) {  // a sample where the pdf is 0 fails at once
      ++r.zero_pdf_samples;
      c.fail("zero-pdf");
    } else {
      r.pdf_error = std::max(r.pdf_error, rel_diff(s.pdf, p));
      Color f = b.eval(wo, s.wi);
      for (int k = 0; k < 3; ++k) {
        double expect = double(f[k]) * std::fabs(double(s.wi.z)) / double(p);  // f cos / pdf [pbrt-v4, sec. 9.1]
        r.weight_error = std::max(r.weight_error, rel_diff(s.weight[k], expect));
      }
    }
    double cs, cphi;
    if (chart.coords(s.wi, cs, cphi)) h.observed[h.cell(cs, cphi)] += 1.0;
    else ++h.rejected;
  }
  return h;
}

// 3. The consistency errors found by sample_histogram against their tolerance.
void check_consistency(Case& c) {
  if (c.r.pdf_error > kConsistencyTol || c.r.weight_error > kConsistencyTol) c.fail("consistency");
}

// The histogram image of a case (failed chi-square, or every case with opt.all_histograms).
void write_case_histogram(Case& c, const Histogram& h) {
  char name[64];
  std::snprintf(name, sizeof name, "-theta%05.1f-seed%016llx.png", c.theta_deg, (unsigned long long)c.seed);
  c.r.png = c.opt.png_dir + "/brdf-test-" + c.r.brdf + name;
  try {
    write_histogram_png(c.r.png, h);
  } catch (const std::exception&) {
    c.r.png = "(could not write " + c.r.png + ")";
  }
}

// 1. Chi-square goodness of fit of the samples against the pdf's cells.
void check_chi_square(Case& c, const Histogram& h) {
  ChiSquare cs = chi_square(h);
  if (cs.dof < 1) {  // one pooled bin: a statistic with no degree of freedom is no evidence either way
    char what[160];
    std::snprintf(what, sizeof what, "too few samples for chi-square: %llu samples of %s at theta_o = %.1f "
                  "fill only one bin expecting >= 5 (need more samples)", (unsigned long long)c.opt.samples,
                  c.r.brdf.c_str(), c.theta_deg);
    throw std::invalid_argument(what);
  }
  c.r.chi2 = cs.statistic;
  c.r.dof = cs.dof;
  c.r.p_value = cs.p_value;
  const bool failed = !(cs.p_value >= c.level);
  if (failed) c.fail("chi2");
  if ((failed || c.opt.all_histograms) && !c.opt.png_dir.empty()) write_case_histogram(c, h);
}

// 2. Mass: binomial test of the fraction of returned samples against the pdf's integral.
void check_mass(Case& c, const Histogram& h) {
  CaseResult& r = c.r;
  const std::uint64_t n = c.opt.samples;
  r.pdf_mass = h.pdf_mass;
  r.sampled_mass = double(n - h.rejected) / double(n);
  double m = std::clamp(h.pdf_mass, 0.0, 1.0);
  double sigma = std::sqrt(m * (1.0 - m) / double(n));  // binomial [Press et al., NR, sec. 6.4]
  r.mass_tolerance = kMassTol + h.quad_error + normal_upper_quantile(c.level / 2.0) * sigma;
  if (!(std::fabs(h.pdf_mass - r.sampled_mass) <= r.mass_tolerance)) c.fail("mass");
}

// The mean sample weight (the directional albedo) and its standard error, drawn in looks.
struct AlbedoEstimate {
  std::uint64_t n = 0;
  DVec3 sum{0.0}, sum2{0.0}, mean{0.0}, se{0.0};
};

// Adds `count` samples of the weight to the estimate.
void draw_albedo(Case& c, pcg32& rng, std::uint64_t count, AlbedoEstimate& a) {
  for (std::uint64_t i = 0; i < count; ++i) {
    float ul = next_float(rng);
    Vec2 u(next_float(rng), next_float(rng));
    // A BSDF with transmission: the importance weights, whose albedo is that of power (the
    // radiance weights of refraction carry (eta_o / eta_i)^2, above 1 from inside) [Veach 1997, sec. 5.2].
    const bool transmits = c.b.flags() & kTransmission;
    BsdfSample s = c.b.sample(c.wo, ul, u, transmits ? TransportMode::kImportance : TransportMode::kRadiance);
    if (!s) continue;
    DVec3 w(s.weight);
    if (!is_finite(s.weight) || w.x < 0.0 || w.y < 0.0 || w.z < 0.0) {
      ++c.r.bad_values;
      c.fail("finite");
      continue;
    }
    a.sum += w;
    a.sum2 += w * w;
  }
  a.n += count;
  const std::uint64_t n = a.n;
  a.mean = a.sum / double(n);
  // Sample variance and standard error of the mean [Press et al., Numerical Recipes, sec. 14.1].
  DVec3 var = glm::max(a.sum2 / double(n) - a.mean * a.mean, DVec3(0.0)) *
              (double(n) / double(std::max<std::uint64_t>(n - 1, 1)));
  a.se = glm::sqrt(var / double(n));
}

// 5. Energy: directional albedo = E[weight] <= 1 [Veach 1997, sec. 6.3], more samples near grazing,
// and equal to the reference albedo where there is one. Two looks: if the first cannot tell the
// albedo from 1 (mean + z sigma > 1 in a channel) it goes on to opt.albedo_escalation times the
// samples. Each look tests at half the per-test level, so the two together keep the level
// (Bonferroni over the looks) [Pocock 1977, group sequential designs].
void check_energy(Case& c) {
  CaseResult& r = c.r;
  const TestOptions& opt = c.opt;
  pcg32 rng(c.seed, 2);
  const double za = normal_upper_quantile(c.level / 2.0), zr = normal_upper_quantile(c.level / 4.0);
  AlbedoEstimate a;
  auto exceeds = [&](double z) {
    for (int k = 0; k < 3; ++k)
      if (!(a.mean[k] - 1.0 <= z * a.se[k] + kAlbedoTol)) return true;
    return false;
  };
  draw_albedo(c, rng, opt.albedo_samples * (c.theta_deg >= kGrazingThetaDeg ? kGrazingAlbedoFactor : 1), a);
  bool over = exceeds(za);
  bool undecided = false;
  for (int k = 0; k < 3; ++k) undecided |= a.mean[k] + za * a.se[k] > 1.0 - kAlbedoTol;
  if (!over && undecided && opt.albedo_escalation > 1) {
    draw_albedo(c, rng, a.n * (opt.albedo_escalation - 1), a);
    over = exceeds(za);
  }
  if (over) c.fail("energy");
  r.albedo = Color(a.mean);
  r.albedo_sigma = Color(a.se);
  r.albedo_samples = a.n;
  if (r.reference)
    for (int k = 0; k < 3; ++k)
      if (!(std::fabs(a.mean[k] - (*r.reference)[k]) <= zr * a.se[k] + kAlbedoTol)) c.fail("reference");
}

// 4. Reciprocity and support on pairs (wo, wi): wi uniform on the hemisphere or drawn from sample().
void check_reciprocity(Case& c) {
  CaseResult& r = c.r;
  const BrdfView& b = c.b;
  const Vec3& wo = c.wo;
  pcg32 rng(c.seed, 3);
  for (int i = 0; i < c.opt.reciprocity_pairs; ++i) {
    float ul = next_float(rng);
    Vec2 u(next_float(rng), next_float(rng));
    const bool transmits = b.flags() & kTransmission;
    Vec3 wi = warp::uniform_sphere(u);
    if (!transmits) wi.z = std::fabs(wi.z);
    if (i & 1) {
      BsdfSample s = b.sample(wo, ul, Vec2(next_float(rng), next_float(rng)));
      if (s) wi = s.wi;
    }
    Color f1 = b.eval(wo, wi), f2 = b.eval(wi, wo);
    if (!is_finite(f1) || !is_finite(f2)) {
      ++r.bad_values;
      c.fail("finite");
      continue;
    }
    // Support: where f > 0 the sampler must be able to go (pdf > 0), or the estimator is biased.
    if (max_component(f1) > 0.f && !(b.pdf(wo, wi) > 0.f)) {
      ++r.unsampled_support;
      c.fail("support");
    }
    // Helmholtz reciprocity f(wo, wi) = f(wi, wo) [Veach 1997, sec. 6.2]; with transmission the
    // generalised f(wo, wi) / eta_o^2 = f(wi, wo) / eta_i^2, eta_x the index on x's side [eq. 6.5].
    double s1 = 1.0, s2 = 1.0;
    if (transmits && double(wi.z) * double(wo.z) < 0.0) {
      const double eta = b.relative_ior().value_or(1.0);
      const double eta_o = wo.z > 0.f ? 1.0 : eta, eta_i = wi.z > 0.f ? 1.0 : eta;
      s1 = 1.0 / (eta_o * eta_o), s2 = 1.0 / (eta_i * eta_i);
    }
    for (int k = 0; k < 3; ++k)
      r.reciprocity_error = std::max(r.reciprocity_error, rel_diff(f1[k] * s1, f2[k] * s2));
  }
  if (r.reciprocity_error > kReciprocityTol) c.fail("reciprocity");
}

}  // namespace

CaseResult run_case(const BrdfView& b, const std::string& params_label, double theta_deg, const TestOptions& opt,
                    std::uint64_t case_seed) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseResult r;
  r.brdf = std::string(b.name());
  r.params = params_label;
  r.theta_deg = theta_deg;
  const Vec3 wo = outgoing_direction(theta_deg);
  const std::size_t family = opt.family_size ? opt.family_size : suite_test_count();
  Case c{b, wo, theta_deg, opt, case_seed, sidak_level(kAlpha, family), r};
  r.reference = b.reference_albedo(wo);
  if ((b.flags() & kSpecular) && (b.flags() & kTransmission)) {
    check_delta_transmission(b, wo, case_seed, c.level, r);
  } else if (b.flags() & kSpecular) {
    check_delta(c);
  } else {
    const Histogram h = sample_histogram(c);
    check_consistency(c);
    check_chi_square(c, h);
    check_mass(c, h);
    check_energy(c);
    check_reciprocity(c);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::vector<CaseResult> run_grid(const std::vector<const BrdfView*>& instances, const std::vector<std::string>& labels,
                                 const TestOptions& opt) {
  TestOptions o = opt;
  if (!o.family_size) o.family_size = suite_test_count();
  struct Job {
    std::size_t param;
    double theta;
  };
  std::vector<Job> jobs;
  for (std::size_t p = 0; p < instances.size(); ++p)
    for (double t : case_thetas(instances[p]->flags(), o.thetas_deg)) jobs.push_back({p, t});
  std::vector<CaseResult> out(jobs.size());
  auto one = [&](std::size_t j) {
    const Job& job = jobs[j];
    const BrdfView& b = *instances[job.param];
    const std::string& label = labels[job.param];
    // The seed depends on the BRDF, the parameters and theta_o, not on the position in a filtered run.
    std::uint64_t seed = mix64(o.seed ^ mix64(name_hash(b.name()) ^ mix64(name_hash(label) + name_hash(
        std::to_string(job.theta)))));
    out[j] = run_case(b, label, job.theta, o, seed);
  };
  if (o.parallel)
    tbb::parallel_for(std::size_t(0), jobs.size(), one);
  else
    for (std::size_t j = 0; j < jobs.size(); ++j) one(j);
  return out;
}

}  // namespace rendeq::bsdftest
