#pragma once
// The checks of an MTL text before tinyobjloader reads it (internal to src/scene/;
// docs/scene-format.md, "OBJ and MTL"): errors for what cannot be read, warnings for what is not
// rendered as written.
#include <string>
#include <vector>

namespace rendeq::detail {

// Throws SceneError "FILE:LINE: problem"; appends one warning per reason to `warnings`.
void check_mtl_text(const std::string& file, const std::string& text, std::vector<std::string>& warnings);

}  // namespace rendeq::detail
