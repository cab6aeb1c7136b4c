#pragma once
// The stats JSON of a render (docs/rendering.md, "Stats JSON"): the application layer, above the
// integrators and the scene (docs/layout.md), used by the CLI and the Python module.
#include <nlohmann/json.hpp>
#include <string>
#include "rendeq/integrators/render.hpp"

namespace rendeq {

// The warning for samples dropped as NaN, infinite or negative (docs/robustness.md, "Numerical
// guards"): `name` (the scene) and how many of the paths, or "" when there was none. The CLI and
// Python print it and add it to the stats' warnings, also with --quiet.
std::string dropped_samples_warning(const std::string& name, const RenderStats& s);
nlohmann::json stats_json(const RenderStats& s, const RenderSettings& st, const Scene& scene);
// Makes every string (and key) of j valid UTF-8 with utf8_or_escaped (io/output.hpp), so dump() cannot
// throw on a file name that is not UTF-8 (paths are bytes; JSON is UTF-8). stats_json does it.
void make_utf8(nlohmann::json& j);

}  // namespace rendeq
