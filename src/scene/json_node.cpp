// JSON parsing with duplicate-key detection and the transform of a shape (src/scene/json_node.hpp).
#include "json_node.hpp"
#include <glm/gtc/matrix_transform.hpp>
#include <set>

namespace rendeq::detail {

namespace {

std::pair<int, int> line_col(const std::string& text, std::size_t byte) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') ++line, col = 1;
    else ++col;
  }
  return {line, col};
}

}  // namespace

glm::dmat3 parse_rotation(const Node& r) {
  glm::dmat3 R(1.0);
  auto one = [&](const Node& n) {
    n.expect_object({"axis", "angle"});
    DVec3 axis(n.require("axis").vec3());
    if (glm::length(axis) == 0.0) n["axis"].error("rotation axis must be non-zero");
    axis = glm::normalize(axis);
    double a = n.require("angle").number() * M_PI / 180.0;
    // Rodrigues' rotation formula [Rodrigues 1840; pbrt-v4, sec. 3.10.3].
    double c = std::cos(a), s = std::sin(a);
    glm::dmat3 M(1.0);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) {
        double v = axis[i] * axis[k] * (1 - c) + (i == k ? c : 0.0);
        int e = 3 - i - k;  // the remaining axis when i != k
        if (i != k) v += ((i + 1) % 3 == k ? -1.0 : 1.0) * axis[e] * s;
        M[k][i] = v;  // column k, row i
      }
    R = M * R;
  };
  if (r.j.is_array()) {
    for (std::size_t i = 0; i < r.j.size(); ++i) one(r.at(i));
  } else {
    one(r);
  }
  return R;
}

Transform parse_transform(const Node& t) {
  t.expect_object({"scale", "rotate", "translate", "matrix"});
  Transform tr;
  if (t.has("matrix")) {
    if (t.has("scale") || t.has("rotate") || t.has("translate"))
      t.error("'matrix' cannot be combined with scale/rotate/translate");
    Node m = t["matrix"];
    m.array(16);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) tr.m[c][r] = m.at(std::size_t(4 * r + c)).number();  // row-major in file
    if (tr.m[0][3] != 0.0 || tr.m[1][3] != 0.0 || tr.m[2][3] != 0.0 || tr.m[3][3] != 1.0)
      m.error("the last row must be 0, 0, 0, 1 (an affine transform; projective matrices are not supported)");
    glm::dmat3 a(tr.m);
    if (!(std::fabs(glm::determinant(a)) > 0.0) || !std::isfinite(glm::determinant(a)))
      m.error("the matrix is singular (its 3x3 part has determinant 0): it flattens the shape");
    double sx = glm::length(a[0]), sy = glm::length(a[1]), sz = glm::length(a[2]);
    tr.scale = sx;
    tr.uniform_scale = std::fabs(sx - sy) <= 1e-9 * sx && std::fabs(sx - sz) <= 1e-9 * sx &&
                       std::fabs(glm::dot(a[0], a[1])) <= 1e-9 * sx * sy && std::fabs(glm::dot(a[0], a[2])) <= 1e-9 * sx * sz;
  } else {
    glm::dmat4 S(1.0), R(1.0), T(1.0);
    if (t.has("scale")) {
      Node s = t["scale"];
      DVec3 sc = s.j.is_number() ? DVec3(s.number()) : DVec3(s.vec3());
      if (sc.x == 0.0 || sc.y == 0.0 || sc.z == 0.0) s.error("scale must be non-zero");
      S = glm::dmat4(glm::dvec4(sc.x, 0, 0, 0), glm::dvec4(0, sc.y, 0, 0), glm::dvec4(0, 0, sc.z, 0), glm::dvec4(0, 0, 0, 1));
      tr.uniform_scale = sc.x == sc.y && sc.y == sc.z;
      tr.scale = std::fabs(sc.x);
    }
    if (t.has("rotate")) R = glm::dmat4(parse_rotation(t["rotate"]));
    if (t.has("translate")) T = glm::translate(glm::dmat4(1.0), DVec3(t["translate"].vec3()));
    tr.m = T * R * S;
  }
  return tr;
}

namespace {

// A SAX pass over the text that finds the first duplicate key and its JSON pointer (nlohmann-json
// silently keeps the last one). Linear in the text: a set of keys per open object; the pointer is
// built only for the duplicate. (The DOM parser's callback variant is quadratic in the number of
// object-valued keys of one object: 215 s for 160,000.)
struct DuplicateKeys : nlohmann::json_sax<json> {
  struct Open {
    bool object;
    std::set<std::string> keys;
    std::string key;
    long index = -1;
  };
  std::vector<Open> stack;
  std::string dup, dup_ptr;

  void element() {
    if (!stack.empty() && !stack.back().object) ++stack.back().index;
  }
  bool value() { return element(), true; }
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return element(), stack.push_back({true, {}, {}, -1}), true; }
  bool start_array(std::size_t) override { return element(), stack.push_back({false, {}, {}, -1}), true; }
  bool end_object() override { return stack.pop_back(), true; }
  bool end_array() override { return stack.pop_back(), true; }
  bool key(string_t& k) override {
    stack.back().key = k;
    if (stack.back().keys.insert(k).second) return true;
    dup = k;
    for (const Open& o : stack) dup_ptr += "/" + (o.object ? o.key : std::to_string(o.index));
    return false;  // the first one is reported: stop
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }
};

}  // namespace

json parse_scene_json(const std::string& text, const std::string& path) {
  json root;
  try {
    root = json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const json::parse_error& e) {
    auto [line, col] = line_col(text, e.byte > 0 ? e.byte - 1 : 0);
    std::string msg = e.what();
    auto pos = msg.find("syntax error");
    fail_plain(path + ":" + std::to_string(line) + ":" + std::to_string(col),
               pos != std::string::npos ? msg.substr(pos) : msg);
  } catch (const json::exception& e) {
    // Number overflow (e.g. 1e999) is an out_of_range error without a position; the message quotes
    // the literal, whose first occurrence gives line and column.
    std::string msg = e.what();
    auto q0 = msg.find('\''), q1 = msg.rfind('\'');
    std::string where = path;
    if (q0 != std::string::npos && q1 > q0) {
      auto at = text.find(msg.substr(q0 + 1, q1 - q0 - 1));
      if (at != std::string::npos) {
        auto [line, col] = line_col(text, at);
        where += ":" + std::to_string(line) + ":" + std::to_string(col);
      }
    }
    auto pos = msg.find("] ");
    fail_plain(where, (pos != std::string::npos ? msg.substr(pos + 2) : msg) + " (not representable as a finite number)");
  }
  // The text is valid JSON here (the parse above threw otherwise).
  DuplicateKeys d;
  json::sax_parse(text, &d, json::input_format_t::json, /*strict=*/true, /*ignore_comments=*/false);
  if (!d.dup.empty())
    fail(path, d.dup_ptr, "duplicate key '" + shown(d.dup) + "' (each key may appear once per object)");

  return root;
}

}  // namespace rendeq::detail
