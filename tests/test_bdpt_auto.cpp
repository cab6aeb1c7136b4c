// --integrator auto (docs/bdpt.md, "Choosing the integrator"): bdpt where light subpaths bring light
// through delta surfaces, path elsewhere (src/integrators/choose.cpp), and render() resolves it itself.
#include <catch2/catch.hpp>
#include "bdpt_scenes.hpp"
#include "rendeq/integrators/bdpt.hpp"

using namespace rendeq;
using namespace rendeq::test;

namespace {

// A point light (or a directional light, `light`) over a floor, with a sphere of material `sphere`.
std::string light_and_sphere(const std::string& light, const std::string& sphere) {
  return R"({"camera": {"position": [0,1,4], "look_at": [0,0.5,0], "fov": 40, "resolution": [8,8]},
    "materials": {"floor": {"type": "lambert", "albedo": 0.5}, "s": )" + sphere + R"(},
    "shapes": [{"type": "quad", "vertices": [[-2,0,-2],[-2,0,2],[2,0,2],[2,0,-2]], "material": "floor"},
               {"type": "sphere", "center": [0,0.6,0], "radius": 0.5, "material": "s"}],
    "lights": [)" + light + "]}";
}

}  // namespace

// The rule matches what was measured on the shipped scenes (docs/accuracy.md, "References": MSE x time
// at 64 spp): bdpt on the box with spheres (1.8x lower), path on the box with glass (1.6x) and on the
// shininess sweep (4.8x); the Cornell box path (docs/bdpt.md, "Measured: path against bdpt").
TEST_CASE("integrator auto picks bdpt where light subpaths bring light through delta surfaces", "[bdpt][auto]") {
  auto pick = [](const std::string& json) { return choose_integrator(*load_small(json, 8, 8)).kind; };
  auto shipped = [&](const char* name) { return pick(scene_text(source_path(std::string("scenes/") + name + ".json"))); };
  CHECK(shipped("cornell-box") == IntegratorKind::kPath);           // diffuse only
  CHECK(shipped("cornell-box-spheres") == IntegratorKind::kBdpt);   // small light, mirror
  CHECK(shipped("cornell-box-glass") == IntegratorKind::kPath);     // small light, smooth glass, no mirror
  CHECK(shipped("shininess-sweep") == IntegratorKind::kPath);       // point light, sharp glossy lobes only
  CHECK(shipped("point-light-mirror") == IntegratorKind::kBdpt);    // point light, mirror
  CHECK(shipped("effects/mirrors") == IntegratorKind::kPath);       // mirrors alone: nothing to connect to
  CHECK(pick(kPointInSphere) == IntegratorKind::kPath);  // point light, Lambert only
  CHECK(pick(kFurnace) == IntegratorKind::kPath);        // the environment
  const std::string point = R"({"type": "point", "position": [1,2,1], "intensity": 10})";
  const std::string sun = R"({"type": "directional", "direction": [-1,-2,-1], "irradiance": 1})";
  // A point light through smooth glass: the caustic that path cannot render at all.
  CHECK(pick(light_and_sphere(point, R"({"type": "dielectric", "ior": 1.5})")) == IntegratorKind::kBdpt);
  // A directional light starts no light subpaths: bdpt does not reach it through the mirror either.
  CHECK(pick(light_and_sphere(sun, R"({"type": "mirror"})")) == IntegratorKind::kPath);
  CHECK(pick(light_and_sphere(point, R"({"type": "blinn_phong", "kd": 0.1, "ks": 0.8, "shininess": 1000})")) ==
        IntegratorKind::kPath);
  // render() resolves auto itself: the same film as the integrator it picks.
  auto scene = load_small(scene_text(source_path("scenes/point-light-mirror.json")), 8, 8);
  RenderSettings st = settings(IntegratorKind::kAuto, 4, 1);
  const RenderResult a = render(*scene, st);
  st.integrator = IntegratorKind::kBdpt;
  const RenderResult b = render(*scene, st);
  CHECK(a.image.px == b.image.px);
}
