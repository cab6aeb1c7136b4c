#pragma once
// Loader errors in tests: the message that loading a scene throws, and the checks every bad-input test
// makes of it (one line, naming each part asked for).
#include <catch2/catch.hpp>
#include <initializer_list>
#include <string>
#include "rendeq/scene/loader.hpp"

namespace rendeq::test {

// The message of the SceneError that loading scene text `json` as the file `path` throws (parsed and
// checked, not committed to Embree); "" if it loads.
inline std::string scene_load_error(const std::string& json, const std::string& path) {
  LoadOptions lo;
  lo.commit = false;
  try {
    load_scene_from_string(json, path, lo);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

// The same for the scene file at `path`.
inline std::string scene_file_error(const std::string& path) {
  LoadOptions lo;
  lo.commit = false;
  try {
    load_scene(path, lo);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

// Loading fails with a one-line message that contains every one of `parts`; returns the message.
inline std::string expect_scene_error(const std::string& json, const std::string& path,
                                      std::initializer_list<std::string> parts) {
  const std::string msg = scene_load_error(json, path);
  INFO("message: " << msg);
  REQUIRE(!msg.empty());
  CHECK(msg.find('\n') == std::string::npos);
  for (const auto& p : parts) CHECK(msg.find(p) != std::string::npos);
  return msg;
}

}  // namespace rendeq::test
