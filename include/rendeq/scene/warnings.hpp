#pragma once
// What can be told from a scene alone that makes its image black (docs/robustness.md, "Warnings"): the loader
// adds it to Scene::warnings, the render prints every warning and writes them to the stats JSON.
#include <string>
#include "rendeq/scene/scene.hpp"

namespace rendeq {

// Why no light can reach the camera, or "" if some may. Conservative: it speaks only when sure
// (no lights or only black ones; point and directional lights with no surface that reflects; every
// one-sided area light facing away from the camera and from the bounding box of all geometry).
std::string dark_scene_reason(const Scene& scene);

}  // namespace rendeq
