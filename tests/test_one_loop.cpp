// The local models are a kernel of the one render loop (render.cpp): they get its passes, sample
// ranges and merges, time budget, target error and thread-count independence.
#include <catch2/catch.hpp>
#include <cstring>
#include "cli_support.hpp"
#include "rendeq/integrators/local.hpp"
#include "rendeq/io/output.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {
RenderSettings local_settings(LocalShading shading) {
  RenderSettings st;
  st.integrator = IntegratorKind::kLocal;
  st.local.shading = shading;
  st.seed = 9;
  return st;
}
bool same(const Image& a, const Image& b) {
  return a.px.size() == b.px.size() && std::memcmp(a.px.data(), b.px.data(), a.px.size() * sizeof(Color)) == 0;
}
}  // namespace

TEST_CASE("local models in the render loop: sample ranges merge bit for bit, any thread count", "[local][render]") {
  auto scene = load_scene(source_path("scenes/cornell-box-spheres.json"), {std::make_pair(40, 40)});
  for (LocalShading sh : {LocalShading::kFlat, LocalShading::kGouraud, LocalShading::kPhong}) {
    RenderSettings st = local_settings(sh);
    st.spp = 8;
    st.threads = 1;
    RenderResult one = render(*scene, st);
    st.threads = 2;
    RenderResult two = render(*scene, st);
    CHECK(same(one.image, two.image));
    CHECK(same(one.variance, two.variance));
    RenderSettings a = st, b = st;
    a.spp = 3;
    b.sample_begin = 3, b.spp = 5;
    Film f = render(*scene, a).film;
    f.add_sums(render(*scene, b).film);
    CHECK(same(one.image, f.mean(8)));
    // render_local() is the same loop.
    CHECK(same(one.image, render_local(*scene, st, st.local).image));
    CHECK(one.stats.paths == 40u * 40u * 8u);
  }
}

TEST_CASE("local models in the render loop: a target error and a time budget stop the render", "[local][render]") {
  auto scene = load_scene(source_path("scenes/cornell-box.json"), {std::make_pair(32, 32)});
  RenderSettings st = local_settings(LocalShading::kPhong);
  st.spp = 0;
  st.target_error = 0.02;
  RenderResult r = render(*scene, st);
  CHECK(r.stats.stop_reason == "target-error");
  CHECK(r.stats.estimated_rel_error <= 0.02);
  CHECK(r.stats.spp > 1);
  st.target_error = 0;
  st.time_budget = 0.3;
  r = render(*scene, st);
  CHECK(r.stats.stop_reason == "time");
  CHECK(r.stats.spp >= 1);
}

TEST_CASE("local partials: merged when the settings agree, refused when the shading differs", "[local][cli]") {
  rendeq::testing::TempDir t("one-loop");
  const std::string cd = "cd '" + t.dir.string() + "' && ", bin = RENDEQ_BINARY;
  const std::string r = bin + " render '" + source_path("scenes/cornell-box.json") +
                        "' -q --integrator local --resolution 16x16 ";
  std::string out;
  REQUIRE(rendeq::testing::run_command(cd + r + "--spp 4 -o full.exr", &out) == 0);
  REQUIRE(rendeq::testing::run_command(cd + r + "--samples 0:1 -o a.exr", &out) == 0);
  REQUIRE(rendeq::testing::run_command(cd + r + "--samples 1:4 -o b.exr", &out) == 0);
  REQUIRE(rendeq::testing::run_command(cd + bin + " merge a.exr b.exr -o m.exr", &out) == 0);
  CHECK(same(read_exr(t.path("m.exr")), read_exr(t.path("full.exr"))));
  REQUIRE(rendeq::testing::run_command(cd + r + "--shading flat --samples 1:4 -o c.exr", &out) == 0);
  CHECK(rendeq::testing::run_command(cd + bin + " merge a.exr c.exr -o n.exr", &out) != 0);
  CHECK(out.find("different settings") != std::string::npos);
}
