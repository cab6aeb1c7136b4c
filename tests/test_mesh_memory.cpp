// Big meshes in little memory (issue 18): `rendeq render` of a generated 200k-triangle OBJ peaks below a
// bound in bytes per triangle above the same render of a one-triangle OBJ, and the stats JSON reports
// the scene's memory. The bound is one the loader before issue 18 fails (docs/speed.md, "Big meshes").
#include <catch2/catch.hpp>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include "cli_support.hpp"
#include "uv_sphere.hpp"
#include "rendeq/integrators/render.hpp"
#include "rendeq/scene/loader.hpp"

extern char** environ;

namespace {

// A UV sphere of 2 * slices * (stacks - 1) triangles with per-vertex normals (as scripts/bench_mesh.py).
std::string sphere_obj(int slices, int stacks) {
  std::string s;
  char line[96];
  auto vert = [&](double x, double y, double z) {
    std::snprintf(line, sizeof line, "v %.7f %.7f %.7f\n", x, y, z), s += line;
    std::snprintf(line, sizeof line, "vn %.7f %.7f %.7f\n", x, y, z), s += line;
  };
  rendeq::test::uv_sphere(slices, stacks, vert, [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    std::snprintf(line, sizeof line, "f %u//%u %u//%u %u//%u\n", a + 1, a + 1, b + 1, b + 1, c + 1, c + 1), s += line;
  });
  return s;
}

// Peak resident bytes of `rendeq render` of the scene (its own wait4 figure, not the test's).
long peak_rss(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid;
  REQUIRE(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) == 0);
  int status = 0;
  struct rusage ru;
  REQUIRE(wait4(pid, &status, 0, &ru) == pid);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  return ru.ru_maxrss * 1024L;
}

}  // namespace

TEST_CASE("a 200k-triangle OBJ loads in fewer than 200 bytes per triangle at the peak", "[mesh][memory]") {
  rendeq::testing::TempDir t("mesh-memory");
  const int slices = 316, stacks = 317;
  const long tris = 2L * slices * (stacks - 1);  // 199,712
  t.write("big.obj", sphere_obj(slices, stacks));
  t.write("one.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  auto render = [&](const std::string& obj) {
    const std::string scene = t.write(obj + ".json", R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0],
      "resolution": [8, 8]}, "shapes": [{"type": "mesh", "file": ")" + obj + R"("}],
      "lights": [{"type": "environment", "radiance": [1, 1, 1]}]})");
    return peak_rss({RENDEQ_BINARY, "render", scene, "-q", "--spp", "1", "--threads", "2", "-o", t.path(obj + ".exr"),
                     "--stats", t.path(obj + ".stats.json")});
  };
  const long base = render("one.obj"), big = render("big.obj");
  const double per_tri = double(big - base) / double(tris);
  // Measured (docs/speed.md, "Big meshes"): the loader before issue 18 took 362 B/triangle here (the
  // whole text held while tinyobjloader parsed it, split into strings line by line, a std::map of the
  // vertices, the buffers copied into Embree); now 111-130. The bound sits between them.
  INFO("peak " << big << " B, one-triangle render " << base << " B: " << per_tri << " B/triangle");
  CHECK(per_tri < 200.0);

  const auto js = nlohmann::json::parse(rendeq::testing::read_text(t.path("big.obj.stats.json")));
  const auto& sc = js.at("scene_load");
  CHECK(sc.at("triangles").get<long>() == tris);
  CHECK(sc.at("bvh_quality") == "high");
  const auto& mem = sc.at("memory");
  // positions, normals, indices, face normals, materials and lights: at least 40 bytes per triangle
  CHECK(mem.at("geometry_bytes").get<double>() >= 40.0 * double(tris));
  CHECK(mem.at("embree_bytes").get<double>() > 10.0 * double(tris));  // a BVH over the triangles
  CHECK(mem.at("embree_peak_bytes").get<double>() >= mem.at("embree_bytes").get<double>());
  CHECK(mem.at("film_bytes").get<long>() == 8 * 8 * 144);
}

TEST_CASE("BVH options: the same image at every build quality and layout, the compact one in less memory", "[mesh]") {
  rendeq::testing::TempDir t("bvh-options");
  t.write("s.obj", sphere_obj(40, 40));
  auto load = [&](const std::string& opts) {
    return rendeq::load_scene_from_string(R"({"camera": {"position": [0, 0.5, 3], "look_at": [0, 0, 0],
      "resolution": [24, 24]}, "shapes": [{"type": "mesh", "file": "s.obj"}, {"type": "quad", "vertices":
      [[-2, -1, -2], [-2, -1, 2], [2, -1, 2], [2, -1, -2]]}], "lights": [{"type": "point", "position": [1, 3, 2],
      "intensity": [10, 10, 10]}])" + opts + "}",
                                          t.path("s.json"));
  };
  rendeq::RenderSettings st;
  st.spp = 4;
  st.seed = 7;
  const auto ref = load("");
  const rendeq::Image img = rendeq::render(*ref, st).image;
  CHECK(ref->cost.triangles == 2 * 40 * 39 + 2);
  for (const std::string opts : {R"(, "bvh_quality": "low")", R"(, "bvh_quality": "medium")", R"(, "compact_bvh": true)",
                                 R"(, "bvh_quality": "low", "compact_bvh": true)"}) {
    INFO(opts);
    const auto s = load(opts);
    const rendeq::Image other = rendeq::render(*s, st).image;
    REQUIRE(other.width == img.width);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < img.px.size(); ++i) differ += !(other.px[i] == img.px[i]);
    CHECK(differ == 0);
    if (s->bvh.compact) CHECK(s->cost.embree_bytes < ref->cost.embree_bytes);
  }
  try {
    load(R"(, "bvh_quality": "best")");
    FAIL("no error");
  } catch (const rendeq::SceneError& e) {
    CHECK(std::string(e.what()) == t.path("s.json") +
                                       ": /bvh_quality: unknown BVH quality 'best'; the types: low, medium, high");
  }
}
