#pragma once
// The pieces of the page `rendeq report` writes (docs/report.md, "The HTML report"): one self-contained
// HTML file, images inlined (EXRs as half floats the page tone-maps itself, so the exposure slider
// re-exposes the linear data; PNGs as data URIs), no network.
#include <string>
#include <vector>
#include "rendeq/film/image.hpp"

namespace rendeq::cli::report {

std::string escape(const std::string& s);  // HTML text and attribute values (UTF-8 checked)
std::string base64(const std::string& bytes);
// `s` as a JSON string literal safe inside <script>: '<', '>', '&' written as \u003c, \u003e, \u0026.
std::string script_string(const std::string& s);
// The linear image as IEEE half floats, little-endian, RGB per pixel, row 0 at the top, base64.
std::string half_base64(const Image& img);
// A PNG file as a data: URI; throws IoError naming the file if it cannot be read or does not start with
// the PNG signature.
std::string png_data_uri(const std::string& path);
// A markdown text of paragraphs and pipe tables (ladder.md, convergence.md) as HTML.
std::string markdown_tables(const std::string& md);

// The whole page: `body` (sections) between the header with the exposure slider and the script that
// paints the HDR canvases; `images_js` the JS object literal of the inlined EXRs (id: {name, w, h, data}).
std::string page(const std::string& title, const std::string& body, const std::string& images_js);

}  // namespace rendeq::cli::report
