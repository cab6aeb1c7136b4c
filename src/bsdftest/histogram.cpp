// Lobe-centred histograms of sampled directions, their expected counts and the chi-square test.
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <queue>
#include "rendeq/bsdf/testing.hpp"
#include "rendeq/io/output.hpp"

namespace rendeq::bsdftest {

Chart Chart::make(const Vec3& wo, const Vec3& axis, bool half_vector, double eta) {
  Chart c;
  c.wo = glm::normalize(DVec3(wo));
  c.axis = glm::normalize(DVec3(axis));
  c.half_vector = half_vector;
  c.eta = half_vector ? eta : 0.0;
  // Orthonormal basis around the axis [Duff et al. 2017, "Building an Orthonormal Basis, Revisited", listing 3].
  const DVec3& n = c.axis;
  double sign = std::copysign(1.0, n.z), a = -1.0 / (sign + n.z), b = n.x * n.y * a;
  c.ex = DVec3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
  c.ey = DVec3(b, sign + n.y * n.y * a, -n.y);
  return c;
}

bool Chart::coords(const Vec3& wi, double& s, double& phi) const {
  DVec3 d = glm::normalize(DVec3(wi));
  if (half_vector && eta > 0.0) {  // both sides (the chart's comment in testing.hpp)
    const bool reflect = d.z * wo.z > 0.0;
    const double etap = reflect ? 1.0 : wo.z > 0.0 ? eta : 1.0 / eta;
    DVec3 h = etap * d + wo;
    const double len = glm::length(h);
    if (!(len > 1e-300)) return false;
    h /= len;
    if (h.z < 0.0) h = -h;
    d = reflect ? h : -h;
  } else if (half_vector) {
    DVec3 h = wo + d;
    double len = glm::length(h);
    if (!(len > 1e-300)) return false;
    d = h / len;
  }
  DVec3 e = d - axis;
  s = 0.5 * glm::dot(e, e);  // 1 - cos = |d - axis|^2 / 2 for unit vectors, exact near the axis
  phi = std::atan2(glm::dot(d, ey), glm::dot(d, ex));
  if (phi < 0.0) phi += 2.0 * M_PI;
  if (!(phi < 2.0 * M_PI)) phi = 0.0;
  return true;
}

// d(omega) = sin(theta) d(theta) d(phi) = d(cos theta) d(phi) = ds d(phi) [pbrt-v4, sec. 4.2.2].
bool Chart::direction(double s, double phi, Vec3& wi, double& jacobian) const {
  double cos_t = 1.0 - s, sin_t = std::sqrt(std::max(0.0, s * (2.0 - s)));
  DVec3 v = sin_t * (std::cos(phi) * ex + std::sin(phi) * ey) + cos_t * axis;
  if (!half_vector) {
    wi = Vec3(v);
    jacobian = 1.0;
    return true;
  }
  if (eta > 0.0) return dielectric_direction(v, wi, jacobian);
  double d = glm::dot(wo, v);
  if (!(d > 0.0)) return false;
  // wi = 2 (wo.h) h - wo, d(omega_i) = 4 (wo.h) d(omega_h) [Walter et al. 2007, eq. 14]
  DVec3 w = 2.0 * d * v - wo;
  wi = Vec3(glm::normalize(w));
  jacobian = 4.0 * d;
  return true;
}

// The two-sided chart's point v: reflection about h = v (v.z >= 0) or refraction about h = -v.
bool Chart::dielectric_direction(const DVec3& v, Vec3& wi, double& jacobian) const {
  const bool reflect = v.z >= 0.0;
  const DVec3 h = reflect ? v : -v;
  const double dwo = glm::dot(wo, h);
  if (!(dwo * wo.z > 0.0)) return false;  // a back-facing microfacet
  DVec3 w;
  if (reflect) {
    w = 2.0 * dwo * h - wo;  // [Walter et al. 2007, eq. 13]
    if (!(w.z * wo.z > 0.0)) return false;
    jacobian = 4.0 * std::fabs(dwo);
  } else {
    // Refraction about h [Walter et al. 2007, eq. 40; pbrt-v4, sec. 9.5.1].
    double c = dwo, e = wo.z > 0.0 ? eta : 1.0 / eta;
    DVec3 n = h;
    if (c < 0.0) c = -c, n = -n;
    const double sin2_t = std::max(0.0, 1.0 - c * c) / (e * e);
    if (sin2_t >= 1.0) return false;
    w = -wo / e + (c / e - std::sqrt(1.0 - sin2_t)) * n;
    if (!(w.z * wo.z < 0.0)) return false;
    const double dwi = glm::dot(w, h), den = dwi + dwo / e;
    jacobian = den * den / std::fabs(dwi);
  }
  wi = Vec3(glm::normalize(w));
  return std::isfinite(jacobian);
}

namespace {
// 3-point Gauss-Legendre rule on [-1, 1] [Abramowitz & Stegun, table 25.4]
constexpr std::array<double, 3> kGlX{-0.7745966692414834, 0.0, 0.7745966692414834};
constexpr std::array<double, 3> kGlW{5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

double gauss3(const Density& f, double x0, double x1, double y0, double y1) {
  double hx = 0.5 * (x1 - x0), hy = 0.5 * (y1 - y0), cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1), sum = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) sum += kGlW[i] * kGlW[j] * f(cx + hx * kGlX[i], cy + hy * kGlX[j]);
  return sum * hx * hy;
}

// Adaptive quadrature on quadrants: accept the sum of the four children when it agrees with the
// parent's estimate to tol, else recurse with tol/2 [Press et al., Numerical Recipes, sec. 4.7
// (adaptive refinement), in 2D tensor form]. err accumulates |children - parent| of accepted nodes.
double adapt(const Density& f, double x0, double x1, double y0, double y1, double whole, double tol, int depth,
             int max_depth, double& err) {
  double xm = 0.5 * (x0 + x1), ym = 0.5 * (y0 + y1);
  double q[4] = {gauss3(f, x0, xm, y0, ym), gauss3(f, xm, x1, y0, ym), gauss3(f, x0, xm, ym, y1),
                 gauss3(f, xm, x1, ym, y1)};
  double sum = q[0] + q[1] + q[2] + q[3];
  if (depth >= max_depth || std::fabs(sum - whole) <= tol) {
    err += std::fabs(sum - whole);
    return sum;
  }
  double t = 0.5 * tol;
  return adapt(f, x0, xm, y0, ym, q[0], t, depth + 1, max_depth, err) +
         adapt(f, xm, x1, y0, ym, q[1], t, depth + 1, max_depth, err) +
         adapt(f, x0, xm, ym, y1, q[2], t, depth + 1, max_depth, err) +
         adapt(f, xm, x1, ym, y1, q[3], t, depth + 1, max_depth, err);
}
}  // namespace

double integrate_rect(const Density& f, double x0, double x1, double y0, double y1, double tol, int max_depth,
                      double* error) {
  double err = 0.0;
  double v = adapt(f, x0, x1, y0, y1, gauss3(f, x0, x1, y0, y1), tol, 0, max_depth, err);
  if (error) *error += err;
  return v;
}

int Histogram::cell(double s, double phi) const {
  int ring = int(std::upper_bound(s_edges.begin(), s_edges.end(), s) - s_edges.begin()) - 1;
  ring = std::clamp(ring, 0, rings - 1);
  int sector = std::clamp(int(phi / (2.0 * M_PI) * sectors), 0, sectors - 1);
  return ring * sectors + sector;
}

namespace {
struct Region {
  double x0, x1, y0, y1;
  double q[4];  // 3-point estimates of the quadrants
  double value, err;
  int depth;
  bool operator<(const Region& o) const { return err < o.err; }
};
Region make_region(const Density& f, double x0, double x1, double y0, double y1, double whole, int depth) {
  Region r{x0, x1, y0, y1, {}, 0.0, 0.0, depth};
  double xm = 0.5 * (x0 + x1), ym = 0.5 * (y0 + y1);
  int zero = 0, positive = 0;
  Density g = [&](double x, double y) {
    double v = f(x, y);
    (v > 0.0 ? positive : zero) += 1;
    return v;
  };
  r.q[0] = gauss3(g, x0, xm, y0, ym);
  r.q[1] = gauss3(g, xm, x1, y0, ym);
  r.q[2] = gauss3(g, x0, xm, ym, y1);
  r.q[3] = gauss3(g, xm, x1, ym, y1);
  r.value = r.q[0] + r.q[1] + r.q[2] + r.q[3];
  r.err = std::fabs(r.value - whole);
  // A support boundary (e.g. the horizon) lying wholly between the outermost nodes and the edge is
  // invisible to the nodes: both estimates agree and the piece "converges" to a wrong value. Probes
  // just inside the corners and edge midpoints reveal it; such a region then carries an error of a
  // tenth of its mass (the band outside the nodes is ~11% of each side) until it is split.
  if (zero == 0 || positive == 0) {
    const double e = 1e-9, px[3] = {x0 + e * (x1 - x0), xm, x1 - e * (x1 - x0)},
                 py[3] = {y0 + e * (y1 - y0), ym, y1 - e * (y1 - y0)};
    double probe_max = 0.0;
    bool hidden = false;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        if (i == 1 && j == 1) continue;
        double v = f(px[i], py[j]);
        probe_max = std::max(probe_max, v);
        hidden |= (v > 0.0) != (positive > 0);
      }
    if (hidden) r.err = std::max(r.err, 0.1 * std::max(std::fabs(r.value), probe_max * (x1 - x0) * (y1 - y0)));
  }
  return r;
}
}  // namespace

double integrate_cell(const Density& f, const std::vector<double>& x_cuts, double y0, double y1, double tol,
                      double& error) {
  constexpr int kMaxDepth = 20, kMaxSplits = 4000;
  std::priority_queue<Region> heap;
  double value = 0.0, err = 0.0, done_value = 0.0, done_err = 0.0;
  for (std::size_t k = 0; k + 1 < x_cuts.size(); ++k) {
    Region r = make_region(f, x_cuts[k], x_cuts[k + 1], y0, y1, gauss3(f, x_cuts[k], x_cuts[k + 1], y0, y1), 0);
    value += r.value;
    err += r.err;
    heap.push(r);
  }
  for (int split = 0; split < kMaxSplits && err > tol && !heap.empty(); ++split) {
    Region r = heap.top();
    heap.pop();
    value -= r.value;
    err -= r.err;
    if (r.depth >= kMaxDepth) {  // cannot refine: keep as it is
      done_value += r.value;
      done_err += r.err;
      continue;
    }
    double xm = 0.5 * (r.x0 + r.x1), ym = 0.5 * (r.y0 + r.y1);
    Region c[4] = {make_region(f, r.x0, xm, r.y0, ym, r.q[0], r.depth + 1),
                   make_region(f, xm, r.x1, r.y0, ym, r.q[1], r.depth + 1),
                   make_region(f, r.x0, xm, ym, r.y1, r.q[2], r.depth + 1),
                   make_region(f, xm, r.x1, ym, r.y1, r.q[3], r.depth + 1)};
    for (const Region& x : c) {
      value += x.value;
      err += x.err;
      heap.push(x);
    }
    err = std::max(err, 0.0);
  }
  error += err + done_err;
  return value + done_value;
}

Histogram make_histogram(const Density& density, int rings, int sectors, std::uint64_t samples, bool two_sided) {
  Histogram h;
  h.rings = rings;
  h.sectors = sectors;
  // Radial marginal of the mass on a fine grid, log-spaced in s from 2e-10 to 2 (lobes up to
  // exponents ~1e9 are resolved): 4-point Gauss-Legendre in s, 64-point periodic trapezoid in phi.
  // Two-sided (the chart of a BSDF with transmission, whose refracted lobe peaks at s = 2): log-spaced
  // from 1e-10 to 1 and mirrored about s = 1, so both poles are resolved alike.
  const int kFine = two_sided ? 400 : 200;
  constexpr int kPhi = 64;
  constexpr std::array<double, 4> gx{-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  constexpr std::array<double, 4> gw{0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  std::vector<double> fine_edges(kFine + 1), cdf(kFine + 1, 0.0);
  fine_edges[0] = 0.0;
  if (!two_sided) {
    for (int k = 1; k <= kFine; ++k) fine_edges[k] = 2.0 * std::pow(10.0, -10.0 * (1.0 - double(k) / kFine));
  } else {
    const int half = kFine / 2;
    for (int k = 1; k <= half; ++k) fine_edges[k] = std::pow(10.0, -10.0 * (1.0 - double(k) / half));
    for (int k = 1; k <= half; ++k) fine_edges[half + k] = 2.0 - fine_edges[half - k];
  }
  for (int k = 1; k <= kFine; ++k) {
    double a = fine_edges[k - 1], b = fine_edges[k], m = 0.0;
    for (int i = 0; i < 4; ++i) {
      double s = 0.5 * (a + b) + 0.5 * (b - a) * gx[i], ring = 0.0;
      for (int j = 0; j < kPhi; ++j) ring += density(s, (j + 0.5) * (2.0 * M_PI / kPhi));
      m += gw[i] * ring * (2.0 * M_PI / kPhi);
    }
    cdf[k] = cdf[k - 1] + m * 0.5 * (b - a);
  }
  h.s_edges.assign(rings + 1, 0.0);
  h.s_edges[rings] = 2.0;
  double total = cdf[kFine];
  for (int j = 1; j < rings; ++j) {
    double s;
    if (!(total > 0.0)) {
      s = 2.0 * j / rings;
    } else {
      double t = total * j / rings;
      int k = int(std::lower_bound(cdf.begin(), cdf.end(), t) - cdf.begin());
      k = std::clamp(k, 1, kFine);
      double m = cdf[k] - cdf[k - 1];
      double f = m > 0.0 ? (t - cdf[k - 1]) / m : 0.5;
      s = fine_edges[k - 1] + f * (fine_edges[k] - fine_edges[k - 1]);
    }
    h.s_edges[j] = std::max(s, std::nextafter(h.s_edges[j - 1], 3.0));
  }
  for (int j = rings - 1; j >= 1; --j) h.s_edges[j] = std::min(h.s_edges[j], std::nextafter(h.s_edges[j + 1], 0.0));
  h.expected.assign(std::size_t(rings) * sectors, 0.0);
  h.observed.assign(h.expected.size(), 0.0);
  // Tolerance per cell: 0.05 standard deviations of its expected count (about M N / cells samples),
  // so quadrature errors add at most ~0.0025 per cell to the chi-square statistic.
  double n = double(samples), e_cell = std::max(n * total / (double(rings) * sectors), 1.0);
  double cell_tol = 0.05 * std::sqrt(e_cell) / n;
  // Each cell is integrated piecewise between the log-spaced fine edges, so that a lobe of width w
  // meets pieces no wider than ~0.12 w near it and the rule cannot miss it (a 3-point rule on a ring
  // 1000 lobe widths wide sees only zeros). Then globally adaptive: the piece with the largest error
  // estimate is split into quadrants until the cell's summed estimate is below its tolerance
  // [Press et al., Numerical Recipes, sec. 4.7; the global strategy of QUADPACK's QAG, Piessens et al. 1983].
  for (int i = 0; i < rings; ++i) {
    std::vector<double> cuts{h.s_edges[i]};
    for (double e : fine_edges)
      if (e > h.s_edges[i] && e < h.s_edges[i + 1]) cuts.push_back(e);
    cuts.push_back(h.s_edges[i + 1]);
    for (int j = 0; j < sectors; ++j) {
      double p0 = 2.0 * M_PI * j / sectors, p1 = 2.0 * M_PI * (j + 1) / sectors, err = 0.0;
      double sum = integrate_cell(density, cuts, p0, p1, cell_tol, err);
      h.quad_error += err;
      h.expected[std::size_t(i) * sectors + j] = std::max(0.0, sum);
    }
  }
  h.pdf_mass = std::accumulate(h.expected.begin(), h.expected.end(), 0.0);
  return h;
}

ChiSquare chi_square(const Histogram& h) {
  struct Bin {
    double e, o;
  };
  std::vector<Bin> bins;
  double n = double(h.samples);
  for (std::size_t i = 0; i < h.expected.size(); ++i) bins.push_back({n * h.expected[i], h.observed[i]});
  bins.push_back({n * std::max(0.0, 1.0 - h.pdf_mass), double(h.rejected)});  // the "no sample" bin
  std::sort(bins.begin(), bins.end(), [](const Bin& a, const Bin& b) { return a.e < b.e; });
  // In order of increasing expected count, bins expecting fewer than 5 samples go into successive
  // pools, each closed once it expects 5 [Mitsuba 3, include/mitsuba/core/math.h, chi2(); Cochran 1954,
  // "Some methods for strengthening the common chi^2 tests"], so the bins follow the sample count
  // (about n / 5 when every cell expects fewer than 5) instead of one pool with no degree of freedom.
  // A pool still open at the first bin expecting 5 takes that bin in; one open at the end joins the
  // last bin (Mitsuba drops it), so every sample counts. Empty cells expecting nothing are skipped.
  ChiSquare c;
  std::vector<Bin> used;
  Bin pool{0.0, 0.0};
  for (const Bin& b : bins) {
    if (b.e == 0.0 && b.o == 0.0) continue;
    const bool open = pool.e > 0.0 || pool.o > 0.0;
    if (b.e >= 5.0 && !open) {
      used.push_back(b);
      continue;
    }
    pool.e += b.e;
    pool.o += b.o;
    ++c.pooled_cells;
    if (pool.e >= 5.0) used.push_back(pool), pool = Bin{0.0, 0.0};
  }
  if (pool.e > 0.0 || pool.o > 0.0) {
    if (used.empty()) used.push_back(pool);
    else used.back().e += pool.e, used.back().o += pool.o;
  }
  for (const Bin& b : used) {
    if (b.e > 0.0) c.statistic += (b.o - b.e) * (b.o - b.e) / b.e;
    else if (b.o > 0.0) c.statistic = INFINITY;
  }
  const int nbins = int(used.size());
  // Pearson's statistic is asymptotically chi-square with bins - 1 dof [Pearson 1900].
  c.dof = std::max(nbins - 1, 0);
  c.p_value = std::isinf(c.statistic) ? 0.0 : (c.dof > 0 ? chi2_sf(c.statistic, c.dof) : (c.statistic > 0 ? 0.0 : 1.0));
  return c;
}

void write_histogram_png(const std::string& path, const Histogram& h) {
  constexpr int kCell = 8, kGap = 8;
  const int pw = h.sectors * kCell, ph = h.rings * kCell, w = 3 * pw + 2 * kGap;
  std::vector<unsigned char> rgb(std::size_t(w) * ph * 3, 255);
  double n = double(h.samples), emax = 0.0;
  for (double e : h.expected) emax = std::max(emax, n * e);
  for (double o : h.observed) emax = std::max(emax, o);
  if (!(emax > 0.0)) emax = 1.0;
  auto put = [&](int panel, int ring, int sector, double r, double g, double b) {
    for (int y = 0; y < kCell; ++y)
      for (int x = 0; x < kCell; ++x) {
        int px = panel * (pw + kGap) + sector * kCell + x, py = ring * kCell + y;
        unsigned char* p = &rgb[(std::size_t(py) * w + px) * 3];
        bool edge = (x == 0 || y == 0);  // faint grid lines
        p[0] = (unsigned char)std::clamp(int(255.0 * r) - (edge ? 16 : 0), 0, 255);
        p[1] = (unsigned char)std::clamp(int(255.0 * g) - (edge ? 16 : 0), 0, 255);
        p[2] = (unsigned char)std::clamp(int(255.0 * b) - (edge ? 16 : 0), 0, 255);
      }
  };
  for (int i = 0; i < h.rings; ++i)
    for (int j = 0; j < h.sectors; ++j) {
      std::size_t k = std::size_t(i) * h.sectors + j;
      double o = h.observed[k] / emax, e = n * h.expected[k] / emax;
      put(0, i, j, o, o, o);
      put(1, i, j, e, e, e);
      // Pearson residual (O - E)/sqrt(E) [Pearson 1900]
      double z = (h.observed[k] - n * h.expected[k]) / std::sqrt(std::max(n * h.expected[k], 1.0));
      double t = std::clamp(std::fabs(z) / 5.0, 0.0, 1.0);  // +-5 sigma saturate
      if (z > 0) put(2, i, j, 1.0, 1.0 - t, 1.0 - t);       // too many samples: red
      else put(2, i, j, 1.0 - t, 1.0 - t, 1.0);             // too few: blue
    }
  write_png_rgb8(path, w, ph, rgb);
}

}  // namespace rendeq::bsdftest
