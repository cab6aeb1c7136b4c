// PLY and glTF meshes (docs/meshes.md, "PLY, STL and glTF"): the same mesh written as OBJ, PLY (ASCII,
// binary little and big endian) and glTF 2.0 loads to the same triangles in the same order and renders
// bit-identically; bad files are errors naming the file and the element. Files are written here.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include "cli_support.hpp"
#include "uv_sphere.hpp"
#include "rendeq/integrators/render.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/scene/loader.hpp"

using namespace rendeq;

namespace {

// A UV sphere with normals, coordinates rounded to multiples of 2^-12 so that every format's text and
// bytes hold exactly the same floats (%.12g prints them exactly).
struct Ball {
  std::vector<Vec3> p, n;
  std::vector<Vec2> uv;  // written only when `with_uv`
  std::vector<std::uint32_t> idx;
  bool with_uv = false;
};
Ball ball(int slices, int stacks, bool with_uv = false) {
  Ball b;
  b.with_uv = with_uv;
  auto q = [](double x) { return float(std::round(x * 4096.0) / 4096.0); };
  auto vert = [&](double x, double y, double z) {
    b.p.push_back(Vec3(q(x), q(0.7 * y), q(z)));
    b.n.push_back(Vec3(q(x), q(y), q(z)));
    // multiples of 2^-12 in [0, 1]: 1 - v is exact, so glTF's flipped v reads back bit for bit
    b.uv.push_back(Vec2(q(0.5 + std::atan2(z, x) / (2 * M_PI)), q(0.5 + 0.5 * y)));
  };
  rendeq::test::uv_sphere(slices, stacks, vert, [&](std::uint32_t a, std::uint32_t c, std::uint32_t d) { b.idx.insert(b.idx.end(), {a, c, d}); });
  return b;
}

std::string fmt(const char* f, double a, double b, double c) {
  char s[128];
  std::snprintf(s, sizeof s, f, a, b, c);
  return s;
}

std::string obj_text(const Ball& b) {
  std::string s;
  for (std::size_t i = 0; i < b.p.size(); ++i) {
    s += fmt("v %.12g %.12g %.12g\n", b.p[i].x, b.p[i].y, b.p[i].z) + fmt("vn %.12g %.12g %.12g\n", b.n[i].x, b.n[i].y, b.n[i].z);
    if (b.with_uv) s += fmt("vt %.12g %.12g\n", b.uv[i].x, b.uv[i].y, 0.0);
  }
  for (std::size_t t = 0; t < b.idx.size(); t += 3) {
    std::string f = "f";
    for (int k = 0; k < 3; ++k) {
      const std::string i = std::to_string(b.idx[t + k] + 1);
      f += " " + i + "/" + (b.with_uv ? i : "") + "/" + i;
    }
    s += f + "\n";
  }
  return s;
}

template <class T>
void put(std::string& s, T v, bool big) {
  char c[sizeof(T)];
  std::memcpy(c, &v, sizeof v);
  if (big) std::reverse(c, c + sizeof c);
  s.append(c, sizeof c);
}

// format: "ascii", "binary_little_endian" or "binary_big_endian".
std::string ply_text(const Ball& b, const std::string& format) {
  std::string s = "ply\nformat " + format + " 1.0\ncomment rendeq test\nelement vertex " + std::to_string(b.p.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
                  "property float nz\n" + (b.with_uv ? "property float s\nproperty float t\n" : "") +
                  "element face " + std::to_string(b.idx.size() / 3) +
                  "\nproperty list uchar uint vertex_indices\nend_header\n";
  const bool big = format == "binary_big_endian";
  for (std::size_t i = 0; i < b.p.size(); ++i) {
    if (format == "ascii") {
      s += fmt("%.12g %.12g %.12g ", b.p[i].x, b.p[i].y, b.p[i].z) + fmt("%.12g %.12g %.12g", b.n[i].x, b.n[i].y, b.n[i].z);
      s += (b.with_uv ? fmt(" %.12g %.12g", b.uv[i].x, b.uv[i].y, 0.0) : std::string()) + "\n";
      continue;
    }
    for (int k = 0; k < 3; ++k) put(s, b.p[i][k], big);
    for (int k = 0; k < 3; ++k) put(s, b.n[i][k], big);
    for (int k = 0; b.with_uv && k < 2; ++k) put(s, b.uv[i][k], big);
  }
  for (std::size_t t = 0; t < b.idx.size(); t += 3) {
    if (format == "ascii") {
      s += "3 " + std::to_string(b.idx[t]) + " " + std::to_string(b.idx[t + 1]) + " " + std::to_string(b.idx[t + 2]) + "\n";
      continue;
    }
    put(s, std::uint8_t(3), big);
    for (int k = 0; k < 3; ++k) put(s, b.idx[t + k], big);
  }
  return s;
}

std::string base64(const std::string& in) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    std::uint32_t v = std::uint32_t(std::uint8_t(in[i])) << 16;
    if (i + 1 < in.size()) v |= std::uint32_t(std::uint8_t(in[i + 1])) << 8;
    if (i + 2 < in.size()) v |= std::uint8_t(in[i + 2]);
    out += a[(v >> 18) & 63], out += a[(v >> 12) & 63];
    out += i + 1 < in.size() ? a[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? a[v & 63] : '=';
  }
  return out;
}

// glTF 2.0 with one embedded buffer: positions, normals, uint32 indices (one primitive, triangles) and,
// with uv, TEXCOORD_0 after them (glTF's v runs down from the image's top: 1 - the OBJ's v).
std::string gltf_text(const Ball& b, std::size_t index_count) {
  std::string buf;
  for (const Vec3& v : b.p)
    for (int k = 0; k < 3; ++k) put(buf, v[k], false);
  for (const Vec3& v : b.n)
    for (int k = 0; k < 3; ++k) put(buf, v[k], false);
  for (std::uint32_t i : b.idx) put(buf, i, false);
  const std::size_t nv = b.p.size(), vb = 12 * nv, ib = 4 * b.idx.size();
  for (std::size_t i = 0; b.with_uv && i < nv; ++i) put(buf, b.uv[i].x, false), put(buf, 1.f - b.uv[i].y, false);
  Vec3 lo(1e30f), hi(-1e30f);
  for (const Vec3& v : b.p) lo = glm::min(lo, v), hi = glm::max(hi, v);
  const std::string uv_view = !b.with_uv ? "" : R"(, {"buffer": 0, "byteOffset": )" + std::to_string(2 * vb + ib) +
                                                     R"(, "byteLength": )" + std::to_string(8 * nv) + "}";
  const std::string uv_accessor = !b.with_uv ? "" : R"(, {"bufferView": 3, "componentType": 5126, "count": )" +
                                                         std::to_string(nv) + R"(, "type": "VEC2"})";
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1)" + std::string(b.with_uv ? R"(, "TEXCOORD_0": 3)" : "") +
         R"(}, "indices": 2, "mode": 4}]}],
    "buffers": [{"byteLength": )" + std::to_string(buf.size()) + R"(, "uri": "data:application/octet-stream;base64,)" +
         base64(buf) + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": )" + std::to_string(vb) + R"(},
                    {"buffer": 0, "byteOffset": )" + std::to_string(vb) + R"(, "byteLength": )" + std::to_string(vb) + R"(},
                    {"buffer": 0, "byteOffset": )" + std::to_string(2 * vb) + R"(, "byteLength": )" +
         std::to_string(ib) + "}" + uv_view + R"(],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": )" + std::to_string(nv) + R"(, "type": "VEC3",
                   "min": [)" + fmt("%.12g, %.12g, %.12g", lo.x, lo.y, lo.z) + "], \"max\": [" +
         fmt("%.12g, %.12g, %.12g", hi.x, hi.y, hi.z) + R"(]},
                  {"bufferView": 1, "componentType": 5126, "count": )" + std::to_string(nv) + R"(, "type": "VEC3"},
                  {"bufferView": 2, "componentType": 5125, "count": )" + std::to_string(index_count) +
         R"(, "type": "SCALAR"})" + uv_accessor + "]}";
}

// kd: the material's diffuse colour, or a texture of it.
std::string scene_json(const std::string& file, const std::string& kd = "[0.3, 0.5, 0.2]") {
  return R"({"camera": {"position": [0.3, 0.6, 3], "look_at": [0, 0, 0], "resolution": [32, 24]},
    "materials": {"shiny": {"type": "phong", "kd": )" + kd + R"(, "ks": [0.5, 0.3, 0.3], "shininess": 40}},
    "shapes": [{"type": "mesh", "file": ")" + file + R"(", "material": "shiny",
                "transform": {"rotate": {"axis": [1, 1, 0], "angle": 20}, "translate": [0.1, 0, 0]}},
               {"type": "quad", "vertices": [[-3, -1, 3], [3, -1, 3], [3, -1, -3], [-3, -1, -3]]}],
    "lights": [{"type": "point", "position": [2, 2, 2], "intensity": [3, 3, 3]},
               {"type": "environment", "radiance": [0.2, 0.2, 0.3]}]})";
}

// The SceneError message of a scene (written into t) whose mesh shape is the file `name` holding
// `text`; "" if it loads.
std::string mesh_file_error(const rendeq::testing::TempDir& t, const std::string& name, const std::string& text) {
  t.write(name, text);
  try {
    load_scene(t.write("bad.json", scene_json(name)));
  } catch (const SceneError& e) {
    return std::string(e.what());
  }
  return std::string();
}
}  // namespace

TEST_CASE("PLY (ascii, binary little and big endian) and glTF load to the OBJ's triangles and render bit-identically",
          "[mesh][formats]") {
  rendeq::testing::TempDir t("mesh-formats");
  const Ball b = ball(40, 20);
  t.write("m.obj", obj_text(b));
  t.write("ascii.ply", ply_text(b, "ascii"));
  t.write("le.ply", ply_text(b, "binary_little_endian"));
  t.write("be.PLY", ply_text(b, "binary_big_endian"));
  t.write("m.gltf", gltf_text(b, b.idx.size()));
  auto ref_scene = load_scene(t.write("obj.json", scene_json("m.obj")));
  RenderSettings st;
  st.spp = 4, st.seed = 3, st.threads = 2;
  const RenderResult ref = render(*ref_scene, st);
  const Mesh& rm = ref_scene->meshes[0];
  for (const char* f : {"ascii.ply", "le.ply", "be.PLY", "m.gltf"}) {
    INFO(f);
    auto s = load_scene(t.write(std::string(f) + ".json", scene_json(f)));
    REQUIRE(s->warnings == ref_scene->warnings);
    const Mesh& m = s->meshes[0];
    REQUIRE(m.idx.size() == rm.idx.size());
    REQUIRE(m.n.size() == rm.n.size());
    bool same = true;
    for (std::size_t i = 0; i < m.idx.size(); ++i)
      same = same && m.p[m.idx[i]] == rm.p[rm.idx[i]] && m.n[m.idx[i]] == rm.n[rm.idx[i]];
    CHECK(same);  // the same triangles, corner by corner, in the same order
    CHECK(m.p.size() == rm.p.size());  // and no more vertices than the OBJ's
    const RenderResult r = render(*s, st);
    CHECK(r.image.px == ref.image.px);
  }
}

TEST_CASE("textured PLY and glTF meshes read their texture coordinates and render bit-identically to the OBJ",
          "[mesh][formats][texture]") {
  rendeq::testing::TempDir t("mesh-formats-uv");
  Image tex(8, 4);  // a texture whose every texel differs, so a wrong or flipped uv shows
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) tex.at(x, y) = Color(0.05f * float(x), 0.1f * float(y), 0.4f - 0.04f * float(x + y));
  write_exr(t.path("tex.exr"), {{"", &tex}});
  const std::string kd = R"({"texture": "tex.exr", "scale": [3, 2]})";
  const Ball b = ball(24, 12, true);
  t.write("m.obj", obj_text(b));
  t.write("ascii.ply", ply_text(b, "ascii"));
  t.write("be.ply", ply_text(b, "binary_big_endian"));
  t.write("m.gltf", gltf_text(b, b.idx.size()));
  auto ref_scene = load_scene(t.write("obj.json", scene_json("m.obj", kd)));
  const Mesh& rm = ref_scene->meshes[0];
  REQUIRE(rm.uv.size() == rm.p.size());
  RenderSettings st;
  st.spp = 4, st.seed = 5, st.threads = 2;
  const RenderResult ref = render(*ref_scene, st);
  for (const char* f : {"ascii.ply", "be.ply", "m.gltf"}) {
    INFO(f);
    auto s = load_scene(t.write(std::string(f) + ".json", scene_json(f, kd)));
    const Mesh& m = s->meshes[0];
    REQUIRE(m.idx.size() == rm.idx.size());
    REQUIRE(m.uv.size() == m.p.size());
    CHECK(m.p.size() == rm.p.size());
    bool same = true;
    for (std::size_t i = 0; i < m.idx.size(); ++i)
      same = same && m.p[m.idx[i]] == rm.p[rm.idx[i]] && m.uv[m.idx[i]] == rm.uv[rm.idx[i]];
    CHECK(same);  // the same corners with the same texture coordinates (glTF's v flipped back exactly)
    CHECK(render(*s, st).image.px == ref.image.px);
  }
  // The broken variant: glTF's v not flipped (written as the OBJ's) reads the texture upside down.
  Ball flipped = b;
  for (Vec2& uv : flipped.uv) uv.y = 1.f - uv.y;
  t.write("flip.gltf", gltf_text(flipped, flipped.idx.size()));
  auto fs = load_scene(t.write("flip.json", scene_json("flip.gltf", kd)));
  CHECK(render(*fs, st).image.px != ref.image.px);
  // Without texture coordinates the textured material is refused, naming what the format lacks.
  const Ball plain = ball(6, 4);
  t.write("plain.ply", ply_text(plain, "ascii"));
  t.write("plain.gltf", gltf_text(plain, plain.idx.size()));
  for (auto [f, want] : {std::pair{"plain.ply", "vertex properties s, t"}, std::pair{"plain.gltf", "TEXCOORD_0"}}) {
    INFO(f);
    std::string msg;
    try {
      load_scene(t.write(std::string(f) + ".json", scene_json(f, kd)));
    } catch (const SceneError& e) {
      msg = e.what();
    }
    CHECK(msg.find("/shapes/0") != std::string::npos);
    CHECK(msg.find("no texture coordinates") != std::string::npos);
    CHECK(msg.find(want) != std::string::npos);
  }
}

TEST_CASE("bad PLY and glTF files are errors naming the file and the element", "[mesh][formats][badinput]") {
  rendeq::testing::TempDir t("mesh-formats-bad");
  const Ball b = ball(6, 4);
  auto error = [&](const std::string& name, const std::string& text) { return mesh_file_error(t, name, text); };
  auto expect = [&](const std::string& name, const std::string& text, std::initializer_list<std::string> parts) {
    const std::string msg = error(name, text);
    INFO(name << ": " << msg);
    CHECK(msg.rfind(t.path(name), 0) == 0);  // starts with the mesh file
    for (const auto& p : parts) CHECK(msg.find(p) != std::string::npos);
  };
  std::string ascii = ply_text(b, "ascii");
  const std::size_t body = ascii.find("end_header\n") + 11;
  const std::string nan = ascii.substr(0, body) + "nan" + ascii.substr(ascii.find(' ', body));  // vertex 0's x
  expect("nan.ply", nan, {"mesh 0 vertex 0: non-finite position"});
  std::string range = ascii;
  range.replace(range.rfind("\n3 ") + 3, 1, "999");
  expect("range.ply", range, {"face ", "vertex index 999", "out of range", "vertices"});
  expect("cut.ply", ascii.substr(0, ascii.rfind("\n3 ") + 1), {"truncated: element 'face' item", "is missing"});
  expect("short.ply", ascii.substr(0, ascii.rfind(' ')) + "\n", {"needs 4 numbers, the line has 3"});
  const std::string le = ply_text(b, "binary_little_endian"), be = ply_text(b, "binary_big_endian");
  expect("cutle.ply", le.substr(0, le.size() - 3), {"truncated: element 'face' item", "is cut off"});
  expect("cutbe.ply", be.substr(0, be.size() - 30), {"truncated: element 'face' item", "is cut off"});
  expect("cutv.ply", le.substr(0, le.find("end_header\n") + 11 + 10), {"truncated: element 'vertex' item"});
  expect("bad.ply", "ply\nformat ascii 1.0\nelement vertex x\nend_header\n", {"bad.ply:3: 'element' needs a name and a count"});
  expect("open.ply", "ply\nformat ascii 1.0\nelement vertex 1\n", {"no 'end_header'"});
  // Issue 29 (fuzz_mesh): Assimp 5.2 misreads an element declared twice (a bad free under ASan).
  expect("twice.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement vertex 1\nend_header\n",
         {"twice.ply:5: element 'vertex' is declared twice"});
  expect("junk.ply", "ply\nformat ascii 1.0\nelement face 1blender\nend_header\n", {"junk.ply:3: 'element' needs a name and a count"});
  // ... and reads past the end of a file whose "end_header" follows a '\r' (an ASan SEGV).
  expect("cr.ply", "ply\nformat binary_big_endian 1.0\nelement vertex 8\nproperty char x\n\rend_header\n" + std::string(39, '\0'),
         {"cr.ply:5: a PLY header line starts with white space"});
  expect("fmt.ply", "ply\nformat binary 1.0\nend_header\n", {"fmt.ply:2: unknown PLY format"});
  CHECK(error("nofaces.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                             "property float z\nend_header\n0 0 0\n").find("/shapes/0/file: mesh file") != std::string::npos);
  // glTF: an accessor longer than its buffer view, an index out of range.
  expect("long.gltf", gltf_text(b, b.idx.size() + 30), {"cannot read the mesh"});
  Ball far = b;
  far.idx[4] = 4000;
  expect("range.gltf", gltf_text(far, far.idx.size()), {"out-of-range vertex indices"});
  try {
    load_scene(t.write("absent.json", scene_json("absent.ply")));
    FAIL("a missing PLY loaded");
  } catch (const SceneError& e) {
    CHECK(std::string(e.what()).find(t.path("absent.ply") + ": cannot open the mesh file") == 0);
  }
}

// Issue 29 (fuzz/fuzz_mesh.cpp): a file is read only by Assimp's reader of its extension. A ".gltf" or
// ".stl" holding a PLY was handed to Assimp's PLY reader, past check_ply_body, which read past the end
// of a PLY with a broken header (fuzz/regressions/mesh/gltf-holding-ply-header: a crash under ASan).
TEST_CASE("a mesh file whose content is another format than its extension says is an error", "[mesh][formats][badinput]") {
  rendeq::testing::TempDir t("mesh-formats-other");
  const std::string ply = ply_text(ball(6, 4), "ascii");
  const std::string broken("ply\nformat binary_big_endi\0\0\0\0\0\0?\0\0\0\x80\0\xff\xff`\x10\0\xc5\xac\0\0\x02", 48);
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"ply.gltf", ply}, {"ply.glb", ply}, {"ply.stl", ply},
                                   {"broken.gltf", broken}, {"broken.stl", broken}}) {
    INFO(name);
    t.write(name, text);
    try {
      load_scene(t.write("other.json", scene_json(name)));
      FAIL("loaded");
    } catch (const SceneError& e) {
      const std::string msg = e.what();
      INFO(msg);
      CHECK(msg.rfind(t.path(name), 0) == 0);
      CHECK(msg.find(name == "ply.glb" ? "not a binary glTF file" : "cannot read the mesh") != std::string::npos);
    }
  }
}

// Issue 29, item 9: what Assimp lets through or misreports.
TEST_CASE("PLY extra numbers and negative indices, and singular glTF node matrices, are errors", "[mesh][formats][badinput]") {
  rendeq::testing::TempDir t("mesh-formats-29");
  const Ball b = ball(6, 4);
  auto error = [&](const std::string& name, const std::string& text) { return mesh_file_error(t, name, text); };
  const std::string ascii = ply_text(b, "ascii");
  REQUIRE(error("good.ply", ascii).empty());
  std::string extra = ascii;
  extra.insert(extra.size() - 1, " 7");  // the last face line: "3 a b c 7"
  std::string msg = error("extra.ply", extra);
  INFO(msg);
  CHECK(msg.find(t.path("extra.ply") + ":") == 0);
  CHECK(msg.find("element 'face' item " + std::to_string(b.idx.size() / 3)) != std::string::npos);
  CHECK(msg.find("needs 4 numbers, the line has 5") != std::string::npos);
  std::string neg = ascii;
  const std::size_t last = neg.rfind("\n3 ") + 3;
  neg.replace(last, neg.find(' ', last) - last, "-5");  // the last face's first index
  msg = error("neg.ply", neg);
  CAPTURE(msg);
  CHECK(msg.find("vertex index -5 is negative") != std::string::npos);
  std::string le = ply_text(b, "binary_little_endian");
  le.replace(le.size() - 4, 4, std::string("\xfb\xff\xff\xff", 4));  // the last index: -5 as a 32-bit integer
  msg = error("neg_le.ply", le);
  CAPTURE(msg);
  CHECK(msg.find("-5") != std::string::npos);
  CHECK(msg.find("4294967291") == std::string::npos);
  // A glTF node matrix of zeros (was accepted: every vertex at the origin).
  std::string g = gltf_text(b, b.idx.size());
  const std::string node = R"("nodes": [{"mesh": 0}])";
  REQUIRE(g.find(node) != std::string::npos);
  REQUIRE(error("good.gltf", g).empty());
  g.replace(g.find(node), node.size(), R"("nodes": [{"mesh": 0, "name": "flat", "matrix": [0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,1]}])");
  msg = error("zero.gltf", g);
  CAPTURE(msg);
  CHECK(msg.find(t.path("zero.gltf") + ": node 'flat': its transform matrix is singular") == 0);
}
