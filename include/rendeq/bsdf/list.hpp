#pragma once
// THE list of BRDFs. Adding a BRDF: write include/rendeq/bsdf/<name>.hpp (a value type with kName,
// kParams, from_params, test_grid, params, flags, eval, pdf, sample, local, and eval_lobes if it can
// have more than one lobe) and add it to BsdfTypes.
// The scene loader, the CLI (brdf-test) and the test suite all iterate this list.
#include <tuple>
#include <variant>
#include "rendeq/bsdf/blinn_phong.hpp"
#include "rendeq/bsdf/lambert.hpp"
#include "rendeq/bsdf/mirror.hpp"
#include "rendeq/bsdf/phong.hpp"

namespace rendeq {

using BsdfTypes = std::tuple<Lambert, Phong, BlinnPhong, Mirror>;

namespace detail {
template <class T> struct ToVariant;
template <class... Ts> struct ToVariant<std::tuple<Ts...>> { using type = std::variant<Ts...>; };
}  // namespace detail
using Bsdf = detail::ToVariant<BsdfTypes>::type;

// Calls f.template operator()<T>() for every BRDF type T in the list, in order.
template <class F> void for_each_bsdf_type(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f.template operator()<std::tuple_element_t<I, BsdfTypes>>(), ...);
  }(std::make_index_sequence<std::tuple_size_v<BsdfTypes>>{});
}

std::vector<std::string> bsdf_names();
// Builds a BRDF by name from validated parameters; throws ParamError naming the closest valid name.
Bsdf make_bsdf(std::string_view name, const Params& params);
std::string_view bsdf_name(const Bsdf& b);

}  // namespace rendeq
