// Shared helpers of the hard-case and bad-input tests (declared in each test file that uses them).
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include "hard_support.hpp"

namespace rendeq::testing {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Scales every length of a scene by s: positions, sizes and the camera; point-light intensities by
// s^2 (E = I/d^2 stays the same); radiances are left unchanged.
nlohmann::json scale_scene(nlohmann::json j, double s) {
  auto scale_vec = [&](nlohmann::json& v) {
    for (auto& x : v) x = x.get<double>() * s;
  };
  auto& cam = j["camera"];
  scale_vec(cam["position"]);
  scale_vec(cam["look_at"]);
  if (cam.contains("height")) cam["height"] = cam["height"].get<double>() * s;
  for (auto& sh : j["shapes"]) {
    if (sh.contains("vertices"))
      for (auto& v : sh["vertices"]) scale_vec(v);
    if (sh.contains("center")) scale_vec(sh["center"]);
    if (sh.contains("radius")) sh["radius"] = sh["radius"].get<double>() * s;
    if (sh.contains("transform")) throw std::runtime_error("scale_scene: transforms are not handled");
  }
  if (j.contains("lights"))
    for (auto& l : j["lights"]) {
      if (l["type"] == "point") {
        scale_vec(l["position"]);
        if (l["intensity"].is_number()) l["intensity"] = l["intensity"].get<double>() * s * s;
        else scale_vec(l["intensity"]), scale_vec(l["intensity"]);
      }
    }
  return j;
}

std::unique_ptr<Scene> scene_from_json(const nlohmann::json& j, int w, int h, const std::string& name) {
  LoadOptions lo;
  lo.resolution = std::make_pair(w, h);
  return load_scene_from_string(j.dump(), name, lo);
}

// The checks every hard case makes: every pixel finite and non-negative, no NaN/Inf samples, and the
// render within its time bound.
void check_sane(const RenderResult& r, double max_seconds) {
  std::size_t bad = 0;
  for (const Color& c : r.image.px)
    if (!is_finite(c) || c.x < 0.f || c.y < 0.f || c.z < 0.f) ++bad;
  CHECK(bad == 0);
  CHECK(r.stats.nan_samples == 0);
  CHECK(r.stats.seconds < max_seconds);
}

// Runs a shell command; returns its exit code (or -1).
int run_command(const std::string& cmd, std::string* output) {
  std::FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::string out;
  char buf[4096];
  std::size_t k;
  while ((k = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, k);
  int st = pclose(p);
  if (output) *output = out;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace rendeq::testing

namespace rendeq::testing {

// Every hard-case scene is also kept in scenes/hard/ for people to render. The tests check that the
// kept file is exactly the scene they render (RENDEQ_WRITE_HARD_SCENES=1 rewrites the files).
void keep_scene(nlohmann::json j, const std::string& name, int w, int h) {
  j["camera"]["resolution"] = {w, h};
  const std::string path = source_path("scenes/hard/" + name + ".json");
  if (std::getenv("RENDEQ_WRITE_HARD_SCENES")) {
    std::ofstream(path, std::ios::binary) << j.dump(2) << "\n";
    return;
  }
  INFO("scenes/hard/" << name << ".json must match the test's scene (RENDEQ_WRITE_HARD_SCENES=1 rewrites it)");
  std::ifstream in(path);
  REQUIRE(in.good());
  CHECK(nlohmann::json::parse(read_text(path)) == j);
}

}  // namespace rendeq::testing
