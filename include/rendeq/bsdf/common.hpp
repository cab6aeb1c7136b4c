#pragma once
// Shared vocabulary of the BRDFs: sample records, lobe flags and named parameters.
//
// Conventions (pbrt-v4's, sec. 9.1): directions are in the local shading frame (z = normal), both
// pointing away from the surface; eval(wo, wi) is f_r without the cosine; a sample's weight is
// f_r * cos(theta_i) / pdf; pdf is per unit solid angle. A sample with pdf == 0 is "no sample".
#include <array>
#include <concepts>
#include <initializer_list>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>
#include "rendeq/math/vec.hpp"

namespace rendeq {

enum BsdfFlags : unsigned {
  kNone = 0,
  kDiffuse = 1u << 0,   // a cosine-like lobe spread over the hemisphere
  kGlossy = 1u << 1,    // a finite but directional lobe (Phong, Blinn-Phong)
  kSpecular = 1u << 2,  // a Dirac delta (mirror): eval/pdf are zero, only sample() reaches it
  kReflection = 1u << 3,    // scatters into the hemisphere of wo (every BRDF of the list)
  kTransmission = 1u << 4,  // scatters through the surface (none yet: a BTDF sets it)
  kAllLobes = kDiffuse | kGlossy | kSpecular,
  kAllFlags = kAllLobes | kReflection | kTransmission,
};
inline BsdfFlags operator|(BsdfFlags a, BsdfFlags b) { return BsdfFlags(unsigned(a) | unsigned(b)); }

// Which quantity a path carries: radiance (camera paths) or importance (light paths). Reflection is
// the same for both; a BTDF scales by eta^2 only for radiance [Veach 1997, sec. 5.2].
enum class TransportMode { kRadiance, kImportance };

// The query context of eval / pdf / sample / eval_pdf [after pbrt-v4's BSDF interface, sec. 9.1.2]:
// `lobes` masks the lobes (and the reflection/transmission sides) the query considers. eval gives
// the masked terms of f; sample draws from, and pdf is the density of, the mixture restricted to
// the masked lobes (renormalized), so sample and pdf stay consistent for every mask. The default
// context is the whole BSDF.
struct BsdfContext {
  unsigned lobes = kAllFlags;
  TransportMode mode = TransportMode::kRadiance;
  // Whether a lobe of the given kind (a lobe bit) on the reflection side is in the mask.
  bool reflects(unsigned lobe) const { return (lobes & kReflection) && (lobes & lobe); }
};

// f and pdf of one direction pair, from one query (eval_pdf): shared work such as a half vector
// is done once.
struct BsdfEval {
  Color f{0.f};
  float pdf = 0.f;
};

// Whether B::sample reads its lobe number u_lobe. A BSDF of one lobe says so with
// `static constexpr bool kOneLobe = true;` and the integrators draw no lobe number for it (the other
// numbers have fixed slots, so the image is the same).
template <class B> constexpr bool reads_lobe_number() {
  if constexpr (requires { B::kOneLobe; }) return !B::kOneLobe;
  else return true;
}

struct BsdfSample {
  Vec3 wi{0.f};
  Color weight{0.f};  // f * cos / pdf (for a delta lobe: the reflectance)
  float pdf = 0.f;    // solid-angle pdf of the whole mixture; for a delta lobe 1 (not comparable)
  BsdfFlags lobe = kNone;
  bool is_delta() const { return lobe & kSpecular; }
  explicit operator bool() const { return pdf > 0.f; }
};

// The coefficients of the classic local lighting model a BRDF maps to (docs/local-models.md,
// "Mapping the physical scene to the local model"): every BRDF's `local()`.
struct LocalCoefficients {
  Color kd{0.f};          // c_d: diffuse colour (times 1/pi gives the BRDF)
  Color ks{0.f};          // c_s: specular colour
  float shininess = 1.f;  // sigma
  bool blinn = false;     // its own model is Blinn-Phong (half vector) rather than Phong
};
// The exponent a delta lobe (a mirror, smooth glass) becomes in the classic local model.
inline constexpr float kDeltaLocalShininess = 1000.f;

// A Cook-Torrance lobe of the local models [Cook & Torrance 1982, "A Reflectance Model for Computer
// Graphics", ACM TOG 1(1)] (docs/local-models.md, "The lighting models"): microfacet roughness along
// the shading tangent and bitangent, F0, and a conductor's complex index (eta > 0: its exact Fresnel
// term instead of Schlick's F0). A BRDF whose own local model is Cook-Torrance returns its lobe from the
// optional hook `local_cook_torrance()` (then shininess and blinn of its local() are its Blinn-Phong
// counterpart, used under --lighting phong / blinn-phong); one BRDF of the list evaluates the lobe:
// `static T from_cook_torrance(const CookTorranceCoefficients&)` (CookTorranceBsdf, bsdf/list.hpp).
struct CookTorranceCoefficients {
  float alpha_x = 1.f, alpha_y = 1.f;
  Color f0{0.f};
  Color eta{0.f}, k{0.f};
  bool isotropic() const { return alpha_x == alpha_y; }
};

// Optional hooks with their defaults (the integrators and the loader ask these of any BRDF b):
// whether its lobe depends on the direction of the shading tangent (`bool anisotropic() const`), and
// what the local models leave out of it (`std::string local_model_loss() const`: "" for nothing, else
// the clause of a warning after "material 'NAME' (TYPE) ").
template <class B> bool anisotropic_lobe(const B& b) {
  if constexpr (requires { { b.anisotropic() } -> std::convertible_to<bool>; }) return b.anisotropic();
  else return false;
}
template <class B> std::string local_model_loss(const B& b) {
  if constexpr (requires { { b.local_model_loss() } -> std::convertible_to<std::string>; }) return b.local_model_loss();
  else return {};
}
// Whether a BRDF type can transmit: `static constexpr bool kTransmits = true;` for one whose flags()
// may hold kTransmission (default false); an MTL file's rules for glass apply to it (mtl_text.cpp).
template <class B> constexpr bool transmits() {
  if constexpr (requires { B::kTransmits; }) return B::kTransmits;
  else return false;
}

enum class ParamKind { kColor, kScalar };
struct ParamSpec {
  const char* name;
  ParamKind kind;
  float default_value;  // the only place a parameter's default is written
  const char* doc;      // what it means, shown in the loader's messages about it
  // An optional parameter (an alternative to others, e.g. ggx's roughness_u): params() leaves it out
  // unless it was given, and in a texture's values (Params::view) its default stands for "not given".
  bool optional = false;
};
// The entry of `name` in a BRDF's parameter table; used in constant expressions, so a name that is
// not in the table does not compile.
template <std::size_t N>
constexpr const ParamSpec& param_spec(const std::array<ParamSpec, N>& table, std::string_view name) {
  for (const ParamSpec& s : table)
    if (std::string_view(s.name) == name) return s;
  throw std::logic_error("no such parameter");
}

// The values of an MTL material that a BRDF can map from (loader: OBJ/MTL; docs/scene-format.md).
struct MtlValues {
  Color Kd{0.f}, Ks{0.f};
  float Ns = 0.f;
  float Pr = 0.f, Pm = 0.f;  // the PBR extension's roughness and metallic (0 when absent)
  float Ni = 1.f;            // the index of refraction (1 when absent, as tinyobjloader reads it)
  double d = 1.0;            // the opacity: d, else 1 - Tr (tinyobjloader's dissolve), 1 without either
  int illum = 0;             // the illumination model (0 when absent)
};
// Which BRDF an MTL material without `rendeq_brdf` gets: the one whose optional hook
// `static MtlClaim mtl_claim(const MtlValues&)` claims it the most strongly (ties: the first of the
// list). The claims are what the MTL values say [Wavefront MTL specification, "illum"; the PBR
// extension's Pm], weakest first: any material, no specular colour (Ks = 0), ray-traced reflection
// (illum 3 or 5), transparency or refraction (d < 1, illum 4, 6 or 7), a metal (Pm > 0).
enum class MtlClaim { kNone, kAny, kNoSpecular, kReflection, kTransparency, kMetal };

// Named parameter values of one BRDF instance, from a scene file or the command line. A colour
// given as one number is grey. Reading a value marks it used, so unknown keys can be reported.
class Params {
 public:
  void set(const std::string& key, std::vector<double> v) { values_[key] = std::move(v); }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  Color color(const std::string& key, float def) const;
  float scalar(const std::string& key, float def) const;
  // The value of a parameter of the table, or its default there.
  Color color(const ParamSpec& s) const { return view_ ? view_value(s) : color(s.name, s.default_value); }
  float scalar(const ParamSpec& s) const { return view_ ? view_value(s).x : scalar(s.name, s.default_value); }
  // Values in the order of a BRDF's parameter table (one Color per entry, a scalar in x), read by
  // color(spec) / scalar(spec) without allocating: a textured material rebuilds its BRDF at a hit
  // from these (scene/texture.hpp). `values` must outlive the view.
  template <std::size_t N> static Params view(const std::array<ParamSpec, N>& table, const Color* values) {
    Params p;
    p.view_ = values, p.view_table_ = table.data(), p.view_n_ = N;
    return p;
  }
  const std::map<std::string, std::vector<double>>& values() const { return values_; }
  std::string to_string() const;

 private:
  std::map<std::string, std::vector<double>> values_;
  const Color* view_ = nullptr;
  const ParamSpec* view_table_ = nullptr;
  std::size_t view_n_ = 0;
  // The entry of s in the view's table: by address (s comes from the same kParams), else by name.
  Color view_value(const ParamSpec& s) const {
    for (std::size_t i = 0; i < view_n_; ++i)
      if (&view_table_[i] == &s) return view_[i];
    for (std::size_t i = 0; i < view_n_; ++i)
      if (std::string_view(view_table_[i].name) == s.name) return view_[i];
    return Color(s.default_value);
  }
};

// Thrown by a BRDF's from_params for a bad value; the loader adds file and place.
struct ParamError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Params from literal keys and values (test grids, params()).
inline Params make_params(std::initializer_list<std::pair<const char*, std::vector<double>>> kv) {
  Params p;
  for (auto& [k, v] : kv) p.set(k, v);
  return p;
}
inline std::vector<double> rgb(const Color& c) { return {c.x, c.y, c.z}; }

// Checks every parameter name against the spec and every value for finiteness and range [0, +inf).
void validate_params(std::string_view bsdf, const ParamSpec* specs, std::size_t n, const Params& p);

}  // namespace rendeq
