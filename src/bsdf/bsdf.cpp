#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include "rendeq/bsdf/list.hpp"

namespace rendeq {

Color Params::color(const std::string& key, float def) const {
  auto it = values_.find(key);
  if (it == values_.end()) return Color(def);
  const auto& v = it->second;
  if (v.size() == 1) return Color(float(v[0]));
  return Color(float(v[0]), float(v[1]), float(v[2]));
}

float Params::scalar(const std::string& key, float def) const {
  auto it = values_.find(key);
  return it == values_.end() ? def : float(it->second[0]);
}

std::string Params::to_string() const {
  std::ostringstream os;
  bool first = true;
  for (auto& [k, v] : values_) {
    os << (first ? "" : " ") << k << "=";
    first = false;
    for (std::size_t i = 0; i < v.size(); ++i) os << (i ? "," : "") << v[i];
  }
  return os.str();
}

std::string closest_name(std::string_view name, const std::vector<std::string>& candidates) {
  // Bounded (issue 12): the candidates are BSDF and parameter names; a long name gets no suggestion.
  if (name.size() > 64) return "";
  auto lev = [](std::string_view a, std::string_view b) {
    std::vector<std::size_t> d(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t prev = d[0];
      d[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        std::size_t cur = d[j];
        d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
        prev = cur;
      }
    }
    return d[b.size()];
  };
  std::string best;
  std::size_t best_d = std::max<std::size_t>(3, name.size() / 2) + 1;
  for (auto& c : candidates) {
    std::size_t d = lev(name, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

void validate_params(std::string_view bsdf, const ParamSpec* specs, std::size_t n, const Params& p) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < n; ++i) names.emplace_back(specs[i].name);
  for (auto& [key, v] : p.values()) {
    auto it = std::find(names.begin(), names.end(), key);
    if (it == names.end()) {
      std::string hint = closest_name(key, names);
      std::string known;
      for (std::size_t i = 0; i < n; ++i) known += std::string(i ? ", " : "") + specs[i].name + " (" + specs[i].doc + ")";
      throw ParamError(std::string(bsdf) + ": unknown parameter '" + key + "'" +
                       (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; its parameters: " + known);
    }
    const ParamSpec& s = specs[it - names.begin()];
    std::size_t want = s.kind == ParamKind::kColor ? 3 : 1;
    if (v.size() != 1 && v.size() != want)
      throw ParamError(std::string(bsdf) + ": parameter '" + key + "' (" + s.doc + ") takes " +
                       (want == 3 ? "an RGB triple or one number" : "one number"));
    for (double x : v) {
      if (!std::isfinite(x)) throw ParamError(std::string(bsdf) + ": parameter '" + key + "' is not finite");
      if (x < 0.0) throw ParamError(std::string(bsdf) + ": parameter '" + key + "' is negative");
      if (x > 3.0e38) throw ParamError(std::string(bsdf) + ": parameter '" + key + "' is out of range");
    }
  }
}

namespace {
// kd + ks <= 1 per channel keeps Phong and Blinn-Phong energy conserving (see their headers).
void check_kd_ks(std::string_view name, const Color& kd, const Color& ks) {
  Color s = kd + ks;
  if (max_component(s) > 1.f + 1e-6f)
    throw ParamError(std::string(name) + ": kd + ks > 1 in some channel creates energy (use kd+ks <= 1)");
}
float lobe_probability(const Color& kd, const Color& ks) {
  float d = luminance(kd), s = luminance(ks);
  return d + s > 0.f ? s / (d + s) : 0.f;
}
Params make_params(std::initializer_list<std::pair<const char*, std::vector<double>>> kv) {
  Params p;
  for (auto& [k, v] : kv) p.set(k, v);
  return p;
}
std::vector<double> rgb(const Color& c) { return {c.x, c.y, c.z}; }
}  // namespace

Phong Phong::from_params(const Params& p) {
  Phong b;
  b.kd = p.color("kd", 0.5f);
  b.ks = p.color("ks", 0.5f);
  b.n = p.scalar("shininess", 10.f);
  check_kd_ks(kName, b.kd, b.ks);
  b.p_spec = lobe_probability(b.kd, b.ks);
  return b;
}
BlinnPhong BlinnPhong::from_params(const Params& p) {
  BlinnPhong b;
  b.kd = p.color("kd", 0.5f);
  b.ks = p.color("ks", 0.5f);
  b.n = p.scalar("shininess", 10.f);
  check_kd_ks(kName, b.kd, b.ks);
  b.p_spec = lobe_probability(b.kd, b.ks);
  b.norm = float(giesen_norm(b.n));
  return b;
}

Params Lambert::params() const { return make_params({{"albedo", rgb(albedo)}}); }
Params Mirror::params() const { return make_params({{"reflectance", rgb(reflectance)}}); }
Params Phong::params() const { return make_params({{"kd", rgb(kd)}, {"ks", rgb(ks)}, {"shininess", {n}}}); }
Params BlinnPhong::params() const {
  return make_params({{"kd", rgb(kd)}, {"ks", rgb(ks)}, {"shininess", {n}}});
}

// The parameter grids the statistical tests sweep (docs/brdf-tests.md; the tester adds theta_o from
// 0 to 89.9 degrees). Shininess from 1 to 1e4, and 1e6 for the stability cases; kd/ks splits with
// kd + ks = 1 (pure specular, even, mostly diffuse) and a coloured split with kd + ks < 1.
std::vector<Params> Lambert::test_grid() {
  return {make_params({{"albedo", {0.5}}}), make_params({{"albedo", {1.0}}}),
          make_params({{"albedo", {0.9, 0.5, 0.1}}})};
}
std::vector<Params> Mirror::test_grid() {
  return {make_params({{"reflectance", {1.0}}}), make_params({{"reflectance", {0.9, 0.5, 0.1}}})};
}
namespace {
std::vector<Params> glossy_grid() {
  std::vector<Params> g;
  for (double n : {1.0, 10.0, 100.0, 1000.0, 10000.0}) {
    for (auto [kd, ks] : {std::pair{0.0, 1.0}, std::pair{0.5, 0.5}, std::pair{0.8, 0.2}})
      g.push_back(make_params({{"kd", {kd}}, {"ks", {ks}}, {"shininess", {n}}}));
    g.push_back(make_params({{"kd", {0.6, 0.3, 0.1}}, {"ks", {0.3, 0.5, 0.2}}, {"shininess", {n}}}));
  }
  for (auto [kd, ks] : {std::pair{0.0, 1.0}, std::pair{0.5, 0.5}})  // stability at extreme exponents
    g.push_back(make_params({{"kd", {kd}}, {"ks", {ks}}, {"shininess", {1e6}}}));
  return g;
}
}  // namespace
std::vector<Params> Phong::test_grid() { return glossy_grid(); }
std::vector<Params> BlinnPhong::test_grid() { return glossy_grid(); }

std::vector<std::string> bsdf_names() {
  std::vector<std::string> names;
  for_each_bsdf_type([&]<class T>() { names.emplace_back(T::kName); });
  return names;
}

Bsdf make_bsdf(std::string_view name, const Params& params) {
  std::optional<Bsdf> out;
  for_each_bsdf_type([&]<class T>() {
    if (!out && name == T::kName) {
      validate_params(T::kName, T::kParams.data(), T::kParams.size(), params);
      out = T::from_params(params);
    }
  });
  if (!out) {
    std::string hint = closest_name(name, bsdf_names()), list;
    for (const auto& n : bsdf_names()) list += (list.empty() ? "" : ", ") + n;
    throw ParamError("unknown material type '" + std::string(name) + "'" +
                     (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; the types: " + list);
  }
  return *out;
}

std::string_view bsdf_name(const Bsdf& b) {
  return std::visit([](const auto& x) { return std::decay_t<decltype(x)>::kName; }, b);
}

}  // namespace rendeq
