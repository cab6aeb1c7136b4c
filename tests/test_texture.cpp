// Textures (docs/textures.md): sRGB decode against IEC 61966-2-1, bilinear weights, texel centres and
// wrap modes, image reading, the loader's bad-input checks, and a textured quad rendered at 1 spp equal
// to the texture's value times the known irradiance.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include "cli_support.hpp"
#include "rendeq/integrators/local_settings.hpp"
#include "rendeq/integrators/render.hpp"
#include "rendeq/io/exr_read.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/scene/loader.hpp"
#include "rendeq/scene/texcoord.hpp"
#include "rendeq/scene/texture.hpp"
#include "scene_error_support.hpp"

using namespace rendeq;
using rendeq::test::expect_scene_error;
using rendeq::test::scene_load_error;
using rendeq::testing::TempDir;

namespace {

// IEC 61966-2-1:1999, sec. 5.2, written out independently of the code under test.
double iec_srgb(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

// A 2x2 image: top-left a, top-right b, bottom-left c, bottom-right d.
Image quad_image(Color a, Color b, Color c, Color d) {
  Image im(2, 2);
  im.at(0, 0) = a, im.at(1, 0) = b, im.at(0, 1) = c, im.at(1, 1) = d;
  return im;
}

void check_close(const Color& got, const Color& want, float tol = 1e-6f) {
  INFO("got " << got.x << " " << got.y << " " << got.z << ", want " << want.x << " " << want.y << " " << want.z);
  CHECK(std::fabs(got.x - want.x) <= tol);
  CHECK(std::fabs(got.y - want.y) <= tol);
  CHECK(std::fabs(got.z - want.z) <= tol);
}

}  // namespace

TEST_CASE("sRGB decode equals the IEC 61966-2-1 formula for every 8-bit code", "[texture]") {
  double worst = 0.0, worst_gamma22 = 0.0;
  for (int c = 0; c < 256; ++c) {
    const double v = c / 255.0, want = iec_srgb(v);
    worst = std::max(worst, std::fabs(double(srgb_to_linear(float(v))) - want));
    worst_gamma22 = std::max(worst_gamma22, std::fabs(std::pow(v, 2.2) - want));
  }
  CHECK(worst <= 6e-8);  // one float rounding of values <= 1
  CHECK(srgb_to_linear(0.f) == 0.f);
  CHECK(srgb_to_linear(1.f) == 1.f);
  CHECK(std::fabs(srgb_to_linear(0.04045f) - 0.04045f / 12.92f) < 1e-8f);  // the linear segment's end
  // The broken variant the test must catch: gamma 2.2 is off by more than 1e-3 for some code.
  CHECK(worst_gamma22 > 1e-3);
}

TEST_CASE("bilinear lookup: texel centres, weights and the two wrap modes", "[texture]") {
  const Color a(1, 0, 0), b(0, 1, 0), c(0, 0, 1), d(1, 1, 1);
  const Image im = quad_image(a, b, c, d);
  for (TextureWrap w : {TextureWrap::kRepeat, TextureWrap::kClamp}) {
    // Texel (i, j) has its centre at s = (i + 0.5)/w, t = 1 - (j + 0.5)/h (t = 0 the bottom row).
    check_close(bilinear(im, Vec2(0.25f, 0.75f), w), a);
    check_close(bilinear(im, Vec2(0.75f, 0.75f), w), b);
    check_close(bilinear(im, Vec2(0.25f, 0.25f), w), c);
    check_close(bilinear(im, Vec2(0.75f, 0.25f), w), d);
    // The weights: a quarter of the way from a's centre to b's, and the centre of all four.
    check_close(bilinear(im, Vec2(0.375f, 0.75f), w), 0.75f * a + 0.25f * b);
    check_close(bilinear(im, Vec2(0.5f, 0.5f), w), 0.25f * (a + b + c + d));
    // (0.3, 0.6): x = 0.3 * 2 - 0.5 = 0.1, y = (1 - 0.6) * 2 - 0.5 = 0.3 from a's centre.
    check_close(bilinear(im, Vec2(0.3f, 0.6f), w), 0.7f * (0.9f * a + 0.1f * b) + 0.3f * (0.9f * c + 0.1f * d), 1e-6f);
  }
  // At the left edge s = 0 (half a texel left of a's centre): repeat blends in the right column, clamp does not.
  check_close(bilinear(im, Vec2(0.f, 0.75f), TextureWrap::kRepeat), 0.5f * (a + b));
  check_close(bilinear(im, Vec2(0.f, 0.75f), TextureWrap::kClamp), a);
  // Repeat is periodic in s and t (also far away and for negative st); clamp holds the edge texel.
  check_close(bilinear(im, Vec2(3.375f, -1.25f), TextureWrap::kRepeat), bilinear(im, Vec2(0.375f, 0.75f), TextureWrap::kRepeat));
  check_close(bilinear(im, Vec2(-5.f, 7.f), TextureWrap::kClamp), a);
  check_close(bilinear(im, Vec2(9.f, -2.f), TextureWrap::kClamp), d);
  // Non-finite st reads a texel instead of indexing out of the image.
  CHECK(is_finite(bilinear(im, Vec2(NAN, INFINITY), TextureWrap::kRepeat)));
}

TEST_CASE("checker texture and uv scale", "[texture]") {
  Texture t;
  t.check_a = Color(0.2f), t.check_b = Color(0.7f);
  t.scale = Vec2(4.f, 4.f);
  CHECK(t.eval(Vec2(0.1f, 0.1f)) == Color(0.2f));   // (0, 0): even
  CHECK(t.eval(Vec2(0.3f, 0.1f)) == Color(0.7f));   // (1, 0): odd
  CHECK(t.eval(Vec2(0.3f, 0.3f)) == Color(0.2f));   // (1, 1): even
  CHECK(t.eval(Vec2(-0.1f, 0.1f)) == Color(0.7f));  // (-1, 0): odd
  Color lo, hi;
  t.range(lo, hi);
  CHECK(lo == Color(0.2f));
  CHECK(hi == Color(0.7f));
}

TEST_CASE("sphere texture coordinates: u = phi / 2pi, v = 1 - theta / pi about +z", "[texture]") {
  check_close(Color(sphere_st(Vec3(0, 0, 1)), 0.f), Color(0.f, 1.f, 0.f));
  check_close(Color(sphere_st(Vec3(0, 0, -1)), 0.f), Color(0.f, 0.f, 0.f));
  check_close(Color(sphere_st(Vec3(1, 0, 0)), 0.f), Color(0.f, 0.5f, 0.f));
  check_close(Color(sphere_st(Vec3(0, 1, 0)), 0.f), Color(0.25f, 0.5f, 0.f));
  check_close(Color(sphere_st(Vec3(0, -1, 0)), 0.f), Color(0.75f, 0.5f, 0.f));
}

TEST_CASE("PNG textures are decoded from sRGB (or read linear on request)", "[texture]") {
  TempDir d("texture-png");
  write_png_rgb8(d.path("t.png"), 2, 1, {0, 128, 255, 10, 200, 64});
  auto im = read_texture_image(d.path("t.png"), true);
  REQUIRE(im->width == 2);
  REQUIRE(im->height == 1);
  check_close(im->at(0, 0), Color(0.f, float(iec_srgb(128 / 255.0)), 1.f), 1e-7f);
  check_close(im->at(1, 0), Color(float(iec_srgb(10 / 255.0)), float(iec_srgb(200 / 255.0)), float(iec_srgb(64 / 255.0))), 1e-7f);
  auto lin = read_texture_image(d.path("t.png"), false);
  check_close(lin->at(0, 0), Color(0.f, 128 / 255.f, 1.f), 1e-7f);
  // EXR: linear, as written.
  Image e(1, 1);
  e.px[0] = Color(2.5f, 0.25f, 0.f);
  write_exr(d.path("t.exr"), {{"", &e}});
  check_close(read_texture_image(d.path("t.exr"), true)->at(0, 0), e.px[0]);
}

namespace {

std::string textured_scene(const std::string& shape, const std::string& albedo) {
  return R"({"camera": {"type": "orthographic", "position": [0,0,5], "look_at": [0,0,0], "height": 2, "resolution": [16,16]},
    "materials": {"tex": {"type": "lambert", "albedo": )" + albedo + R"(}},
    "shapes": [)" + shape + R"(],
    "lights": [{"type": "directional", "direction": [0,0,-1], "irradiance": 2}]})";
}
const std::string kQuad = R"({"type": "quad", "material": "tex", "vertices": [[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]]})";

std::string load_error(const TempDir& d, const std::string& json) { return scene_load_error(json, d.path("scene.json")); }

void expect_error(const TempDir& d, const std::string& json, std::initializer_list<std::string> parts) {
  expect_scene_error(json, d.path("scene.json"), parts);
}

}  // namespace

TEST_CASE("a textured quad at 1 spp is the texture's value times the irradiance over pi", "[texture][render]") {
  TempDir d("texture-render");
  // 2x2 texels, clamp: the quad's four corner quarters (outside the texel centres) are exactly one texel each.
  Image im = quad_image(Color(0.8f, 0.1f, 0.1f), Color(0.1f, 0.8f, 0.1f), Color(0.1f, 0.1f, 0.8f), Color(0.5f));
  write_exr(d.path("albedo.exr"), {{"", &im}});
  auto scene = load_scene_from_string(textured_scene(kQuad, R"({"texture": "albedo.exr", "wrap": "clamp"})"),
                                      d.path("scene.json"));
  RenderSettings st;
  st.spp = 1;
  st.max_depth = 1;
  st.threads = 1;
  const RenderResult r = render(*scene, st);
  // The quad fills the image (height 2 = the quad's side): pixel (x, y) from the top-left covers st in
  // [x/16, (x+1)/16] x [1 - (y+1)/16, 1 - y/16]. Lambert: L = albedo / pi * E cos, cos = 1, E = 2.
  const float k = 2.f / kPi;
  for (auto [x, y, c] : {std::tuple{0, 0, im.at(0, 0)}, std::tuple{3, 2, im.at(0, 0)}, std::tuple{15, 0, im.at(1, 0)},
                         std::tuple{1, 14, im.at(0, 1)}, std::tuple{13, 12, im.at(1, 1)}}) {
    INFO("pixel " << x << ", " << y);
    check_close(r.image.at(x, y), k * c, 1e-5f);
  }
  // Across the middle the bilinear blend lies strictly between the texels.
  const Color mid = r.image.at(8, 3);
  CHECK(mid.x < k * 0.8f - 1e-3f);
  CHECK(mid.x > k * 0.1f + 1e-3f);
  // Determinism: the same image for another thread count.
  st.threads = 2;
  const RenderResult r2 = render(*scene, st);
  CHECK(r2.image.px == r.image.px);
}

TEST_CASE("checker-textured quad: the checker's two albedos exactly, and untextured pixels unchanged", "[texture][render]") {
  TempDir d("texture-checker");
  auto scene = load_scene_from_string(
      textured_scene(kQuad, R"({"checker": {"a": 0.25, "b": 0.75}, "scale": [2, 2]})"), d.path("scene.json"));
  RenderSettings st;
  st.spp = 1;
  st.max_depth = 1;
  const RenderResult r = render(*scene, st);
  check_close(r.image.at(2, 13), Color(0.25f * 2.f / kPi), 1e-6f);  // st in [0, 0.5)^2: even
  check_close(r.image.at(13, 13), Color(0.75f * 2.f / kPi), 1e-6f);
  check_close(r.image.at(2, 2), Color(0.75f * 2.f / kPi), 1e-6f);
  check_close(r.image.at(13, 2), Color(0.25f * 2.f / kPi), 1e-6f);
}

TEST_CASE("texture range checks: values the BRDF refuses are clamped with one warning at load", "[texture][badinput]") {
  TempDir d("texture-range");
  Image im(1, 2);
  im.px = {Color(1.5f), Color(0.5f)};  // an albedo of 1.5 creates energy
  write_exr(d.path("bright.exr"), {{"", &im}});
  auto scene = load_scene_from_string(textured_scene(kQuad, R"({"texture": "bright.exr"})"), d.path("scene.json"));
  REQUIRE(scene->warnings.size() == 1);
  INFO(scene->warnings[0]);
  CHECK(scene->warnings[0].find("/materials/tex") != std::string::npos);
  CHECK(scene->warnings[0].find("albedo > 1") != std::string::npos);
  const Bsdf b = scene->materials[0].textures->at(Vec2(0.5f, 0.75f));  // the 1.5 texel
  CHECK(std::get<Lambert>(b).albedo.x <= 1.f);
  CHECK(std::get<Lambert>(b).albedo.x > 0.999f);
  // kd + ks > 1 by a texture on kd: clamped so that the sum stays <= 1.
  auto s2 = load_scene_from_string(
      textured_scene(kQuad, "0.5}, \"p\": {\"type\": \"phong\", \"ks\": 0.5, \"kd\": {\"texture\": \"bright.exr\"}"),
      d.path("scene.json"));
  const auto pm = std::find_if(s2->materials.begin(), s2->materials.end(), [](const Material& m) { return m.name == "p"; });
  REQUIRE(pm != s2->materials.end());
  const Material& p = *pm;
  REQUIRE(p.textures);
  const Bsdf pb = p.textures->at(Vec2(0.5f, 0.75f));
  const Phong& ph = std::get<Phong>(pb);
  CHECK(ph.kd.x + ph.ks.x <= 1.f + 1e-6f);
}

TEST_CASE("bad textures are refused naming the file, the JSON path and the problem", "[texture][badinput]") {
  TempDir d("texture-bad");
  const std::string at = "/materials/tex/albedo/texture";
  auto tex = [](const std::string& f) { return R"({"texture": ")" + f + "\"}"; };
  expect_error(d, textured_scene(kQuad, tex("wood.png")), {d.path("scene.json"), at, d.path("wood.png"), "does not exist"});
  d.write("text.png", "this is not an image");
  expect_error(d, textured_scene(kQuad, tex("text.png")), {at, "text.png", "not an image"});
  d.write("empty.png", "");
  expect_error(d, textured_scene(kQuad, tex("empty.png")), {at, "empty.png", "empty"});
  // Truncated: a valid PNG cut in its pixel data.
  std::vector<unsigned char> rgb(3 * 64 * 64);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = (unsigned char)(i * 7919 % 251);
  write_png_rgb8(d.path("whole.png"), 64, 64, rgb);
  std::ifstream in(d.path("whole.png"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  d.write("cut.png", bytes.substr(0, bytes.size() / 2));
  expect_error(d, textured_scene(kQuad, tex("cut.png")), {at, "cut.png", "truncated or corrupt"});
  // 0x0: a PNG header whose IHDR says width 0.
  std::string zero = bytes.substr(0, 33);
  for (int i = 16; i < 24; ++i) zero[std::size_t(i)] = 0;
  d.write("zero.png", zero + bytes.substr(33));
  expect_error(d, textured_scene(kQuad, tex("zero.png")), {at, "zero.png"});
  // NaN texels in an EXR.
  Image nan(2, 2);
  nan.px = {Color(0.5f), Color(0.5f), Color(0.5f, NAN, 0.5f), Color(0.5f)};
  write_exr(d.path("nan.exr"), {{"", &nan}});
  expect_error(d, textured_scene(kQuad, tex("nan.exr")), {at, "nan.exr", "texel (0, 1)", "NaN"});
  // Options.
  Image ok(1, 1);
  ok.px[0] = Color(0.5f);
  write_exr(d.path("ok.exr"), {{"", &ok}});
  expect_error(d, textured_scene(kQuad, R"({"texture": "ok.exr", "wrap": "mirror"})"), {"/materials/tex/albedo/wrap", "unknown wrap mode"});
  expect_error(d, textured_scene(kQuad, R"({"texture": "ok.exr", "scal": [1, 1]})"), {"/materials/tex/albedo/scal", "did you mean 'scale'"});
  // A texture on a shape without texture coordinates: a triangles shape, an OBJ without vt.
  const std::string tri = R"({"type": "triangles", "material": "tex", "vertices": [[0,0,0],[1,0,0],[0,1,0]], "indices": [0,1,2]})";
  expect_error(d, textured_scene(tri, tex("ok.exr")), {"/shapes/0", "material 'tex' is textured", "no texture coordinates"});
  d.write("novt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_error(d, textured_scene(R"({"type": "mesh", "file": "novt.obj", "material": "tex"})", tex("ok.exr")),
               {"/shapes/0", "no texture coordinates", "'vt' on every face"});
  // With vt it loads, and the interpolated st reaches the hit.
  d.write("vt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
  CHECK(load_error(d, textured_scene(R"({"type": "mesh", "file": "vt.obj", "material": "tex"})", tex("ok.exr"))) == "");
}

TEST_CASE("OBJ vt: texture coordinates per vertex, split where a position has two", "[texture]") {
  TempDir d("texture-obj");
  // Two triangles share positions 1 and 3 but with different vt on the second: 6 vertices, not 4.
  d.write("m.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                   "f 1/1 2/2 3/3\nf 1/5 3/5 4/4\n");
  auto scene = load_scene_from_string(
      textured_scene(R"({"type": "mesh", "file": "m.obj", "material": "tex"})", "0.5"), d.path("scene.json"));
  const Mesh& m = scene->meshes[0];
  REQUIRE(m.uv.size() == m.p.size());
  CHECK(m.p.size() == 6);
  SurfaceHit hit;
  REQUIRE(intersect(*scene, Ray{Vec3(0.75f, 0.25f, 1.f), Vec3(0, 0, -1), kInf}, hit));
  const Vec2 st = hit_st(*scene, hit);
  CHECK(std::fabs(st.x - 0.75f) < 1e-5f);
  CHECK(std::fabs(st.y - 0.25f) < 1e-5f);
}

TEST_CASE("MTL map_Kd, map_Ks, map_Ns: textures of the BRDF's mapped parameters, errors with the MTL line", "[texture][badinput]") {
  TempDir d("texture-mtl");
  Image im(2, 1);
  im.px = {Color(0.2f), Color(0.8f)};
  write_exr(d.path("kd.exr"), {{"", &im}});
  const std::string obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl m\nf 1/1 2/2 3/3\n";
  d.write("m.obj", obj);
  auto load = [&](const std::string& mtl) {
    d.write("m.mtl", mtl);
    return load_scene_from_string(textured_scene(R"({"type": "mesh", "file": "m.obj"})", "0.5"), d.path("scene.json"));
  };
  auto error = [&](const std::string& mtl) {
    d.write("m.mtl", mtl);
    return load_error(d, textured_scene(R"({"type": "mesh", "file": "m.obj"})", "0.5"));
  };
  {
    auto s = load("newmtl m\nKd 0.5 0.5 0.5\nKs 0.25 0.25 0.25\nNs 20\nmap_Kd -s 2 3 kd.exr\nmap_Ns kd.exr\n");
    const auto it = std::find_if(s->materials.begin(), s->materials.end(), [](const Material& m) { return m.name == "m"; });
    REQUIRE(it != s->materials.end());
    REQUIRE(it->textures);
    REQUIRE(it->textures->bindings.size() == 2);
    const TextureBinding& kd = it->textures->bindings[0];
    CHECK(kd.tex.factor == Color(0.5f));  // map_Kd times Kd [MTL specification]
    CHECK(kd.tex.scale == Vec2(2.f, 3.f));
    CHECK(it->textures->bindings[1].tex.factor == Color(20.f));  // map_Ns times Ns
    const Bsdf b = it->textures->at(Vec2(0.75f / 2.f, 0.5f));  // the 0.8 texel (s scaled by 2)
    const Phong& ph = std::get<Phong>(b);
    CHECK(std::fabs(ph.kd.x - 0.4f) < 1e-6f);
    CHECK(std::fabs(ph.n - 0.35f * 20.f) < 1e-4f);  // map_Ns unscaled: s = 0.375 is 0.75 0.2 + 0.25 0.8
  }
  std::string e = error("newmtl m\nKd 0.5 0.5 0.5\nmap_Kd wood.png\n");
  INFO(e);
  CHECK(e.find(d.path("m.mtl") + ":3: 'map_Kd' image '" + d.path("wood.png") + "' does not exist") != std::string::npos);
  e = error("newmtl m\nKd 0.5 0.5 0.5\nmap_Kd -s kd.exr\n");
  CHECK(e.find(":3: 'map_Kd' -s takes one to three numbers") != std::string::npos);
  // A lambert (Ks = 0) takes nothing from Ns: map_Ns warns.
  auto s = load("newmtl m\nKd 0.5 0.5 0.5\nmap_Ns kd.exr\n");
  REQUIRE(s->warnings.size() == 1);
  CHECK(s->warnings[0].find(":3: 'map_Ns' is ignored: material 'm' is a lambert") != std::string::npos);
  // An OBJ without vt and a map_Kd: refused naming the shape.
  d.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
  e = error("newmtl m\nKd 0.5 0.5 0.5\nmap_Kd kd.exr\n");
  CHECK(e.find("/shapes/0: material 'm' is textured but this shape has no texture coordinates") != std::string::npos);
}

TEST_CASE("texel-centre check catches a lookup with centres at i/w (a broken variant)", "[texture]") {
  // The broken lookup: x = s w (no half-texel shift), repeat wrap; the centre test above must reject it.
  const Image im = quad_image(Color(1, 0, 0), Color(0, 1, 0), Color(0, 0, 1), Color(1, 1, 1));
  auto broken = [&](Vec2 st) {
    const float x = st.x * 2.f, y = (1.f - st.y) * 2.f;
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const float fx = x - float(x0), fy = y - float(y0);
    auto at = [&](int i, int j) { return im.at(((i % 2) + 2) % 2, ((j % 2) + 2) % 2); };
    return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) + fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
  };
  const Color good = bilinear(im, Vec2(0.25f, 0.75f), TextureWrap::kRepeat), bad = broken(Vec2(0.25f, 0.75f));
  CHECK(glm::length(good - Color(1, 0, 0)) < 1e-6f);
  CHECK(glm::length(bad - Color(1, 0, 0)) > 0.1f);  // would fail the texel-centre check
}

TEST_CASE("local models: textured Phong shading per sample equals the path tracer, Gouraud lights the corners", "[texture][local]") {
  TempDir d("texture-local");
  auto scene = load_scene_from_string(
      textured_scene(kQuad, R"({"checker": {"a": 0.25, "b": 0.75}, "scale": [2, 2]})"), d.path("scene.json"));
  RenderSettings st;
  st.spp = 1;
  st.max_depth = 1;
  const RenderResult path = render(*scene, st);
  st.integrator = IntegratorKind::kLocal;
  st.local.shading = LocalShading::kPhong;
  const RenderResult phong = render(*scene, st);
  // Lambert in the local model: c_d cos E = albedo / pi * E, the path tracer's direct term.
  for (auto [x, y] : {std::pair{2, 13}, std::pair{13, 13}, std::pair{2, 2}, std::pair{13, 2}})
    check_close(phong.image.at(x, y), path.image.at(x, y), 1e-6f);
  // Gouraud: the four corners (st 0 or 1, scaled by 2: all even squares) are lit with a = 0.25, and
  // their colours interpolated: the checker finer than the mesh is not seen (the course's Gouraud).
  st.local.shading = LocalShading::kGouraud;
  const RenderResult g = render(*scene, st);
  for (auto [x, y] : {std::pair{2, 13}, std::pair{13, 13}, std::pair{2, 2}, std::pair{8, 8}})
    check_close(g.image.at(x, y), Color(0.25f * 2.f / kPi), 1e-6f);
}

TEST_CASE("a rotated sphere's texture coordinates turn with it", "[texture]") {
  auto st_at = [](const std::string& transform) {
    auto s = load_scene_from_string(
        R"({"camera": {"position": [0,0,5], "look_at": [0,0,0], "resolution": [8,8]},
            "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1)" + transform + R"(}]})",
        "test-scene.json");
    SurfaceHit hit;
    REQUIRE(intersect(*s, Ray{Vec3(0.f, -3.f, 0.f), Vec3(0, 1, 0), kInf}, hit));  // hits (0, -1, 0)
    return hit_st(*s, hit);
  };
  const Vec2 plain = st_at("");
  CHECK(std::fabs(plain.x - 0.75f) < 1e-5f);  // phi = 3pi/2 about the world z
  CHECK(std::fabs(plain.y - 0.5f) < 1e-5f);   // the equator
  // 90 degrees about x takes the sphere's +z pole to world -y: the hit is its pole, t = 1.
  const Vec2 turned = st_at(R"(, "transform": {"rotate": {"axis": [1,0,0], "angle": 90}})");
  CHECK(std::fabs(turned.y - 1.f) < 1e-5f);
}
