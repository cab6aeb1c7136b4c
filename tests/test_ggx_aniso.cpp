// Anisotropic GGX (roughness_u / roughness_v, bsdf/ggx.hpp; docs/scene-format.md, "materials"): D and
// Lambda against each other by quadrature, the tester's broken variants it must catch (the sampler's
// alphas swapped, the isotropic Lambda under an anisotropic D), the JSON forms and their errors,
// textures of the new parameters, and the anisotropic lobe in the path tracer and the local model.
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include "rendeq/bsdf/testing.hpp"
#include "bsdf_test_support.hpp"
#include "rendeq/integrators/local.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::bsdftest;

namespace {

Params aniso(double u, double v) { return make_params({{"roughness_u", {u}}, {"roughness_v", {v}}, {"reflectance", {1.0}}}); }

// GGX with F = 1 written out from the microfacet pieces, each chosen on its own: D from `d`, Lambda
// (in G2 and the pdf's G1) from `l`, the visible normals from `s`. Kind 0 is the right BRDF (the
// control), 1 swaps the sampler's alpha_x and alpha_y, 2 uses the isotropic Lambda of alpha_x under
// the anisotropic D.
template <int kKind> struct GgxVariant : Ggx {
  static constexpr std::string_view kName = "ggx_variant";
  GgxMicrofacets d, l, s;
  static GgxVariant from_params(const Params& p) {
    GgxVariant g;
    static_cast<Ggx&>(g) = Ggx::from_params(p);
    g.d = g.l = g.s = g.microfacets();
    if (kKind == 1) std::swap(g.s.ax, g.s.ay);
    if (kKind == 2) g.l.ay = g.l.ax;
    return g;
  }
  BsdfEval eval_pdf(const Vec3& wo, const Vec3& wi) const {
    if (!(wo.z > 0.f) || !(wi.z > 0.f)) return {};
    const DVec3 o(wo), i(wi), h = glm::normalize(o + i);
    const double D = d.distribution(h), lo = l.lambda(o), li = l.lambda(i);
    return {Color(float(D / ((1.0 + lo + li) * 4.0 * o.z * i.z))), float(D / ((1.0 + lo) * 4.0 * o.z))};
  }
  Color eval(const Vec3& wo, const Vec3& wi) const { return eval_pdf(wo, wi).f; }
  float pdf(const Vec3& wo, const Vec3& wi) const { return eval_pdf(wo, wi).pdf; }
  BsdfSample sample(const Vec3& wo, float, Vec2 u) const {
    if (!(wo.z > 0.f)) return {};
    const DVec3 o(wo), h = s.sample_visible_normal(o, u);
    BsdfSample r;
    r.wi = Vec3(2.0 * glm::dot(o, h) * h - o);
    const BsdfEval e = eval_pdf(wo, r.wi);
    if (!(e.pdf > 0.f)) return {};
    r.pdf = e.pdf;
    r.weight = e.f * (r.wi.z / e.pdf);
    r.lobe = kGlossy;
    return r;
  }
  std::optional<Color> reference_albedo(const Vec3&) const { return std::nullopt; }
};

TestOptions options() {
  TestOptions o;  // the suite's family size and level, as for the built-in BRDFs
  o.thetas_deg = {0.0, 60.0, 89.9};
  return o;
}

std::string load_error(const std::string& material) {
  const std::string text = R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]},
    "materials": {"m": )" + material + R"(}, "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]})";
  try {
    load_scene_from_string(text, "aniso.json");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

// A sphere lit by a point light at the camera, seen from +x with +y up: at the highlight (1, 0, 0) the
// sphere's tangent dp/dphi (-n.y, n.x, 0) is world y (image y), the bitangent n x t world z (image x).
std::string sphere_scene(const std::string& material, int res = 32) {
  return R"({"camera": {"position": [4, 0, 0], "look_at": [0, 0, 0], "fov": 35, "resolution": [)" + std::to_string(res) + ", " +
         std::to_string(res) + R"(]},
    "materials": {"m": )" + material + R"(},
    "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}],
    "lights": [{"type": "point", "position": [4, 0, 0], "intensity": 20}]})";
}

}  // namespace

TEST_CASE("anisotropic GGX: D is normalised (its projected area is 1)", "[bsdf][ggx][aniso]") {
  // int D(h) h.z dh = 1 [Walter et al. 2007, eq. 4], by adaptive quadrature over the hemisphere of h
  // in (cos theta_h, phi_h) on pieces of cos theta_h doubling in width from 1 - 1e-6 (the lobe's scale
  // is alpha^2 in 1 - cos theta_h). Lambda's consistency with D is the tester's mass check (the pdf
  // G1(wo) D / (4 cos theta_o) integrates to 1 only with the right Lambda): see the next test.
  for (auto [ax, ay] : {std::pair{0.05, 0.5}, std::pair{1.0, 0.1}, std::pair{0.001, 1.0}, std::pair{0.3, 0.3}}) {
    const GgxMicrofacets m{ax, ay};
    double norm = 0.0, err = 0.0;
    for (double w = 1e-6, lo = 1.0 - w, hi = 1.0; hi > 0.0; hi = lo, w *= 2.0, lo = std::max(0.0, 1.0 - w)) {
      Density dn = [&](double mu, double ph) {
        const double s = std::sqrt(std::max(0.0, 1.0 - mu * mu));
        return m.distribution(DVec3(s * std::cos(ph), s * std::sin(ph), mu)) * mu;
      };
      norm += integrate_rect(dn, lo, hi, 0.0, 2.0 * M_PI, 1e-9, 14, &err);
    }
    INFO("alpha " << ax << " x " << ay << ": int D cos " << norm << " +- " << err);
    CHECK(std::fabs(norm - 1.0) <= 1e-6 + err);
  }
}

TEST_CASE("anisotropic GGX: the sampler's alphas swapped and the isotropic Lambda are caught by the tester", "[bsdf][ggx][aniso][power]") {
  const std::vector<Params> grid{aniso(0.05, 0.5), aniso(1.0, 0.1)};
  // The control: the same code with the right pieces passes every check.
  auto ok = run_bsdf_tests<GgxVariant<0>>(grid, options());
  INFO(rows(ok));
  for (const auto& r : ok) CHECK(r.pass());
  // Swapped in the sampler only: eval, pdf and weight agree with each other, the distribution of the
  // samples does not (chi-square), at every angle (at normal incidence too: the lobe is turned by 90 degrees).
  auto swapped = run_bsdf_tests<GgxVariant<1>>(grid, options());
  INFO(rows(swapped));
  for (const auto& r : swapped) {
    CHECK(flagged(r, "chi2"));
    CHECK(!flagged(r, "consistency"));
  }
  // The isotropic Lambda of alpha_x under the anisotropic D: the pdf G1(wo) D / (4 cos) no longer
  // integrates to the sampled mass (at wo's azimuth of 40 degrees alpha(wo) is neither alpha), except at
  // normal incidence where Lambda(wo) = 0 whatever alpha (not caught there, as it must not be).
  auto iso = run_bsdf_tests<GgxVariant<2>>(grid, options());
  INFO(rows(iso));
  for (const auto& r : iso)
    if (r.theta_deg > 0.0) CHECK(flagged(r, "mass"));
}

TEST_CASE("anisotropic GGX in JSON: both forms, the same BRDF when equal, errors naming the material", "[bsdf][ggx][aniso]") {
  const Ggx iso = Ggx::from_params(make_params({{"roughness", {0.2}}})),
            same = Ggx::from_params(make_params({{"roughness_u", {0.2}}, {"roughness_v", {0.2}}})),
            an = Ggx::from_params(make_params({{"roughness_u", {0.05}}, {"roughness_v", {0.5}}}));
  CHECK(iso.alpha_x == 0.2f);
  CHECK(iso.alpha_y == 0.2f);
  CHECK(same.alpha_x == iso.alpha_x);
  CHECK(same.alpha_y == iso.alpha_y);
  CHECK(same.params().to_string() == iso.params().to_string());  // roughness_u = roughness_v is the isotropic BRDF
  CHECK(an.alpha_x == 0.05f);
  CHECK(an.alpha_y == 0.5f);
  CHECK(an.params().to_string() == "reflectance=0.9,0.9,0.9 roughness_u=0.05 roughness_v=0.5");
  // Bit for bit the same image from both forms.
  RenderSettings st;
  st.spp = 4;
  const Image a = test::render_json(sphere_scene(R"({"type": "ggx", "roughness": 0.2})"), st).image;
  const Image b = test::render_json(sphere_scene(R"({"type": "ggx", "roughness_u": 0.2, "roughness_v": 0.2})"), st).image;
  CHECK(a.px == b.px);
  // The errors name the file, the material and the problem.
  CHECK(load_error(R"({"type": "ggx", "roughness": 0.2, "roughness_u": 0.1, "roughness_v": 0.1})") ==
        "aniso.json: /materials/m: ggx: give either 'roughness' (isotropic) or 'roughness_u' and 'roughness_v' (anisotropic), not both");
  CHECK(load_error(R"({"type": "ggx", "roughness_v": 0.1})") ==
        "aniso.json: /materials/m: ggx: 'roughness_v' needs 'roughness_u' (anisotropic GGX takes both)");
  CHECK(load_error(R"({"type": "ggx", "roughness_u": 0, "roughness_v": 0.1})").find("ggx: roughness_u must be > 0") != std::string::npos);
  CHECK(load_error(R"({"type": "ggx", "roughness_u": 0.1, "roughness_v": 1.5})").find("ggx: roughness_v > 1 is outside") != std::string::npos);
  CHECK(load_error(R"({"type": "ggx", "roughness_u": -0.1, "roughness_v": 0.1})").find("roughness_u") != std::string::npos);
  // A texture counts as given: the same rules.
  CHECK(load_error(R"({"type": "ggx", "roughness_u": {"checker": {"a": 0.1, "b": 0.3}}})") ==
        "aniso.json: /materials/m: ggx: 'roughness_u' needs 'roughness_v' (anisotropic GGX takes both)");
  CHECK(load_error(R"({"type": "ggx", "roughness": 0.3, "roughness_v": {"checker": {"a": 0.1, "b": 0.3}}, "roughness_u": 0.2})").find("not both") !=
        std::string::npos);
}

TEST_CASE("anisotropic GGX: roughness_u and roughness_v take textures", "[bsdf][ggx][aniso][texture]") {
  auto s = load_scene_from_string(
      sphere_scene(R"({"type": "ggx", "roughness_u": {"checker": {"a": 0.05, "b": 0.4}, "scale": [8, 8]}, "roughness_v": 0.2})"),
      "tex.json");
  const Material* m = nullptr;
  for (const Material& x : s->materials)
    if (x.name == "m") m = &x;
  REQUIRE(m);
  REQUIRE(m->textures);
  // st (0.01, 0.01) is an even checker square (a), (0.01 + 1/8, 0.01) an odd one (b).
  const Ggx ga = std::get<Ggx>(m->textures->at(Vec2(0.01f, 0.01f))), gb = std::get<Ggx>(m->textures->at(Vec2(0.135f, 0.01f)));
  CHECK(ga.alpha_x == Approx(0.05f));  // a scalar takes the mean of the texture's channels
  CHECK(gb.alpha_x == Approx(0.4f));
  CHECK(ga.alpha_y == 0.2f);
  CHECK(gb.alpha_y == 0.2f);
}

TEST_CASE("anisotropic GGX: the highlight is stretched along the bitangent, the local model shows it too", "[bsdf][ggx][aniso][local]") {
  // Light and camera on the x axis: the highlight at the image's centre, where the tangent is along
  // image y and the bitangent along image x; alpha_y > alpha_x stretches it along image x.
  RenderSettings st;
  st.integrator = IntegratorKind::kDirect;
  st.spp = 16;
  st.seed = 3;
  const std::string mat = R"({"type": "ggx", "roughness_u": 0.05, "roughness_v": 0.4, "reflectance": 1})";
  const Image pt = test::render_json(sphere_scene(mat, 64), st).image;
  // Spread of the highlight's luminance along image x and y through the centre.
  auto spread = [](const Image& im, bool along_x) {
    double sum = 0.0, m2 = 0.0;
    for (int i = 8; i < 56; ++i) {
      const Color c = along_x ? im.at(i, 32) : im.at(32, i);
      const double l = luminance(c), d = i - 31.5;
      sum += l, m2 += l * d * d;
    }
    return std::sqrt(m2 / sum);
  };
  INFO("path tracer: spread along x " << spread(pt, true) << ", along y " << spread(pt, false));
  CHECK(spread(pt, true) > 2.0 * spread(pt, false));
  // The local Cook-Torrance model: the same D and G in the same tangent frame, so it equals the
  // unshadowed direct path tracer (up to the float rounding of the directions, as for isotropic GGX
  // in tests/test_local_cook_torrance.cpp).
  auto s = load_scene_from_string(sphere_scene(mat, 64), "local.json");
  st.effects.shadows = false;
  const Image direct = render(*s, st).image;
  LocalSettings ls;
  ls.lighting = LocalLighting::kMaterial;
  RenderSettings sl = st;
  sl.integrator = IntegratorKind::kLocal;
  const Image local = render_local(*s, sl, ls).image;
  double peak = 0.0, worst = 0.0;
  for (const Color& c : direct.px) peak = std::max(peak, double(max_component(c)));
  for (std::size_t i = 0; i < direct.px.size(); ++i)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::fabs(double(local.px[i][c]) - direct.px[i][c]) / std::max(1e-4 * peak, double(direct.px[i][c])));
  INFO("local vs direct: largest relative difference " << worst << "; local spread along x " << spread(local, true)
                                                        << ", along y " << spread(local, false));
  CHECK(worst <= 1e-5);
  CHECK(spread(local, true) > 2.0 * spread(local, false));
}
