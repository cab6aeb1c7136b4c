#pragma once
// THE list of BRDFs. Adding a BRDF: write include/rendeq/bsdf/<name>.hpp and add its type to
// BsdfTypes (docs/brdf-tests.md, "How to add a BRDF"). A BRDF is a small value type that owns its whole
// contract:
//   kName, kParams (names, kinds, defaults, docs), from_params (checks), params, test_grid,
//   flags (lobes and reflection/transmission), eval / pdf / sample / eval_pdf with a BsdfContext,
//   local (the classic local model's coefficients), reference_albedo and other tester hooks
//   (bsdf/testing.hpp), and optionally from_mtl (it can be chosen by an MTL file's `rendeq_brdf`),
//   renormalize (it accepts "renormalize": true) and check_keys (parameters that exclude each other). A kd/ks mixture over one glossy lobe derives
//   from KdKsMixture (bsdf/kd_ks.hpp) and writes only its lobe.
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

// Calls f.template operator()<T>() for every BRDF type T in the list, in order.
template <class F> void for_each_bsdf_type(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f.template operator()<std::tuple_element_t<I, BsdfTypes>>(), ...);
  }(std::make_index_sequence<std::tuple_size_v<BsdfTypes>>{});
}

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

}  // namespace rendeq
