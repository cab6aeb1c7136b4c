#pragma once
// The stats JSON of a render (docs/rendering.md, "Stats JSON").
#include <nlohmann/json.hpp>
#include <string>
#include "rendeq/integrators/render.hpp"

namespace rendeq {

nlohmann::json stats_json(const RenderStats& s, const RenderSettings& st, const Scene& scene);
// Makes every string (and key) of j valid UTF-8 with utf8_or_escaped (io/output.hpp), so dump() cannot
// throw on a file name that is not UTF-8 (paths are bytes; JSON is UTF-8). stats_json does it.
void make_utf8(nlohmann::json& j);

}  // namespace rendeq
