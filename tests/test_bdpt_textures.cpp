// bdpt and light tracing read textures (docs/textures.md, "Where textures apply"; docs/bdpt.md, "Tests"):
// their path vertices carry the BRDF at the hit (bsdf_at, the path tracer's function). Statistical
// comparisons: Welch's t per block and channel on replica means (bdpt_support.hpp), family-wise level
// 1 %, Bonferroni over every block and channel of the test case; the broken variant (bdpt's vertices
// with the untextured BRDF: bdpt on a copy of the scene whose materials lose their textures) must be caught
// at the same level.
#include <catch2/catch.hpp>
#include <cstring>
#include "bdpt_support.hpp"
#include "rendeq/integrators/bdpt.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {

std::unique_ptr<Scene> textured_box(int res) {
  LoadOptions lo;
  lo.resolution = std::pair{res, res};
  return load_scene(source_path("scenes/cornell-box-textured.json"), lo);
}

}  // namespace

TEST_CASE("bdpt and lighttrace agree with path on the textured Cornell box, bdpt without textures is caught",
          "[bdpt][texture]") {
  auto s = textured_box(24);
  RenderSettings st;
  st.threads = 2, st.sampler = SamplerKind::kIndependent;
  st.spp = 32, st.seed = 51;
  const ReplicaBlocks path = replica_blocks(*s, st, 4, 4);
  st.integrator = IntegratorKind::kBdpt, st.spp = 16, st.seed = 52;
  const ReplicaBlocks bdpt = replica_blocks(*s, st, 4, 4);
  // The broken variant: every bdpt vertex with its material's untextured BRDF (Material::bsdf).
  auto untextured = textured_box(24);
  for (Material& m : untextured->materials) m.textures = nullptr;
  st.seed = 53;
  const ReplicaBlocks broken = replica_blocks(*untextured, st, 4, 4);
  st.integrator = IntegratorKind::kLightTrace, st.spp = 32, st.seed = 54;
  const ReplicaBlocks lt = replica_blocks(*s, st, 4, 4);
  const WelchResult wb = welch_blocks(path, bdpt), wl = welch_blocks(path, lt), wx = welch_blocks(path, broken);
  const double level = 0.01 / double(wb.tests + wl.tests + wx.tests);
  INFO("bdpt p " << wb.p_min << " (t " << wb.t << "), lighttrace p " << wl.p_min << " (t " << wl.t
                 << "), untextured bdpt p " << wx.p_min << " (t " << wx.t << "), " << wb.tests << " tests each, level "
                 << level);
  CHECK(wb.tests == 108);  // 6 x 6 blocks x 3 channels, none black
  CHECK(wb.p_min > level);
  CHECK(wl.p_min > level);
  CHECK(wx.p_min < level);  // the broken case is caught
}

TEST_CASE("bdpt and lighttrace on the textured Cornell box: bit-identical for 1 and 2 threads", "[bdpt][texture][determinism]") {
  auto s = textured_box(16);
  for (IntegratorKind k : {IntegratorKind::kBdpt, IntegratorKind::kLightTrace}) {
    RenderSettings st;
    st.integrator = k, st.spp = 4, st.seed = 7, st.threads = 1;
    const RenderResult a = render(*s, st);
    st.threads = 2;
    const RenderResult b = render(*s, st);
    INFO(enum_name(k));
    CHECK(std::memcmp(a.image.px.data(), b.image.px.data(), a.image.px.size() * sizeof(Color)) == 0);
  }
}
