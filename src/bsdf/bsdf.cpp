#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include "rendeq/bsdf/list.hpp"
#include "rendeq/input/input.hpp"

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

void validate_params(std::string_view bsdf, const ParamSpec* specs, std::size_t n, const Params& p) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < n; ++i) names.emplace_back(specs[i].name);
  for (auto& [key, v] : p.values()) {
    auto it = std::find(names.begin(), names.end(), key);
    if (it == names.end()) {
      std::string hint = suggest_name(key, names);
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
    std::string hint = suggest_name(name, bsdf_names()), list;
    for (const auto& n : bsdf_names()) list += (list.empty() ? "" : ", ") + n;
    throw ParamError("unknown material type '" + std::string(name) + "'" +
                     (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; the types: " + list);
  }
  return *out;
}

std::optional<std::span<const ParamSpec>> bsdf_params(std::string_view name) {
  std::optional<std::span<const ParamSpec>> out;
  for_each_bsdf_type([&]<class T>() {
    if (name == T::kName) out = std::span<const ParamSpec>(T::kParams);
  });
  return out;
}

bool bsdf_renormalizes(std::string_view name) {
  bool yes = false;
  for_each_bsdf_type([&]<class T>() { yes |= HasRenormalize<T> && name == T::kName; });
  return yes;
}

bool renormalize_bsdf_params(std::string_view name, Params& params) {
  bool done = false;
  for_each_bsdf_type([&]<class T>() {
    if constexpr (HasRenormalize<T>)
      if (name == T::kName) T::renormalize(params), done = true;
  });
  return done;
}

std::vector<std::string> mtl_bsdf_names() {
  std::vector<std::string> names;
  for_each_bsdf_type([&]<class T>() {
    if constexpr (HasMtlMapping<T>) names.emplace_back(T::kName);
  });
  return names;
}

std::optional<Params> bsdf_params_from_mtl(std::string_view name, const MtlValues& m) {
  std::optional<Params> out;
  for_each_bsdf_type([&]<class T>() {
    if constexpr (HasMtlMapping<T>)
      if (name == T::kName) out = T::from_mtl(m);
  });
  return out;
}

std::string_view bsdf_name(const Bsdf& b) {
  return std::visit([](const auto& x) { return std::decay_t<decltype(x)>::kName; }, b);
}

}  // namespace rendeq

namespace rendeq {

std::string mtl_bsdf_name(const MtlValues& m) {
  std::string name;
  MtlClaim best = MtlClaim::kNone;
  for_each_bsdf_type([&]<class T>() {
    if constexpr (HasMtlClaim<T>)
      if (const MtlClaim c = T::mtl_claim(m); c > best) best = c, name = T::kName;
  });
  if (name.empty()) throw std::logic_error("no BRDF claims an MTL material");  // not reached: one claims any
  return name;
}

bool mtl_reads_roughness(std::string_view name) {
  MtlValues smooth, rough;
  rough.Pr = 0.5f;
  const std::optional<Params> a = bsdf_params_from_mtl(name, smooth), b = bsdf_params_from_mtl(name, rough);
  return a && b && a->to_string() != b->to_string();
}

std::vector<std::string> mtl_rough_bsdf_names() {
  std::vector<std::string> out;
  for (const std::string& n : mtl_bsdf_names())
    if (mtl_reads_roughness(n)) out.push_back(n);
  return out;
}

bool bsdf_transmits(std::string_view name) {
  bool yes = false;
  for_each_bsdf_type([&]<class T>() { yes |= transmits<T>() && name == T::kName; });
  return yes;
}

bool bsdf_anisotropic(const Bsdf& b) {
  return std::visit([](const auto& x) { return anisotropic_lobe(x); }, b);
}

std::string bsdf_local_model_loss(const Bsdf& b) {
  return std::visit([](const auto& x) { return local_model_loss(x); }, b);
}

}  // namespace rendeq
