#pragma once
// A JSON value with its place in the scene file, for the loader's checks and messages (internal to
// src/scene/; docs/robustness.md, "Errors and exit codes").
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>
#include "fail.hpp"
#include "rendeq/math/frame.hpp"
#include "rendeq/input/input.hpp"
#include "rendeq/scene/loader.hpp"

namespace rendeq::detail {

using json = nlohmann::json;

// "unknown KIND 'NAME'" with the closest of `names` (docs/robustness.md, "Errors and exit codes").
// `context` follows the name ("unknown key 'x' for a lambert material").
inline std::string unknown(const std::string& kind, const std::string& name, const std::vector<std::string>& names,
                    const std::string& context = "") {
  std::string hint = suggest_name(name, names);
  return "unknown " + kind + " '" + shown(name) + "'" + context + (hint.empty() ? "" : " (did you mean '" + hint + "'?)");
}

// The same for a type, listing every valid one: "unknown material type 'glas' (did you mean
// 'glass'?); the types: lambert, phong, blinn_phong, mirror".
inline std::string unknown_type(const std::string& kind, const std::string& name, const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return unknown(kind, name, names) + "; the types: " + list;
}

// A double as the shortest text that reads back as the same value (1.5, 3e+38).
inline std::string number_text(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A JSON value with its place in the file, for error messages.
struct Node {
  const json& j;
  std::string ptr;
  const std::string& file;

  [[noreturn]] void error(const std::string& what) const { fail(file, ptr, what); }
  Node operator[](const std::string& key) const { return Node{j.at(key), ptr + "/" + key, file}; }
  Node at(std::size_t i) const { return Node{j.at(i), ptr + "/" + std::to_string(i), file}; }
  bool has(const std::string& key) const { return j.is_object() && j.contains(key); }

  void expect_object(const std::vector<std::string>& allowed) const {
    if (!j.is_object()) error("expected an object, found " + std::string(j.type_name()));
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end())
        fail(file, ptr + "/" + it.key(), unknown("key", it.key(), allowed));
    }
  }
  Node require(const std::string& key) const {
    if (!has(key)) error("missing required key '" + key + "'");
    return (*this)[key];
  }
  double number() const {
    if (!j.is_number()) error("expected a number, found " + std::string(j.type_name()));
    double v = j.get<double>();
    if (!std::isfinite(v)) error("number is not finite");
    if (std::fabs(v) > 3.0e38) error("number is out of range for single precision");
    return v;
  }
  double number_in(double lo, double hi, const char* what) const {
    double v = number();
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << what << " must lie in [" << lo << ", " << hi << "], got " << v;
      error(os.str());
    }
    return v;
  }
  // A whole number in [lo, hi]: 1.5 is "WHAT must be an integer, got 1.5" (`what` may say more,
  // e.g. "resolution must be a whole number of pixels (an integer)"); the range is checked after.
  double integer(const std::string& what) const {
    double v = number();
    if (v != std::floor(v)) error(what + (what.find("integer") == std::string::npos ? " must be an integer" : "") +
                                  ", got " + number_text(v));
    return v;
  }
  std::string string() const {
    if (!j.is_string()) error("expected a string, found " + std::string(j.type_name()));
    return j.get<std::string>();
  }
  bool boolean() const {
    if (!j.is_boolean()) error("expected true or false, found " + std::string(j.type_name()));
    return j.get<bool>();
  }
  const json& array(std::size_t n = 0) const {
    if (!j.is_array()) error("expected an array, found " + std::string(j.type_name()));
    if (n && j.size() != n) error("expected an array of " + std::to_string(n) + " elements, found " + std::to_string(j.size()));
    return j;
  }
  Vec3 vec3() const {
    array(3);
    return Vec3(float(at(0).number()), float(at(1).number()), float(at(2).number()));
  }
  // A position: a triple whose components lie within kMaxCoordinate (loader.hpp).
  Vec3 point(const std::string& what) const {
    const Vec3 p = vec3();
    for (std::size_t i = 0; i < 3; ++i)
      if (std::fabs(double(p[int(i)])) > kMaxCoordinate) at(i).error(beyond_coordinates(what, at(i).number()));
    return p;
  }
  static std::string beyond_coordinates(const std::string& what, double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);  // 7.07107e+18, not 7071067798081452032
    return what + " coordinate " + text + " is beyond the limit of 1e16 (rays must stay within "
           "Embree's valid range, about 1.8e18; keep the scene near the origin)";
  }
  // Every point of `ps` (a mesh's vertices after its transform) within kMaxCoordinate, else an error here.
  void check_points(const std::vector<Vec3>& ps) const {
    for (std::size_t k = 0; k < ps.size(); ++k)
      for (int i = 0; i < 3; ++i)
        if (!(std::fabs(double(ps[k][i])) <= kMaxCoordinate))
          error(std::isfinite(ps[k][i]) ? beyond_coordinates("vertex " + std::to_string(k) + " (after the transform)", ps[k][i])
                                        : "mesh has a non-finite vertex position");
  }
  // An RGB colour: a triple or one number (grey); non-negative.
  Color color() const {
    Color c = j.is_number() ? Color(float(number())) : vec3();
    if (c.x < 0.f || c.y < 0.f || c.z < 0.f) error("colour components must be non-negative");
    return c;
  }
  // An emitted radiance, intensity or irradiance: a colour of at most kMaxEmission per component
  // (loader.hpp: above it, radiance x throughput / pdf overflows single precision).
  Color emitted(const char* what) const {
    Color c = color();
    double m = 0.0;  // the largest component as written (the float may round above 1e30)
    for (double v : numbers()) m = std::max(m, v);
    if (m > kMaxEmission)
      error(std::string(what) + " " + number_text(m) + " is above the limit of 1e30 (radiance x throughput / pdf "
            "must stay finite in single precision; every sample would be NaN or infinite)");
    return c;
  }
  std::vector<double> numbers() const {
    if (j.is_number()) return {number()};
    array();
    std::vector<double> v;
    for (std::size_t i = 0; i < j.size(); ++i) v.push_back(at(i).number());
    return v;
  }
};

// 4x4 affine transform: M = T * R * S (scale first, then rotations in order, then translation).
struct Transform {
  glm::dmat4 m{1.0};
  bool uniform_scale = true;
  double scale = 1.0;
  Vec3 point(const Vec3& p) const { return Vec3(m * glm::dvec4(DVec3(p), 1.0)); }
  Vec3 normal(const Vec3& n) const {
    return Vec3(glm::transpose(glm::inverse(glm::dmat3(m))) * DVec3(n));
  }
};

Transform parse_transform(const Node& t);
// A "rotate" value: {axis, angle in degrees} or a list of them applied in order (docs/scene-format.md).
glm::dmat3 parse_rotation(const Node& r);

// The scene text parsed; malformed JSON (with line and column), numbers that overflow a double and
// duplicate keys (with their JSON pointer) throw SceneError.
json parse_scene_json(const std::string& text, const std::string& path);

}  // namespace rendeq::detail
