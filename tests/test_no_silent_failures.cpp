// No silent failures (issue 13; docs/robustness.md, "Warnings" and "Errors and exit codes"): output names
// that do not match their format are refused, a scene no light can reach the camera from warns (stderr
// and the stats JSON), ignored MTL lines warn with file:line, CLI mistakes get a suggestion, plan
// decisions have no trailing spaces, and brdf-test --histograms all writes every histogram. Everything
// happens inside a temporary directory.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include "rendeq/scene/loader.hpp"
#include "rendeq/scene/warnings.hpp"

#include "cli_support.hpp"

using namespace rendeq;
using namespace rendeq::testing;
namespace fs = std::filesystem;

namespace {

const std::string kBin = RENDEQ_BINARY;

// A lit sphere; LIGHTS replaced by the test.
std::string scene_with(const std::string& shapes_and_lights) {
  return R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]}, )" + shapes_and_lights +
         "}";
}
const std::string kLit = scene_with(R"("shapes": [{"type": "sphere"}],
  "lights": [{"type": "point", "position": [2, 4, 2], "intensity": [20, 20, 20]}])");

struct Run {
  int rc;
  std::string out;  // stdout and stderr
  bool has(const std::string& part) const { return out.find(part) != std::string::npos; }
};
Run run_in(const TempDir& t, const std::string& args) {
  std::string out;
  int rc = run_command("cd '" + t.dir.string() + "' && " + kBin + " " + args, &out);
  return {rc, out};
}

void expect_refused(const Run& r, const std::string& part) {
  INFO("output: " << r.out);
  CHECK(r.rc == 2);
  CHECK(r.has(part));
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(read_text(path)); }

}  // namespace

TEST_CASE("silent: an output whose name is not its format is refused before anything is written", "[silent]") {
  TempDir t("silent-names");
  t.write("s.json", kLit);
  expect_refused(run_in(t, "render s.json --spp 1 -q -o out.png"),
                 "out.png: -o writes an OpenEXR image (linear HDR), but the name ends in .png: name it out.exr "
                 "(and add --png out.png for a tonemapped preview)");
  expect_refused(run_in(t, "render s.json --spp 1 -q -o out"), "out: -o writes an OpenEXR image (linear HDR), but the "
                                                                "name has no extension: name it out.exr");
  expect_refused(run_in(t, "render s.json --spp 1 -q -o o.exr --png p.exr"),
                 "p.exr: --png writes a PNG image (8-bit sRGB), but the name ends in .exr: name it p.png");
  // --png naming the -o file is refused as the same file (docs/rendering.md, "Outputs are never lost").
  expect_refused(run_in(t, "render s.json --spp 1 -q -o o.exr --png o.exr"), "names the same file as the output o.exr");
  // A symlink is judged by the file it writes too.
  fs::create_symlink("pic.png", t.dir / "link.exr");
  expect_refused(run_in(t, "render s.json --spp 1 -q -o link.exr"), "link.exr: is a symlink to ");
  expect_refused(run_in(t, "compare s.json s.json --heatmap h.exr"), "h.exr: --heatmap writes a PNG image");
  CHECK(t.files() == std::vector<std::string>{"link.exr", "s.json"});
  // Any case of the extension is fine.
  Run ok = run_in(t, "render s.json --spp 1 -q -o O.EXR --png P.Png");
  INFO(ok.out);
  CHECK(ok.rc == 0);
  CHECK(read_text(t.path("P.Png")).rfind("\x89PNG", 0) == 0);
}

TEST_CASE("silent: a scene no light can reach the camera from warns on stderr and in the stats", "[silent]") {
  TempDir t("silent-dark");
  // The quad's front (counter-clockwise side) faces +y: away from the sphere below and the camera.
  const std::string up = R"([[-1,2,-1], [-1,2,1], [1,2,1], [1,2,-1]])";
  const std::string down = R"([[-1,2,-1], [1,2,-1], [1,2,1], [-1,2,1]])";
  auto quad = [](const std::string& v, const std::string& extra) {
    return R"("shapes": [{"type": "sphere"}, {"type": "quad", "vertices": )" + v +
           R"(, "emission": {"radiance": 5)" + extra + "}}]";
  };
  struct Case {
    std::string name, scene, warning;  // warning "": none
  };
  const std::vector<Case> cases{
      {"none", scene_with(R"("shapes": [{"type": "sphere"}])"), "the scene has no lights"},
      {"zero", scene_with(R"("shapes": [{"type": "sphere"}], "lights": [{"type": "point", "position": [0, 3, 0],
         "intensity": 0}])"), "every light of the scene has zero emission"},
      {"away", scene_with(quad(up, "")), "the area light faces away from the camera and from all geometry"},
      {"black", scene_with(R"("materials": {"k": {"type": "lambert", "albedo": 0}},
         "shapes": [{"type": "sphere", "material": "k"}],
         "lights": [{"type": "point", "position": [0, 3, 0], "intensity": 10}])"),
       "no surface reflects light, and point and directional lights are not seen directly"},
      {"toward", scene_with(quad(down, "")), ""},
      {"two-sided", scene_with(quad(up, ", \"two_sided\": true")), ""},
      {"lit", kLit, ""}};
  for (const Case& c : cases) {
    INFO(c.name);
    t.write(c.name + ".json", c.scene);
    Run r = run_in(t, "render " + c.name + ".json --spp 2 -q -o " + c.name + ".exr --stats " + c.name + ".stats.json");
    INFO(r.out);
    REQUIRE(r.rc == 0);
    const auto js = read_json(t.path(c.name + ".stats.json"));
    REQUIRE(js["warnings"].is_array());
    if (c.warning.empty()) {
      CHECK(js["warnings"].empty());
      CHECK(!r.has("warning"));
      continue;
    }
    REQUIRE(js["warnings"].size() == 1);
    const std::string w = js["warnings"][0];
    CHECK(w.rfind(c.name + ".json: " + c.warning, 0) == 0);
    CHECK(w.find("no light can reach the camera, the image is black") != std::string::npos);
    CHECK(r.has("rendeq: warning: " + w));
    CHECK(js["estimated_relative_rmse"] == 0.0);
  }
}

TEST_CASE("silent: a black image the scene does not explain warns after the render", "[silent]") {
  TempDir t("silent-boxed");
  // A point light inside a closed box, the camera outside: only the render can tell.
  t.write("boxed.json", scene_with(R"("shapes": [{"type": "box"}],
    "lights": [{"type": "point", "position": [0, 0, 0], "intensity": 10}])"));
  Run r = run_in(t, "render boxed.json --spp 2 -q -o b.exr --stats b.json");
  INFO(r.out);
  REQUIRE(r.rc == 0);
  CHECK(r.has("rendeq: warning: boxed.json: the image is black (every pixel is 0)"));
  const auto js = read_json(t.path("b.json"));
  REQUIRE(js["warnings"].size() == 1);
  CHECK(js["warnings"][0].get<std::string>().find("the image is black") != std::string::npos);
}

namespace {
// A one-triangle OBJ with material `use` from m.mtl holding `mtl`; the scene around it.
void write_mesh(const TempDir& t, const std::string& mtl, const std::string& use = "red",
                const std::string& shape_extra = "") {
  t.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl " + use + "\nf 1 2 3\n");
  t.write("m.mtl", mtl);
  t.write("s.json", R"({"camera": {"position": [0.3, 0.3, 3], "look_at": [0.3, 0.3, 0], "resolution": [8, 8]},
    "shapes": [{"type": "mesh", "file": "m.obj")" + shape_extra + R"(}],
    "lights": [{"type": "point", "position": [0, 0, 4], "intensity": [20, 20, 20]}]})");
}
std::unique_ptr<Scene> load(const TempDir& t) {
  LoadOptions lo;
  lo.commit = false;
  return load_scene(t.path("s.json"), lo);
}
std::string load_error(const TempDir& t) {
  try {
    load(t);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}
std::string joined(const std::vector<std::string>& ws) {
  std::string s;
  for (const auto& w : ws) s += w + "\n";
  return s;
}
}  // namespace

TEST_CASE("silent: MTL lines that are not rendered as written warn with file and line", "[silent]") {
  TempDir t("silent-mtl");
  write_mesh(t, "newmtl red\nKa 0 0 0\nKd 0.5 0.1 0.1\nmap_Ka tex.png\nd 0.5\nillum 4\nKx 1\n"
                "newmtl blue\nKa 0.2 0.2 0.2\nKd 0 0 1\nmap_Ka b.png\nd 1\nillum 2\nNi 1.45\n");
  auto scene = load(t);
  const std::string m = t.path("m.mtl"), w = joined(scene->warnings);
  INFO(w);
  CHECK(w.find(m + ":4: 'map_Ka' is ignored: rendeq reads map_Kd, map_Ks, map_Ns and map_d only (the constant Ka is used) (and on 1 more line)") !=
        std::string::npos);
  // d 0.5 and illum 4 make red glass (a dielectric): what glass does not render warns, illum 4 does not.
  CHECK(w.find(m + ":5: 'd 0.5' makes the material glass (a dielectric): its partial opacity is not rendered") != std::string::npos);
  CHECK(w.find(m + ":3: 'Kd' is ignored: a dielectric has no colour (clear glass)") != std::string::npos);
  CHECK(w.find(m + ":1: glass of ior 1 (no 'Ni': the MTL default 1) is index-matched") != std::string::npos);
  CHECK(w.find("illum 4") == std::string::npos);
  CHECK(w.find(m + ":7: unknown MTL key 'Kx' is ignored (did you mean 'Ka'?)") != std::string::npos);
  CHECK(w.find(m + ":9: 'Ka' is ignored") != std::string::npos);
  // Default values lose nothing: Ka 0, d 1, illum 2, Ni (used only by refraction) do not warn.
  CHECK(scene->warnings.size() == 6);
  // The render prints them; the stats have them.
  Run r = run_in(t, "render s.json --spp 1 -q -o o.exr --stats o.json");
  INFO(r.out);
  REQUIRE(r.rc == 0);
  CHECK(r.has("rendeq: warning: m.mtl:5: 'd 0.5' makes the material glass"));
  // and a seventh after the render: the one triangle is glass of ior 1, invisible, so the image is black.
  CHECK(read_json(t.path("o.json"))["warnings"].size() == 7);
  // A material on the shape overrides the MTL: its lines do not matter, nothing to say.
  write_mesh(t, "newmtl red\nmap_Kd tex.png\n", "red", R"(, "material": {"type": "lambert", "albedo": 0.5})");
  CHECK(load(t)->warnings.empty());
}

TEST_CASE("silent: an MTL selects its BRDF with rendeq_brdf, illum maps to mirror", "[silent]") {
  TempDir t("silent-mtl-brdf");
  auto bsdf_of = [&](const std::string& mtl) {
    write_mesh(t, mtl);
    auto scene = load(t);
    for (const Material& m : scene->materials)
      if (m.name == "red") return std::pair(m.bsdf.index(), joined(scene->warnings));
    return std::pair(std::size_t(99), std::string());
  };
  auto index_of = [](const char* name) {
    std::size_t i = 0, found = 99;
    for_each_bsdf_type([&]<class B>() {
      if (B::kName == name) found = i;
      ++i;
    });
    return found;
  };
  CHECK(bsdf_of("newmtl red\nKd 0.5\nKs 0.3\nNs 40\n").first == index_of("phong"));
  CHECK(bsdf_of("newmtl red\nKd 0.5\n").first == index_of("lambert"));
  CHECK(bsdf_of("newmtl red\nKd 0.5\nKs 0.3\nNs 40\nrendeq_brdf blinn_phong\n").first == index_of("blinn_phong"));
  CHECK(bsdf_of("newmtl red\nKs 0.9\nillum 3\n").first == index_of("mirror"));
  // rendeq_brdf overrides illum: no warning that illum 7 became a mirror.
  auto [idx, w] = bsdf_of("newmtl red\nKd 0.5\nKs 0.3\nillum 7\nrendeq_brdf blinn_phong\n");
  CHECK(idx == index_of("blinn_phong"));
  CHECK(w.empty());
  // illum 7 (refraction and Fresnel reflection) is glass (tests/test_mtl_glass.cpp); its Ks is not rendered.
  auto [glass, wg] = bsdf_of("newmtl red\nKs 0.9\nillum 7\n");
  CHECK(glass == index_of("dielectric"));
  CHECK(wg.find(":2: 'Ks' is ignored: a dielectric has no colour") != std::string::npos);
  write_mesh(t, "newmtl red\nrendeq_brdf blin_phong\n");
  CHECK(load_error(t) == t.path("m.mtl") + ":2: 'rendeq_brdf' must be one of lambert, phong, blinn_phong, mirror, ggx, "
                                           "dielectric, got 'blin_phong' (did you mean 'blinn_phong'?)");
}

TEST_CASE("silent: an MTL metal of the PBR extension (Pm, Pr) is a GGX conductor, what is not rendered warns", "[silent]") {
  TempDir t("silent-mtl-pbr");
  auto red = [&](const std::string& mtl) {
    write_mesh(t, mtl);
    auto scene = load(t);
    for (const Material& m : scene->materials)
      if (m.name == "red") return std::pair(m.bsdf, joined(scene->warnings));
    FAIL("no material red");
    return std::pair(scene->materials.at(0).bsdf, std::string());
  };
  // Pm 1: ggx, reflectance Kd (the base colour), alpha = Pr^2 [Burley 2012]; no warning.
  auto [metal, w] = red("newmtl red\nKd 0.9 0.6 0.5\nKs 0.04\nPr 0.5\nPm 1\n");
  REQUIRE(std::holds_alternative<Ggx>(metal));
  CHECK(std::get<Ggx>(metal).alpha_x == 0.25f);
  CHECK(std::get<Ggx>(metal).f0 == Color(0.9f, 0.6f, 0.5f));
  CHECK(w.empty());
  // Pr 0: the smallest roughness, not a division by zero.
  CHECK(std::get<Ggx>(red("newmtl red\nKd 0.9\nPm 1\n").first).alpha_x == 1e-3f);
  // Pm between 0 and 1 is taken as a metal, and says so with its line.
  auto [half, wh] = red("newmtl red\nKd 0.9\nPr 0.3\nPm 0.5\n");
  CHECK(std::holds_alternative<Ggx>(half));
  CHECK(wh.find(t.path("m.mtl") + ":4: 'Pm 0.5' is taken as 1") != std::string::npos);
  // Pr without Pm is not rendered (a plastic stays phong): the warning names the material.
  auto [plastic, wp] = red("newmtl red\nKd 0.5\nKs 0.3\nNs 40\nPr 0.3\n");
  CHECK(std::holds_alternative<Phong>(plastic));
  CHECK(wp.find("material 'red': 'Pr' is ignored: only a metal (Pm > 0) or glass maps to a rough BRDF (ggx, dielectric); this one is phong") !=
        std::string::npos);
  // rendeq_brdf overrides Pm.
  CHECK(std::holds_alternative<Lambert>(red("newmtl red\nKd 0.5\nPm 1\nrendeq_brdf lambert\n").first));
  // The other PBR keys still warn.
  CHECK(red("newmtl red\nKd 0.9\nPm 1\nPs 0.2\n").second.find("'Ps' is ignored") != std::string::npos);
}

TEST_CASE("silent: a usemtl of a material no MTL defines names the OBJ line and the MTL file", "[silent]") {
  TempDir t("silent-usemtl");
  write_mesh(t, "newmtl red\nKd 0.5\nnewmtl green\nKd 0.2\n", "rde");
  CHECK(load_error(t) == t.path("m.obj") + ":5: usemtl 'rde': no such material in " + t.path("m.mtl") +
                             " (did you mean 'red'?)");
  write_mesh(t, "newmtl red\nKd 0.5\nnewmtl green\nKd 0.2\n", "blue");
  CHECK(load_error(t) == t.path("m.obj") + ":5: usemtl 'blue': no such material in " + t.path("m.mtl") +
                             " (the materials: red, green)");
  // Through the CLI: one line, exit code 2, nothing written.
  Run r = run_in(t, "render s.json --spp 1 -q -o o.exr");
  CHECK(r.rc == 2);
  CHECK(r.has("rendeq: m.obj:5: usemtl 'blue': no such material in m.mtl"));
  CHECK(!fs::exists(t.dir / "o.exr"));
}

TEST_CASE("silent: CLI mistakes say what is wrong and what was meant", "[silent]") {
  TempDir t("silent-cli");
  t.write("s.json", kLit);
  expect_refused(run_in(t, "render s.json --spp many"), "--spp: 'many' is not an integer");
  expect_refused(run_in(t, "render s.json --spp 2.5"), "--spp: '2.5' is not an integer");
  expect_refused(run_in(t, "brdf-test --samples 1e5"), "--samples: '1e5' is not an integer");
  expect_refused(run_in(t, "render s.json --max-depth x"), "--max-depth: 'x' is not an integer");
  expect_refused(run_in(t, "render s.json --sp 4"), "rendeq: render: unknown option '--sp' (did you mean '--spp'?)");
  expect_refused(run_in(t, "render s.json --threadz=2"), "unknown option '--threadz' (did you mean '--threads'?)");
  expect_refused(run_in(t, "rendr s.json"), "rendeq: unknown command 'rendr' (did you mean 'render'?); the commands: "
                                            "render, converge, ladder, merge, compare, brdf-test");
  expect_refused(run_in(t, "brdftest"), "unknown command 'brdftest' (did you mean 'brdf-test'?)");
  expect_refused(run_in(t, "render missing.json"),
                 "rendeq: missing.json: cannot open the scene file: it does not exist (No such file or directory)");
  t.write("glass.json", scene_with(R"("materials": {"g": {"type": "glass"}}, "shapes": [{"type": "sphere", "material": "g"}])"));
  expect_refused(run_in(t, "render glass.json"),
                 "/materials/g/type: unknown material type 'glass'; the types: lambert, phong, blinn_phong, mirror");
  expect_refused(run_in(t, "brdf-test --brdf glass"), "unknown material type 'glass'; the types: lambert, phong");
  // --spp -1 still says the range.
  expect_refused(run_in(t, "render s.json --spp -1"), "--spp: Value -1 not in range");
  CHECK(t.files() == std::vector<std::string>{"glass.json", "s.json"});
}

TEST_CASE("silent: --help shows the defaults", "[silent]") {
  TempDir t("silent-help");
  Run r = run_in(t, "render --help");
  INFO(r.out);
  CHECK(r.rc == 0);
  for (const char* part : {"-o,--output TEXT=out.exr", "INT in [1 - 16777216]=16", "--seed TEXT=0",
                           "--sampler TEXT:{sobol,independent}=sobol", "--max-depth INT:INT in [-1 - 1048576]=-1"})
    CHECK(r.has(part));
  Run b = run_in(t, "brdf-test --help");
  CHECK(b.has("--seed TEXT=1"));
  CHECK(b.has("--histograms TEXT:{failed,all,none}=failed"));
  CHECK(!b.has("=[]"));  // an empty list has no default to show
}

TEST_CASE("silent: the effect plan's decisions have no trailing spaces", "[silent]") {
  TempDir t("silent-explain");
  const std::string src = RENDEQ_SOURCE_DIR;
  Run r = run_in(t, "render " + src + "/scenes/cornell-box-spheres.json --resolution 4x4 --spp 1 -q --explain "
                     "-o o.exr --stats o.json");
  REQUIRE(r.rc == 0);
  std::istringstream lines(r.out);
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    INFO(line);
    CHECK((line.empty() || line.back() != ' '));
  }
  CHECK(n > 5);
  CHECK(r.has("  lights: area  (light types"));
  for (const auto& rule : read_json(t.path("o.json"))["effect_plan"]["rules"]) {
    const std::string d = rule["decision"];
    INFO(d);
    CHECK((!d.empty() && d.back() != ' ' && d.front() != ' '));
  }
}

TEST_CASE("silent: brdf-test --histograms all writes the histograms of passing cases too", "[silent]") {
  TempDir t("silent-histograms");
  fs::create_directories(t.dir / "h");
  const std::string base = "brdf-test --brdf lambert --samples 20000 --theta 30 -q --png-dir h";
  Run failed_only = run_in(t, base);
  REQUIRE(failed_only.rc == 0);  // every case passes: no histogram by default
  CHECK(fs::is_empty(t.dir / "h"));
  Run all = run_in(t, base + " --histograms all --json r.json");
  INFO(all.out);
  REQUIRE(all.rc == 0);
  std::size_t pngs = 0;
  for (auto& e : fs::directory_iterator(t.dir / "h")) {
    CHECK(read_text(e.path().string()).rfind("\x89PNG", 0) == 0);
    ++pngs;
  }
  const auto js = read_json(t.path("r.json"));
  CHECK(pngs == 3);  // the three parameter sets of the Lambert grid at one angle
  std::size_t named = 0;
  for (const auto& c : js["cases"]) named += c.contains("png");
  CHECK(named == pngs);
  // A directory that does not exist is refused before any test runs.
  expect_refused(run_in(t, "brdf-test --brdf lambert --samples 20000 --theta 30 -q --histograms all --png-dir nowhere"),
                 "nowhere/brdf-test.png: cannot write here");
  // 1000 samples are too few for the chi-square test: failures, but --histograms none writes none.
  run_in(t, "brdf-test --brdf lambert --samples 1000 --theta 30 -q --png-dir h --histograms none");
  CHECK(pngs == std::size_t(std::distance(fs::directory_iterator(t.dir / "h"), fs::directory_iterator())));
}
