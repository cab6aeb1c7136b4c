#pragma once
// What the local-model tests (tests/test_local_models*.cpp) share: the camera and a scene from JSON.
#include <memory>
#include <string>
#include "rendeq/scene/loader.hpp"

namespace rendeq::test_local {

// A pinhole camera looking at the scene's origin from the front, or an orthographic one from above.
inline std::string camera_json(const std::string& type = "pinhole", int res = 48) {
  std::string r = std::to_string(res);
  if (type == "orthographic")
    return R"("camera": {"type": "orthographic", "position": [0, 4, 6], "look_at": [0, 0.8, 0], "height": 4, "resolution": [)" + r + ", " + r + "]}";
  return R"("camera": {"position": [0.3, 1.6, 5], "look_at": [0, 0.7, 0], "fov": 40, "resolution": [)" + r + ", " + r + "]}";
}

inline std::unique_ptr<Scene> scene_from(const std::string& body) {
  return load_scene_from_string("{" + body + "}", "<test>");
}

}  // namespace rendeq::test_local
