// What the local models cannot render as the scene says (local.hpp, local_warnings): the rules of
// their lighting (local.cpp, docs/local-models.md, "The lighting models").
#include <string>
#include <variant>
#include <vector>
#include "rendeq/integrators/local.hpp"
#include "rendeq/scene/alpha.hpp"

namespace rendeq {

std::vector<std::string> local_warnings(const Scene& scene) {
  std::vector<std::string> w;
  for_each_used_material(scene, [&](const Material& m, unsigned flags) {
    if (flags & kTransmission)
      w.push_back(scene.path + ": material '" + m.name + "' (" + std::string(bsdf_name(m.bsdf)) + ") transmits: " +
                  "the local models have no transmission and light it as its Fresnel reflection at normal " +
                  "incidence only (docs/local-models.md, \"The lighting models\")");
    if (const std::string loss = bsdf_local_model_loss(m.bsdf); !loss.empty())
      w.push_back(scene.path + ": material '" + m.name + "' (" + std::string(bsdf_name(m.bsdf)) + ") " + loss +
                  " (docs/local-models.md, \"The lighting models\")");
  });
  // Texture coordinates on spheres exist only for Phong shading of the analytic sphere (local.cpp).
  for (const Sphere& sp : scene.spheres)
    if (const Material& m = scene.materials[sp.material]; m.alpha && m.alpha->needs_uv()) {
      w.push_back(scene.path + ": material '" + m.name + "' has an alpha texture on a sphere: the local models " +
                  "read it only with --shading phong and no --tessellation (a tessellated sphere has no texture " +
                  "coordinates: its mask is read at (0, 0); docs/textures.md, \"Alpha masks\")");
      break;
    }
  return w;
}

}  // namespace rendeq
