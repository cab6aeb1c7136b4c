#pragma once
// The scene after loading: geometry (in Embree), materials, lights and camera.
#include <embree3/rtcore.h>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>
#include "rendeq/bsdf/list.hpp"
#include "rendeq/math/frame.hpp"
#include "rendeq/scene/camera.hpp"
#include "rendeq/scene/texture.hpp"

namespace rendeq {

class EnvironmentMap;  // scene/envmap.hpp
struct AlphaMask;      // scene/alpha.hpp

struct Material {
  std::string name;
  Bsdf bsdf;
  // Textured parameters (docs/scene-format.md, "Textures"), or null: then bsdf is the BRDF everywhere.
  std::shared_ptr<const MaterialTextures> textures;
  // Its alpha mask ("alpha", MTL map_d; docs/textures.md, "Alpha masks"), or null: opaque.
  std::shared_ptr<const AlphaMask> alpha;
  // The BRDF at a hit with texture coordinates st: bsdf itself when untextured.
  Bsdf at(Vec2 st) const { return textures ? textures->at(st) : bsdf; }
};

struct Emission {
  Color radiance{0.f};
  bool two_sided = false;
};

// One Embree triangle geometry. Front face: counter-clockwise (v0,v1,v2) by the right-hand rule,
// i.e. the side the geometric normal (v1-v0)x(v2-v0) points to.
struct Mesh {
  std::vector<Vec3> p;             // positions
  std::vector<Vec3> n;             // optional per-vertex shading normals (same size as p or empty)
  std::vector<Vec2> uv;            // optional per-vertex texture coordinates (same size as p or empty)
  std::vector<std::uint32_t> idx;  // 3 per triangle
  std::vector<Vec3> ng;            // unit geometric normal per triangle (0 for a degenerate one)
  std::vector<std::uint32_t> material;  // per triangle
  std::vector<std::int32_t> light;      // per triangle: index into Scene::lights, or -1
  std::string name;  // the shape's "name" (a mesh shape without one: its OBJ file as written)
  bool convex = false;  // a closed convex solid (a box shape under an affine transform)
  bool visible = true;  // false: rendered only through its instances (docs/meshes.md, "Instances")
};

// An exact sphere (Embree user geometry, intersected in double precision). Faces outward.
struct Sphere {
  DVec3 center;
  double radius;
  std::uint32_t material;
  std::int32_t light = -1;
  std::string name;  // the shape's "name"
  // World to the sphere's own frame: the inverse of its transform's rotation, so that its texture
  // turns with it (scene/texcoord.hpp).
  glm::mat3 to_local{1.f};
  const AlphaMask* alpha = nullptr;  // its material's mask (set by Scene::commit), or null
};

struct Light {
  // kQuad: a rectangle (a quad shape's two triangles (v0,v1,v2), (v0,v2,v3) as one light).
  enum class Type { kPoint, kDirectional, kTriangle, kSphere, kEnvironment, kQuad } type;
  Color value{0.f};  // point: intensity W/sr; directional: irradiance; area/environment: radiance
  Vec3 p{0.f};       // point: position; triangle, quad: v0 (the quad's corner); sphere: centre
  Vec3 p1{0.f}, p2{0.f};  // triangle, quad: v1, v2
  Vec3 p3{0.f};           // quad: v3; its edges are p1 - p and p3 - p (orthogonal), v2 = v1 + v3 - v0
  Vec3 n{0.f};            // triangle, quad: unit normal; directional: unit direction of travel
  DVec3 ex{0.0}, ey{0.0};  // quad: orthonormal frame of its edges, ex along p1 - p, ey in the plane
  double lx = 0.0, ly = 0.0;  // quad: the edge lengths along ex and ey (make_quad_light sets these)
  float area = 0.f;       // triangle/quad/sphere area
  Vec3 centroid{0.f};     // triangle, quad: the centroid and the square of the radius about it (the
  float radius2 = 0.f;    // farthest corner), for the light-sampling rule (solid_angle_pays)
  float radius = 0.f;     // sphere radius
  bool two_sided = false;
  bool is_delta() const { return type == Type::kPoint || type == Type::kDirectional; }
};

// Scene options of the acceleration structure (docs/scene-format.md, "BVH options"): Embree's build
// quality and its compact layout (less memory, slower rays).
struct BvhOptions {
  enum class Quality { kLow, kMedium, kHigh } quality = Quality::kHigh;
  bool compact = false;
};

// What the scene cost to load and keeps in memory (the "scene_load" block of docs/rendering.md,
// "Stats JSON").
struct SceneCost {
  double load_seconds = 0.0;       // reading and checking the files, building the meshes and lights
  double bvh_build_seconds = 0.0;  // Scene::commit: Embree's build and the light distribution
  std::uint64_t triangles = 0, vertices = 0;  // stored (an instanced mesh counts once)
  std::uint64_t instances = 0, instanced_triangles = 0;  // copies and their triangles (docs/meshes.md, "Instances")
  std::uint64_t geometry_bytes = 0;      // rendeq's arrays of the meshes and spheres (shared with Embree)
  std::uint64_t embree_bytes = 0;        // held by Embree after the build (BVH), from its memory monitor
  std::uint64_t embree_peak_bytes = 0;   // the most Embree held during the build
};

// A copy of a mesh under an affine transform, traced through an Embree instance of the mesh's own
// BVH (docs/meshes.md, "Instances"); the mesh's memory is paid once for all its instances.
struct Instance {
  std::uint32_t mesh = 0;               // index into Scene::meshes
  glm::dmat4 to_world{1.0};             // affine: the mesh's (world-space) vertices to this copy's
  glm::dmat3 inverse{1.0};              // the inverse of to_world's 3x3 part (normals: its transpose)
  double cond = 1.0;                    // condition number of that 3x3 part (infinity norm)
  std::optional<std::uint32_t> material;  // overrides every triangle's material
  bool identity = false;                // the mesh itself, where it is visible and also instanced
  std::string name;                     // the instance shape's "name"
};

struct GeomRef {
  enum class Kind { kMesh, kSphere, kInstance } kind;
  std::uint32_t index;  // into meshes, spheres (0: all of them) or instances
};

class Scene {
 public:
  Scene();
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  std::string path;  // the scene file
  std::vector<std::string> inputs;  // every file the scene was read from (scene, meshes, MTLs), as opened
  // What the loader could not render as written, "FILE:LINE: ..." (docs/robustness.md, "Warnings").
  std::vector<std::string> warnings;
  Camera camera;
  std::vector<Material> materials;
  std::vector<Mesh> meshes;
  std::vector<Sphere> spheres;
  std::vector<Instance> instances;
  std::vector<Light> lights;
  std::vector<float> light_cdf;  // by power, size lights+1
  int environment = -1;          // index of the environment light, or -1
  // Its image when it has one ("file"; docs/lights.md, "Environment maps"); its Light::value is then the map's mean.
  std::shared_ptr<const EnvironmentMap> environment_map;
  Color local_ambient{0.f};      // l_a * c_a of the classic local models ("local": {"ambient": ...})
  Vec3 bounds_min{kInf}, bounds_max{-kInf};
  float bsphere_radius = 0.f;
  BvhOptions bvh;
  SceneCost cost;

  // Builds the Embree scene and the light distribution; call after the arrays are filled. Embree reads
  // the meshes' positions and indices in place (shared buffers): they must not change afterwards.
  void commit();

  RTCScene rtc() const { return rtc_scene_; }
  const std::vector<GeomRef>& geoms() const { return geoms_; }
  float light_pmf(int light) const { return light_cdf[light + 1] - light_cdf[light]; }
  // Chooses a light by power from u in [0,1).
  int pick_light(float u) const;

 private:
  void commit_meshes();
  void commit_instances();  // src/scene/instance.cpp
  void measure_cost(double build_seconds);
  static bool embree_memory(void* self, ssize_t bytes, bool post);
  std::atomic<std::int64_t> embree_now_{0}, embree_peak_{0};
  RTCDevice device_ = nullptr;
  RTCScene rtc_scene_ = nullptr;
  std::vector<RTCScene> mesh_scenes_;  // per mesh: its own Embree scene if it is instanced, else null
  std::vector<GeomRef> geoms_;
};

// The materials that shapes use, by material index (a mesh's own, a sphere's, an instance's
// override): a material the scene only defines changes no plan, choice, refusal or warning.
std::vector<bool> used_materials(const Scene& scene);

// Calls f(material, flags) for each used material, flags its BSDF's lobes (the rules that warn of a material).
template <class F> void for_each_used_material(const Scene& scene, F&& f) {
  const std::vector<bool> used = used_materials(scene);
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    if (used[i]) {
      const Material& m = scene.materials[i];
      f(m, std::visit([](const auto& b) { return unsigned(b.flags()); }, m.bsdf));
    }
}

}  // namespace rendeq
