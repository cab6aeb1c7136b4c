// The reference point of `scripts/bench.py mesh` (docs/speed.md, "Big meshes"): tinyobjloader parses an
// OBJ file and Embree builds its BVH, nothing else, with the settings rendeq uses by default
// (triangulate, vertex-colour fallback; robust scene, high build quality). Not installed, not a test.
// Prints one JSON line: triangles, parse and build seconds.
#define TINYOBJLOADER_USE_MAPBOX_EARCUT_DISABLED
#include <embree3/rtcore.h>
#include <tiny_obj_loader.h>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: mesh_probe FILE.obj\n");
    return 2;
  }
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, argv[1], nullptr, true, true)) {
    std::fprintf(stderr, "mesh_probe: %s: %s\n", argv[1], err.c_str());
    return 1;
  }
  auto t1 = clock::now();
  RTCDevice dev = rtcNewDevice("threads=0");
  RTCScene scene = rtcNewScene(dev);
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  const std::size_t nv = attrib.vertices.size() / 3;
  std::size_t nt = 0;
  for (const auto& s : shapes) nt += s.mesh.indices.size() / 3;
  RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
  for (std::size_t i = 0; i < 3 * nv; ++i) vb[i] = attrib.vertices[i];
  auto* ib = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
  std::size_t k = 0;
  for (const auto& s : shapes)
    for (const auto& id : s.mesh.indices) ib[k++] = unsigned(id.vertex_index);
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  auto t2 = clock::now();
  std::printf("{\"triangles\": %zu, \"parse_seconds\": %.4f, \"build_seconds\": %.4f}\n", nt,
              std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count());
  rtcReleaseScene(scene);
  rtcReleaseDevice(dev);
  return 0;
}
