#pragma once
// The pieces of the page `rendeq report` writes (docs/report.md, "The HTML report"): one self-contained
// HTML file, the template src/cli/report_template.html (compiled in) with the JSON of what was found in
// it; images inlined (EXRs as half floats the page tone-maps itself, so the exposure slider re-exposes
// the linear data; PNGs as data URIs), no network.
#include <nlohmann/json.hpp>
#include <string>
#include "rendeq/film/image.hpp"

namespace rendeq::cli::report {

std::string base64(const std::string& bytes);
// The linear image as IEEE half floats, little-endian, RGB per pixel, row 0 at the top, base64.
std::string half_base64(const Image& img);
// A PNG file as a data: URI; throws IoError naming the file if it cannot be read or does not start with
// the PNG signature.
std::string png_data_uri(const std::string& path);
// `j` as JSON safe inside <script>: '<', '>', '&' written as \u003c, \u003e, \u0026 (strings made UTF-8).
std::string script_json(nlohmann::json j);

// The whole page: the template with `data` (title, images, groups, comparisons, tables, notes: the
// template's script says their form) in place of its placeholder.
std::string page(const nlohmann::json& data);

}  // namespace rendeq::cli::report
