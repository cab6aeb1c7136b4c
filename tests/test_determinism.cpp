#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include "rendeq/io/output.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;

TEST_CASE("same seed, 1 vs 2 threads: bit-identical pixels", "[determinism][render]") {
  auto scene = load_scene(source_path("scenes/cornell-box-spheres.json"), {std::make_pair(48, 48)});
  RenderSettings st;
  st.sampler = GENERATE(SamplerKind::kSobol, SamplerKind::kIndependent);
  INFO("sampler " << sampler_name(st.sampler));
  st.spp = 8;
  st.seed = 42;
  st.threads = 1;
  RenderResult a = render(*scene, st);
  st.threads = 2;
  RenderResult b = render(*scene, st);
  REQUIRE(a.image.px.size() == b.image.px.size());
  CHECK(std::memcmp(a.image.px.data(), b.image.px.data(), a.image.px.size() * sizeof(Color)) == 0);
  CHECK(std::memcmp(a.variance.px.data(), b.variance.px.data(), a.variance.px.size() * sizeof(Color)) == 0);
  // The same samples in passes of uneven size (a time budget's schedule) give the same bits.
  RenderSettings p1 = st, p2 = st;
  p1.spp = 3;
  p2.sample_begin = 3, p2.spp = 5;
  Film split = render(*scene, p1).film;
  split.add_sums(render(*scene, p2).film);
  Image m = split.mean(8);
  CHECK(std::memcmp(a.image.px.data(), m.px.data(), m.px.size() * sizeof(Color)) == 0);
  // A different seed gives a different image (the seed is really used).
  st.seed = 43;
  RenderResult c = render(*scene, st);
  CHECK(std::memcmp(a.image.px.data(), c.image.px.data(), a.image.px.size() * sizeof(Color)) != 0);
}

TEST_CASE("EXR round trip: write, read back, equal, with metadata", "[io]") {
  Image img(7, 5), var(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) {
      img.at(x, y) = Color(x * 0.25f, y * 1e-3f, 1e6f + x);
      var.at(x, y) = Color(1e-8f * (x + y));
    }
  auto dir = rendeq::test::test_temp_path("rendeq-test-exr");
  std::filesystem::create_directories(dir);
  std::string path = (dir / "rt.exr").string();
  write_exr(path, {{"", &img}, {"variance.", &var}}, {{"rendeq:spp", "12"}});
  std::map<std::string, std::string> attrs;
  Image back = read_exr(path, "", &attrs);
  Image vback = read_exr(path, "variance.");
  REQUIRE(back.width == 7);
  REQUIRE(back.height == 5);
  CHECK(std::memcmp(back.px.data(), img.px.data(), img.px.size() * sizeof(Color)) == 0);
  CHECK(std::memcmp(vback.px.data(), var.px.data(), var.px.size() * sizeof(Color)) == 0);
  CHECK(attrs["rendeq:spp"] == "12");
  // Pixel (0,0) is the top-left: row 0 of the file is the image's first row.
  CHECK(back.at(6, 0).z == 1e6f + 6);
  CHECK_THROWS_AS(read_exr((dir / "missing.exr").string()), IoError);
}

TEST_CASE("scene loader errors name the file, the place and the problem", "[loader]") {
  try {
    load_scene_from_string("{\n  \"camera\": {\"position\": [0,0,0],,}\n}", "bad.json");
    FAIL("no error");
  } catch (const SceneError& e) {
    CHECK_THAT(e.what(), Catch::StartsWith("bad.json:2:"));
  }
  try {
    load_scene_from_string(R"({"camera": {"position": [0,0,1], "look_at": [0,0,0], "fvo": 30}})", "k.json");
    FAIL("no error");
  } catch (const SceneError& e) {
    CHECK_THAT(e.what(), Catch::Contains("k.json: /camera/fvo: unknown key 'fvo'") && Catch::Contains("'fov'"));
  }
  CHECK_THROWS_WITH(load_scene("/nonexistent/scene.json"), Catch::Contains("/nonexistent/scene.json"));
}
