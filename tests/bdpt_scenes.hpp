#pragma once
// The small scenes of the bdpt tests (test_bdpt.cpp, test_bdpt_auto.cpp): JSON texts, their loader,
// and the settings both render them with.
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include "rendeq/integrators/render.hpp"
#include "support.hpp"

namespace rendeq::test {

inline std::string scene_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline RenderSettings settings(IntegratorKind k, int spp, std::uint64_t seed) {
  RenderSettings st;
  st.integrator = k;
  st.spp = spp;
  st.seed = seed;
  st.threads = 2;
  return st;
}

inline std::unique_ptr<Scene> load_small(const std::string& json, int w, int h) {
  auto scene = load_scene_from_string(json, "test-scene.json");
  scene->camera.width = w, scene->camera.height = h;
  scene->camera.finalize();
  return scene;
}

inline const char* const kFurnace = R"({
    "camera": {"position": [0,0,4], "look_at": [0,0,0], "fov": 40, "resolution": [16,16]},
    "materials": {"m": {"type": "lambert", "albedo": [0.8, 0.5, 0.2]}},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m"}],
    "lights": [{"type": "environment", "radiance": [1, 2, 0.5]}]})";
inline const char* const kClosedSphere = R"({
    "camera": {"position": [0,0,0.2], "look_at": [0,0,-1], "fov": 60, "resolution": [8,8]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5}},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m",
                "emission": {"radiance": [1, 0.5, 2], "two_sided": true}}]})";
inline const char* const kPointInSphere = R"({
    "camera": {"position": [0,0,0.3], "look_at": [0,0,-1], "fov": 60, "resolution": [8,8]},
    "materials": {"m": {"type": "lambert", "albedo": 0.5}},
    "shapes": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m"}],
    "lights": [{"type": "point", "position": [0,0,0], "intensity": 3.14159265358979}]})";

}  // namespace rendeq::test
