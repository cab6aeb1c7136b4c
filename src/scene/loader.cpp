// JSON scene loader (docs/scene-format.md, "Scene format"). Every error names the file, the place (JSON
// pointer or line:column) and the problem; unknown keys get the closest valid one; duplicate keys and
// non-finite numbers are refused. The parts: json_node (values and their places), scene_builder
// (materials, shapes, lights, camera), mesh_shape and obj_text (OBJ and MTL), input (file reading).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include "fail.hpp"
#include "json_node.hpp"
#include "rendeq/input/input.hpp"
#include "rendeq/scene/loader.hpp"
#include "rendeq/scene/warnings.hpp"
#include "scene_builder.hpp"

namespace rendeq {

namespace fs = std::filesystem;
using detail::Loader;
using detail::Node;

namespace {

// "bvh_quality" and "compact_bvh" (docs/scene-format.md, "BVH options").
void parse_bvh_options(const Node& r, BvhOptions& bvh) {
  if (r.has("bvh_quality")) {
    const std::string q = r["bvh_quality"].string();
    if (q == "low") bvh.quality = BvhOptions::Quality::kLow;
    else if (q == "medium") bvh.quality = BvhOptions::Quality::kMedium;
    else if (q == "high") bvh.quality = BvhOptions::Quality::kHigh;
    else r["bvh_quality"].error(detail::unknown_type("BVH quality", q, {"low", "medium", "high"}));
  }
  if (r.has("compact_bvh")) bvh.compact = r["compact_bvh"].boolean();
}

// The corners of an orthographic camera's image within kMaxCoordinate (loader.hpp): its rays start
// there. Checked with the final resolution (its aspect ratio sets the width).
void check_camera_extent(const Camera& cam, const std::string& path) {
  if (cam.type != Camera::Type::kOrthographic) return;
  const double m = std::max({std::fabs(double(cam.position.x)), std::fabs(double(cam.position.y)),
                             std::fabs(double(cam.position.z))}) + std::hypot(double(cam.half_w), double(cam.half_h));
  if (!(m <= kMaxCoordinate))
    detail::fail(path, "/camera/height", Node::beyond_coordinates("the orthographic image's corner", m));
}

}  // namespace

fs::path detail::Loader::input_path(const Node& n, const std::string& rel, const std::string& what) const {
  const fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : base / rel;
  if (std::string pr = roots.problem(p); !pr.empty()) n.error(what + " '" + p.string() + "' " + pr);
  return p;
}

std::unique_ptr<Scene> load_scene_from_string(const std::string& text, const std::string& path, const LoadOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const detail::json root = detail::parse_scene_json(text, path);
  auto scene = std::make_unique<Scene>();
  scene->path = path;
  scene->inputs.push_back(path);
  std::optional<InputRoots> roots;
  try {
    roots.emplace(path, opt.allow_paths);
  } catch (const InputFileError& e) {
    detail::fail_plain(path, e.what());
  }
  Loader ld{path, fs::path(path).parent_path(), *scene, *roots, {}, {}};
  Node r{root, "", path};
  if (!root.is_object()) r.error("a scene is a JSON object");
  r.expect_object({"camera", "materials", "shapes", "lights", "local", "bvh_quality", "compact_bvh", "comment"});
  parse_bvh_options(r, scene->bvh);
  if (r.has("local")) {
    Node l = r["local"];
    l.expect_object({"ambient"});
    if (l.has("ambient")) scene->local_ambient = l["ambient"].color();
  }
  ld.parse_camera(r.require("camera"));
  if (r.has("materials")) ld.parse_materials(r["materials"]);
  if (r.has("shapes")) {
    Node ss = r["shapes"];
    ss.array();
    for (std::size_t i = 0; i < ss.j.size(); ++i) ld.parse_shape(ss.at(i));
    ld.parse_instances(ss);
  }
  if (r.has("lights")) {
    Node ls = r["lights"];
    ls.array();
    for (std::size_t i = 0; i < ls.j.size(); ++i) ld.parse_light(ls.at(i));
  }
  if (opt.resolution) {
    scene->camera.width = opt.resolution->first;
    scene->camera.height = opt.resolution->second;
  }
  scene->camera.finalize();
  check_camera_extent(scene->camera, path);
  if (std::string dark = dark_scene_reason(*scene); !dark.empty()) scene->warnings.push_back(path + ": " + dark);
  scene->cost.load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (opt.commit) scene->commit();
  return scene;
}

std::unique_ptr<Scene> load_scene(const std::string& path, const LoadOptions& opt) {
  std::string text;
  try {
    text = read_input_file(path, kMaxSceneBytes, "a scene file");
  } catch (const InputFileError& e) {
    detail::fail_plain(path, std::string("cannot open the scene file: it ") + e.what());
  }
  return load_scene_from_string(text, path, opt);
}

}  // namespace rendeq
