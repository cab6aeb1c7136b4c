// MTL glass (docs/scene-format.md, "OBJ and MTL"): a transparent MTL material (d < 1, Tr > 0, illum
// 4, 6 or 7) is a dielectric of ior Ni and roughness Pr^2; what of it is not rendered warns with the MTL
// line, on stderr and in the stats; an OBJ+MTL glass renders bit for bit as the JSON dielectric.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include "cli_support.hpp"
#include "rendeq/bsdf/list.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::testing;

namespace {

// A box of two triangles per face as an OBJ (outward faces: a closed glass solid) with material `use`
// from g.mtl holding `mtl`, in front of a bright environment; `material` overrides the MTL.
void write_glass(const TempDir& t, const std::string& mtl, const std::string& material = "") {
  std::string obj = "mtllib g.mtl\n";
  for (int i = 0; i < 8; ++i)
    obj += "v " + std::to_string(i & 1 ? 0.5 : -0.5) + " " + std::to_string(i & 2 ? 0.5 : -0.5) + " " +
           std::to_string(i & 4 ? 0.5 : -0.5) + "\n";
  obj += "usemtl glass\n";
  // Faces counter-clockwise seen from outside.
  for (const char* f : {"1 3 4 2", "5 6 8 7", "1 2 6 5", "3 7 8 4", "1 5 7 3", "2 4 8 6"}) {
    int a, b, c, d;
    std::sscanf(f, "%d %d %d %d", &a, &b, &c, &d);
    obj += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\nf " + std::to_string(a) + " " +
           std::to_string(c) + " " + std::to_string(d) + "\n";
  }
  t.write("g.obj", obj);
  t.write("g.mtl", mtl);
  t.write("s.json", R"({"camera": {"position": [1.2, 0.9, 2.5], "look_at": [0, 0, 0], "resolution": [24, 24]},
    "shapes": [{"type": "mesh", "file": "g.obj")" + (material.empty() ? "" : R"(, "material": )" + material) + R"(},
               {"type": "quad", "vertices": [[-2, -0.5, -2], [-2, -0.5, 2], [2, -0.5, 2], [2, -0.5, -2]], "material": {"type": "lambert", "albedo": 0.5}}],
    "lights": [{"type": "environment", "radiance": [1, 0.8, 0.6]}, {"type": "point", "position": [1, 3, 1], "intensity": 8}]})");
}

std::unique_ptr<Scene> load(const TempDir& t) {
  LoadOptions lo;
  lo.commit = false;
  return load_scene(t.path("s.json"), lo);
}
const Bsdf& glass_of(const Scene& s) {
  for (const Material& m : s.materials)
    if (m.name == "glass") return m.bsdf;
  FAIL("no material 'glass'");
  return s.materials.at(0).bsdf;
}
std::string joined(const std::vector<std::string>& ws) {
  std::string s;
  for (const auto& w : ws) s += w + "\n";
  return s;
}

}  // namespace

TEST_CASE("MTL glass: d < 1, Tr > 0, illum 4, 6, 7 make a dielectric of ior Ni, roughness Pr^2", "[silent][mtl][dielectric]") {
  TempDir t("mtl-glass");
  for (const char* mtl : {"newmtl glass\nNi 1.5\nd 0\n", "newmtl glass\nNi 1.5\nTr 1\n", "newmtl glass\nNi 1.5\nillum 4\n",
                          "newmtl glass\nNi 1.5\nillum 6\n", "newmtl glass\nNi 1.5\nillum 7\n"}) {
    INFO(mtl);
    write_glass(t, mtl);
    auto s = load(t);
    REQUIRE(std::holds_alternative<Dielectric>(glass_of(*s)));
    const Dielectric& d = std::get<Dielectric>(glass_of(*s));
    CHECK(d.eta == 1.5f);
    CHECK(d.alpha == 0.f);
    CHECK(s->warnings.empty());  // nothing of these lines is lost
  }
  write_glass(t, "newmtl glass\nNi 1.33\nd 0\nPr 0.5\n");
  CHECK(std::get<Dielectric>(glass_of(*load(t))).alpha == 0.25f);
  // d wins over Tr (tinyobjloader's rule): d 1 with Tr 0.5 is opaque.
  write_glass(t, "newmtl glass\nKd 0.5\nd 1\nTr 0.5\n");
  CHECK(std::holds_alternative<Lambert>(glass_of(*load(t))));
  // illum 3 and 5 stay mirrors, Pm > 0 a metal (with a warning that its transparency is ignored).
  write_glass(t, "newmtl glass\nKs 0.9\nillum 3\n");
  CHECK(std::holds_alternative<Mirror>(glass_of(*load(t))));
  write_glass(t, "newmtl glass\nKd 0.9\nPm 1\nd 0.5\nillum 4\n");
  auto metal = load(t);
  CHECK(std::holds_alternative<Ggx>(glass_of(*metal)));
  const std::string wm = joined(metal->warnings), m = t.path("g.mtl");
  INFO(wm);
  CHECK(wm.find(m + ":4: 'd 0.5' is ignored: no transparency (the material is rendered opaque: Pm > 0 makes it a ggx metal)") !=
        std::string::npos);
  CHECK(wm.find(m + ":5: illum 4 (transparency) is ignored: the material is not glass") != std::string::npos);
  // rendeq_brdf dielectric chooses glass; rendeq_brdf phong keeps a transparent material opaque, and says so.
  write_glass(t, "newmtl glass\nNi 2.4\nrendeq_brdf dielectric\n");
  CHECK(std::get<Dielectric>(glass_of(*load(t))).eta == 2.4f);
  write_glass(t, "newmtl glass\nKd 0.4\nKs 0.3\nd 0.2\nrendeq_brdf phong\n");
  CHECK(joined(load(t)->warnings).find(":4: 'd 0.2' is ignored: no transparency (the material is rendered opaque: its rendeq_brdf is phong)") !=
        std::string::npos);
  // A bad Ni is the dielectric's error, with the material.
  write_glass(t, "newmtl glass\nNi 0\nd 0\n");
  try {
    load(t);
    FAIL("no error");
  } catch (const SceneError& e) {
    CHECK(std::string(e.what()).find("material 'glass'") != std::string::npos);
    CHECK(std::string(e.what()).find("ior must be > 0") != std::string::npos);
  }
}

TEST_CASE("MTL glass: what it ignores warns with the line, on stderr and in the stats", "[silent][mtl][dielectric]") {
  TempDir t("mtl-glass-warn");
  write_glass(t, "newmtl glass\nKd 0.8 0.8 0.8\nKs 0\nTf 0.9 1 0.9\nd 0.5\nillum 2\n");
  auto s = load(t);
  REQUIRE(std::holds_alternative<Dielectric>(glass_of(*s)));
  const std::string w = joined(s->warnings), m = t.path("g.mtl");
  INFO(w);
  CHECK(w.find(m + ":2: 'Kd' is ignored: a dielectric has no colour (clear glass)") != std::string::npos);
  CHECK(w.find(m + ":4: 'Tf' is ignored: the dielectric has no transmittance tint (clear glass, as Tf 1 1 1)") != std::string::npos);
  CHECK(w.find(m + ":5: 'd 0.5' makes the material glass (a dielectric): its partial opacity is not rendered") != std::string::npos);
  CHECK(w.find(m + ":1: glass of ior 1 (no 'Ni': the MTL default 1) is index-matched") != std::string::npos);
  CHECK(s->warnings.size() == 4);  // Ks 0 and illum 2 lose nothing
  // A white Tf and d 0 lose nothing either.
  write_glass(t, "newmtl glass\nNi 1.5\nTf 1 1 1\nd 0\n");
  CHECK(load(t)->warnings.empty());
  // The render prints them and the stats have them.
  write_glass(t, "newmtl glass\nNi 1.5\nTf 0.5\nd 0\n");
  std::string out;
  const int rc = run_command("cd '" + t.dir.string() + "' && " + std::string(RENDEQ_BINARY) + " render s.json --spp 1 -q -o o.exr --stats o.json", &out);
  INFO(out);
  REQUIRE(rc == 0);
  CHECK(out.find("rendeq: warning: g.mtl:3: 'Tf' is ignored") != std::string::npos);  // the path as the scene names it
  const auto js = nlohmann::json::parse(read_text(t.path("o.json")));
  REQUIRE(js["warnings"].size() == 1);
  CHECK(js["warnings"][0].get<std::string>().find("'Tf' is ignored") != std::string::npos);
}

TEST_CASE("MTL glass renders bit for bit as the JSON dielectric", "[mtl][dielectric][render]") {
  TempDir t("mtl-glass-render");
  RenderSettings st;
  st.spp = 4;
  st.seed = 7;
  for (auto [mtl, json] : {std::pair{"newmtl glass\nNi 1.5\nd 0\n", R"({"type": "dielectric", "ior": 1.5})"},
                           std::pair{"newmtl glass\nNi 1.33\nillum 7\nPr 0.5\n", R"({"type": "dielectric", "ior": 1.33, "roughness": 0.25})"}}) {
    INFO(mtl);
    write_glass(t, mtl);
    auto a = load_scene(t.path("s.json"));
    const Image from_mtl = render(*a, st).image;
    write_glass(t, mtl, json);
    auto b = load_scene(t.path("s.json"));
    const Image from_json = render(*b, st).image;
    CHECK(from_mtl.px == from_json.px);
    // The comparison has teeth: another ior is another image.
    write_glass(t, mtl, R"({"type": "dielectric", "ior": 1.6})");
    auto c = load_scene(t.path("s.json"));
    CHECK(render(*c, st).image.px != from_mtl.px);
  }
}
