#pragma once
// The checks of an MTL text before tinyobjloader reads it (internal to src/scene/;
// docs/scene-format.md, "OBJ and MTL"): errors for what cannot be read, warnings for what is not
// rendered as written.
#include <string>
#include <vector>

namespace rendeq::detail {

// A texture line rendeq reads (map_Kd, map_Ks, map_Ns, map_d; docs/scene-format.md, "OBJ and MTL"): where it
// is and its tokens after the key (options, then the image's name).
struct MtlTextureLine {
  std::string file;  // the MTL file
  int line = 0;
  std::string material, key;
  std::vector<std::string> args;
};

// Throws SceneError "FILE:LINE: problem"; appends one warning per reason to `warnings`, and the texture
// lines rendeq reads to *textures (without it they warn as ignored).
void check_mtl_text(const std::string& file, const std::string& text, std::vector<std::string>& warnings,
                    std::vector<MtlTextureLine>* textures = nullptr);

}  // namespace rendeq::detail
