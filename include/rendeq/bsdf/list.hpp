#pragma once
// THE list of BRDFs. Adding a BRDF: write include/rendeq/bsdf/<name>.hpp (more files if it needs
// them, all named <name>*: include/rendeq/bsdf/<name>*.hpp, src/bsdf/<name>*.cpp) and add its type
// to BsdfTypes (docs/brdf-tests.md, "How to add a BRDF"). No other file names a BRDF's type
// (tests/test_bsdf_contract.cpp): the loader, the integrators, the local models and the tester ask the
// BRDF through its contract. A BRDF is a small value type that owns it:
//   kName, kParams (names, kinds, defaults, docs), from_params (checks), params, test_grid,
//   flags (lobes and reflection/transmission), eval / pdf / sample / eval_pdf with a BsdfContext,
//   local (the classic local model's coefficients), reference_albedo and other tester hooks
//   (bsdf/testing.hpp), and optionally (bsdf/common.hpp, below):
//   kOneLobe (sample ignores u_lobe), kTransmits (flags may hold kTransmission), from_mtl (it can be
//   chosen by an MTL file's `rendeq_brdf`) and mtl_claim (which MTL materials get it without one),
//   renormalize (it accepts "renormalize": true), check_keys (parameters that exclude each other),
//   anisotropic (its lobe depends on the tangent), local_cook_torrance (its own local model is
//   Cook-Torrance), local_model_loss (what the local models leave out), and for one BRDF each:
//   from_cook_torrance (it evaluates the local models' Cook-Torrance lobe), kBlinn with normalization
//   (its lobe factor is the local models' normalized Phong or Blinn-Phong specular). A kd/ks mixture
//   over one glossy lobe derives from KdKsMixture (bsdf/kd_ks.hpp) and writes only its lobe.
// The scene loader (JSON and MTL), the CLI (brdf-test), the local models and the test suite all
// iterate this list; tests/test_bsdf_registry.cpp fails if one of them misses a BRDF.
#include <optional>
#include <set>
#include <span>
#include <tuple>
#include <variant>
#include "rendeq/bsdf/blinn_phong.hpp"
#include "rendeq/bsdf/dielectric.hpp"
#include "rendeq/bsdf/ggx.hpp"
#include "rendeq/bsdf/lambert.hpp"
#include "rendeq/bsdf/mirror.hpp"
#include "rendeq/bsdf/phong.hpp"

namespace rendeq {

using BsdfTypes = std::tuple<Lambert, Phong, BlinnPhong, Mirror, Ggx, Dielectric>;

namespace detail {
template <class T> struct ToVariant;
template <class... Ts> struct ToVariant<std::tuple<Ts...>> { using type = std::variant<Ts...>; };
}  // namespace detail
using Bsdf = detail::ToVariant<BsdfTypes>::type;

// The optional parts of the contract.
template <class T> concept HasMtlMapping = requires(const MtlValues& m) { { T::from_mtl(m) } -> std::same_as<Params>; };
template <class T> concept HasRenormalize = requires(Params& p) { T::renormalize(p); };
// Which parameters may be given together: check_keys(the keys given, as values or textures) throws a
// ParamError for a bad combination (the loader calls it for a textured material, from_params otherwise).
template <class T> concept HasKeyCheck = requires(const std::set<std::string>& k) { T::check_keys(k); };

template <class T> concept HasMtlClaim = requires(const MtlValues& m) { { T::mtl_claim(m) } -> std::same_as<MtlClaim>; };
template <class T> concept HasLocalCookTorrance = requires(const T& b) {
  { b.local_cook_torrance() } -> std::same_as<CookTorranceCoefficients>;
};
template <class T> concept IsCookTorranceLobe = requires(const CookTorranceCoefficients& c) {
  { T::from_cook_torrance(c) } -> std::same_as<T>;
};
template <class T> concept HasLocalLobe = requires(double e) {
  { T::kBlinn } -> std::convertible_to<bool>;
  { T::normalization(e) } -> std::same_as<double>;
};

namespace detail {
template <class T> struct CookTorranceIn;
template <class... Ts> struct CookTorranceIn<std::tuple<Ts...>> {
  static_assert((int(IsCookTorranceLobe<Ts>) + ...) == 1,
                "exactly one BRDF evaluates the local models' Cook-Torrance lobe (from_cook_torrance)");
  static constexpr std::size_t index() {
    const bool is[] = {IsCookTorranceLobe<Ts>...};
    std::size_t i = 0;
    while (!is[i]) ++i;
    return i;
  }
  using type = std::tuple_element_t<index(), std::tuple<Ts...>>;
};
}  // namespace detail
// The BRDF that evaluates the local models' Cook-Torrance lobe (integrators/local.hpp).
using CookTorranceBsdf = detail::CookTorranceIn<BsdfTypes>::type;

// Calls f.template operator()<T>() for every BRDF type T in the list, in order.
template <class F> void for_each_bsdf_type(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f.template operator()<std::tuple_element_t<I, BsdfTypes>>(), ...);
  }(std::make_index_sequence<std::tuple_size_v<BsdfTypes>>{});
}

// The local models' normalized specular factor of the Phong (blinn false) or Blinn-Phong lobe of
// exponent sigma: the factor of the BRDF whose local lobe it is (HasLocalLobe).
inline double local_lobe_normalization(bool blinn, double sigma) {
  double out = 0.0;
  for_each_bsdf_type([&]<class T>() {
    if constexpr (HasLocalLobe<T>)
      if (bool(T::kBlinn) == blinn) out = T::normalization(sigma);
  });
  return out;
}

// The default material of a scene: the first BRDF of the list with its defaults.
inline Bsdf default_bsdf() { return Bsdf(); }

std::vector<std::string> bsdf_names();
// The parameter table of the BRDF `name`, or nullopt if there is no such BRDF.
std::optional<std::span<const ParamSpec>> bsdf_params(std::string_view name);
// Builds a BRDF by name from validated parameters; throws ParamError naming the closest valid name.
Bsdf make_bsdf(std::string_view name, const Params& params);
std::string_view bsdf_name(const Bsdf& b);
// Whether the BRDF `name` accepts "renormalize": true, and applying it (false if it does not).
bool bsdf_renormalizes(std::string_view name);
bool renormalize_bsdf_params(std::string_view name, Params& params);
// The BRDFs an MTL file can choose (`rendeq_brdf NAME`), and the parameters of one from MTL values
// (nullopt if `name` has no MTL mapping).
std::vector<std::string> mtl_bsdf_names();
std::optional<Params> bsdf_params_from_mtl(std::string_view name, const MtlValues& m);
// The BRDF an MTL material without `rendeq_brdf` gets (the strongest mtl_claim; MtlClaim).
std::string mtl_bsdf_name(const MtlValues& m);
// Whether the BRDF `name` reads the MTL roughness Pr (its from_mtl depends on it), and their names.
bool mtl_reads_roughness(std::string_view name);
std::vector<std::string> mtl_rough_bsdf_names();
// Whether the BRDF type `name` can transmit (transmits<T>, bsdf/common.hpp).
bool bsdf_transmits(std::string_view name);
// The optional hooks of one BRDF value, with their defaults (bsdf/common.hpp).
bool bsdf_anisotropic(const Bsdf& b);
std::string bsdf_local_model_loss(const Bsdf& b);

}  // namespace rendeq
