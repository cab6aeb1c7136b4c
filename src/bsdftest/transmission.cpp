// Check 7 of the BRDF tester for a delta BSDF with transmission (include/rendeq/bsdf/testing.hpp,
// docs/brdf-tests.md, "What is tested", item 7): the analogue of the mirror's exact test, from both sides.
#include <algorithm>
#include <cmath>
#include "rendeq/bsdf/testing.hpp"

namespace rendeq::bsdftest {

namespace {

constexpr int kSamples = 4096;  // per side: lobe choices counted for the binomial test

// The tester's own Fresnel reflectance for light from the medium of index n_o onto that of index
// n_i at cos(theta) = c > 0, from the s and p amplitude coefficients
//   r_s = (n_o c - n_i c_t) / (n_o c + n_i c_t),  r_p = (n_i c - n_o c_t) / (n_i c + n_o c_t),
// R = (r_s^2 + r_p^2) / 2 [Hecht, "Optics", 4th ed., sec. 4.6.2, eq. 4.42-4.43], with Snell's
// n_o sin(theta) = n_i sin(theta_t) [eq. 4.4]; R = 1 beyond the critical angle. Written from the two
// indices (not from their ratio, as bsdf/dielectric.hpp does), so a ratio taken upside down shows.
double reference_fresnel(double c, double n_o, double n_i, double& c_t) {
  const double sin_t = n_o / n_i * std::sqrt(std::max(0.0, 1.0 - c * c));
  if (sin_t >= 1.0) {
    c_t = 0.0;
    return 1.0;
  }
  c_t = std::sqrt(1.0 - sin_t * sin_t);
  const double rs = (n_o * c - n_i * c_t) / (n_o * c + n_i * c_t), rp = (n_i * c - n_o * c_t) / (n_i * c + n_o * c_t);
  return 0.5 * (rs * rs + rp * rp);
}

// What one side of the interface must give: the two directions, R and T, the indices of wo's and
// of the transmitted side.
struct Expected {
  DVec3 refl{0.0}, refr{0.0};
  double R = 1.0, T = 0.0, n_o = 1.0, n_i = 1.0;
};
Expected expected(const DVec3& wo, double eta) {
  Expected e;
  const bool outside = wo.z > 0.0;
  e.n_o = outside ? 1.0 : eta;
  e.n_i = outside ? eta : 1.0;
  double c_t = 0.0;
  e.R = eta == 1.0 ? 0.0 : reference_fresnel(std::fabs(wo.z), e.n_o, e.n_i, c_t);
  if (eta == 1.0) c_t = std::fabs(wo.z);
  e.T = 1.0 - e.R;
  e.refl = DVec3(-wo.x, -wo.y, wo.z);  // reflection about the normal [pbrt-v4, sec. 9.3]
  // Refraction: the tangential part scaled by n_o / n_i and reversed, on the other side [Hecht, sec. 4.4].
  const double k = e.n_o / e.n_i;
  e.refr = DVec3(-k * wo.x, -k * wo.y, outside ? -c_t : c_t);
  return e;
}

double dist(const Vec3& a, const DVec3& b) {
  return std::max({std::fabs(a.x - b.x), std::fabs(a.y - b.y), std::fabs(a.z - b.z)});
}
double rel(double a, double b) {
  const double m = std::max(std::fabs(a), std::fabs(b));
  return m > 0.0 ? std::fabs(a - b) / m : 0.0;
}

struct SideResult {
  int reflections = 0, samples = 0;
  double importance_albedo = 0.0;
};

void fail(CaseResult& r, const char* what) {
  if (std::find(r.failures.begin(), r.failures.end(), what) == r.failures.end()) r.failures.emplace_back(what);
}

// One sample pair (radiance and importance, same random numbers) against the expected lobes.
void check_sample(const BrdfView& b, const Vec3& wo, const Expected& e, float ul, Vec2 u, CaseResult& r, SideResult& sr) {
  const BsdfSample s = b.sample(wo, ul, u, TransportMode::kRadiance);
  const BsdfSample si = b.sample(wo, ul, u, TransportMode::kImportance);
  if (!s || !s.is_delta() || !si || dist(si.wi, DVec3(s.wi)) != 0.0) return fail(r, "delta");
  const bool reflected = double(s.wi.z) * double(wo.z) > 0.0;
  sr.reflections += reflected;
  ++sr.samples;
  const double d = dist(s.wi, reflected ? e.refl : e.refr);
  r.delta_error = std::max(r.delta_error, d);
  if (!(d <= kDeltaTol)) fail(r, "delta");
  // The lobe's discrete probability is R or T (all lobes in the context) [pbrt-v4, sec. 9.5.2].
  const double p = reflected ? e.R : e.T;
  r.pdf_error = std::max(r.pdf_error, rel(s.pdf, p));
  if (!(rel(s.pdf, p) <= kConsistencyTol)) fail(r, "fresnel");
  // weight x probability: R, or T (n_o / n_i)^2 for radiance and T for importance [Veach 1997, sec. 5.2].
  const double scale = reflected ? 1.0 : (e.n_o / e.n_i) * (e.n_o / e.n_i);
  for (int k = 0; k < 3; ++k) {
    const double wr = double(s.weight[k]) * s.pdf, wi = double(si.weight[k]) * si.pdf;
    r.weight_error = std::max({r.weight_error, rel(wr, p * scale), rel(wi, p)});
    if (!(rel(wr, p * scale) <= kConsistencyTol)) fail(r, "eta2");
    if (!(rel(wi, p) <= kConsistencyTol)) fail(r, "adjoint");
  }
  sr.importance_albedo += double(si.weight.x);
  // eval and pdf are 0 at the delta directions
  if (!is_black(b.eval(wo, s.wi)) || b.pdf(wo, s.wi) != 0.f) fail(r, "delta");
}

// Generalised reciprocity of the refraction, f(wo, wi) / n_o^2 = f(wi, wo) / n_i^2 [Veach 1997,
// sec. 6.2, eq. 6.5]: for the delta lobes (with the solid-angle Jacobian of refraction
// d(omega_i) / d(omega_o) = n_o^2 cos_o / (n_i^2 cos_i) [Veach 1997, eq. 5.9]) it reads
// (w p)(wo -> wi) n_i^4 = (w p)(wi -> wo) n_o^4, and refracting wi back gives wo. wi is a float:
// near grazing its rounding moves T(wi) and the way back by far more than float rounding (T and
// the refraction are ill-conditioned there), so the way back is compared with the exact refraction
// of the float wi, and the relation is allowed the difference of the exact T at wo and at wi.
void check_reverse(const BrdfView& b, const Vec3& wo, const Expected& e, CaseResult& r) {
  if (!(e.T > 1e-6)) return;
  const float force_t = std::nextafter(1.f, 0.f);  // u_lobe at its top: the refraction
  const BsdfSample f = b.sample(wo, force_t, Vec2(0.5f), TransportMode::kRadiance);
  if (!f || double(f.wi.z) * double(wo.z) > 0.0) return fail(r, "delta");
  const double eta = e.n_o == 1.0 ? e.n_i : e.n_o;
  const Expected back_e = expected(DVec3(f.wi), eta);
  const BsdfSample back = b.sample(f.wi, force_t, Vec2(0.5f), TransportMode::kRadiance);
  if (!back || double(back.wi.z) * double(f.wi.z) > 0.0) return fail(r, "reciprocity");
  const double d = dist(back.wi, back_e.refr);
  r.delta_error = std::max(r.delta_error, d);
  if (!(d <= kDeltaTol)) fail(r, "reciprocity");
  const double lhs = double(f.weight.x) * f.pdf * std::pow(e.n_i, 4.0);
  const double rhs = double(back.weight.x) * back.pdf * std::pow(e.n_o, 4.0);
  r.reciprocity_error = std::max(r.reciprocity_error, rel(lhs, rhs));
  if (!(rel(lhs, rhs) <= kConsistencyTol + rel(e.T, back_e.T))) fail(r, "reciprocity");
}

// The fraction of reflections against R: binomial, two-sided at `level` [Press et al., NR, sec. 6.4];
// exact when R is 0 or 1.
void check_frequency(const SideResult& sr, const Expected& e, double level, CaseResult& r) {
  const double n = sr.samples, k = sr.reflections;
  if (e.R <= 0.0 || e.R >= 1.0) {
    if (k != n * e.R) fail(r, "frequency");
    return;
  }
  const double sigma = std::sqrt(n * e.R * (1.0 - e.R));
  if (!(std::fabs(k - n * e.R) <= normal_two_sided_quantile(level) * sigma + 0.5)) fail(r, "frequency");
}

}  // namespace

void check_delta_transmission(const BrdfView& b, const Vec3& wo_out, std::uint64_t seed, double level, CaseResult& r) {
  r.delta = true;
  const std::optional<double> eta = b.relative_ior();
  if (!eta || !(*eta > 0.0)) return fail(r, "relative_ior");  // the tester needs the BSDF's eta
  pcg32 rng(seed, 5);
  double albedo = 0.0;
  int n = 0;
  for (const Vec3 wo : {wo_out, Vec3(wo_out.x, wo_out.y, -wo_out.z)}) {  // outside, then inside
    const Expected e = expected(DVec3(wo), *eta);
    SideResult sr;
    for (int i = 0; i < kSamples; ++i) {
      const float ul = next_float(rng);
      const Vec2 u(next_float(rng), next_float(rng));
      check_sample(b, wo, e, ul, u, r, sr);
    }
    check_reverse(b, wo, e, r);
    check_frequency(sr, e, level, r);
    albedo = std::max(albedo, sr.importance_albedo / std::max(1, sr.samples));
    n += sr.samples;
  }
  // Energy: the importance weights (the adjoint's albedo, which conserves power) are R + T = 1.
  r.albedo = Color(float(albedo));
  r.albedo_samples = std::uint64_t(n);
  if (!(albedo <= 1.0 + kAlbedoTol)) fail(r, "energy");
  r.pdf_mass = 1.0;
  r.sampled_mass = n == 2 * kSamples ? 1.0 : double(n) / (2.0 * kSamples);
}

}  // namespace rendeq::bsdftest
