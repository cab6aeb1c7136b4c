#pragma once
// Shared vocabulary of the BRDFs: sample records, lobe flags and named parameters.
//
// Conventions (pbrt-v4's, sec. 9.1): directions are in the local shading frame (z = normal), both
// pointing away from the surface; eval(wo, wi) is f_r without the cosine; a sample's weight is
// f_r * cos(theta_i) / pdf; pdf is per unit solid angle. A sample with pdf == 0 is "no sample".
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
};
inline BsdfFlags operator|(BsdfFlags a, BsdfFlags b) { return BsdfFlags(unsigned(a) | unsigned(b)); }

struct BsdfSample {
  Vec3 wi{0.f};
  Color weight{0.f};  // f * cos / pdf (for a delta lobe: the reflectance)
  float pdf = 0.f;    // solid-angle pdf of the whole mixture; for a delta lobe 1 (not comparable)
  BsdfFlags lobe = kNone;
  bool is_delta() const { return lobe & kSpecular; }
  explicit operator bool() const { return pdf > 0.f; }
};

// The terms of a kd/ks mixture f = kd/pi + ks lobe (Phong, Blinn-Phong [Lewis 1994, "Making Shaders More
// Physically Plausible"]) selected by `lobes` (kDiffuse: kd/pi, kGlossy: the ks term); `lobe()` is only
// evaluated when its term is asked for. eval is all of them, the path continuation some (path.cpp).
template <class Lobe>
inline Color kd_ks_terms(const Color& kd, const Color& ks, unsigned lobes, Lobe&& lobe) {
  Color f(0.f);
  if (lobes & kDiffuse) f += kd * kInvPi;
  if (lobes & kGlossy) f += ks * lobe();
  return f;
}

// The coefficients of the classic local lighting model a BRDF maps to (see README, "Local models").
struct LocalCoefficients {
  Color kd{0.f};          // c_d: diffuse colour (times 1/pi gives the BRDF)
  Color ks{0.f};          // c_s: specular colour
  float shininess = 1.f;  // sigma
  bool blinn = false;     // its own model is Blinn-Phong (half vector) rather than Phong
};

enum class ParamKind { kColor, kScalar };
struct ParamSpec {
  const char* name;
  ParamKind kind;
  float default_value;
  const char* doc;  // what it means, shown in the loader's messages about it
};

// Named parameter values of one BRDF instance, from a scene file or the command line. A colour
// given as one number is grey. Reading a value marks it used, so unknown keys can be reported.
class Params {
 public:
  void set(const std::string& key, std::vector<double> v) { values_[key] = std::move(v); }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  Color color(const std::string& key, float def) const;
  float scalar(const std::string& key, float def) const;
  const std::map<std::string, std::vector<double>>& values() const { return values_; }
  std::string to_string() const;

 private:
  std::map<std::string, std::vector<double>> values_;
};

// Thrown by a BRDF's from_params for a bad value; the loader adds file and place.
struct ParamError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Checks every parameter name against the spec and every value for finiteness and range [0, +inf).
void validate_params(std::string_view bsdf, const ParamSpec* specs, std::size_t n, const Params& p);
// The closest name (Levenshtein distance) among candidates, or "" if none is close.
std::string closest_name(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace rendeq
