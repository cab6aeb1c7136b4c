// rendeq report DIR -o report.html: the outputs of render, compare, ladder and converge under DIR on
// one self-contained page (docs/report.md, "The HTML report"; the page itself: report_page.hpp).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>
#include "cli/commands.hpp"
#include "cli/report_page.hpp"
#include "rendeq/io/output.hpp"

namespace rendeq::cli {

namespace {

namespace fs = std::filesystem;
using report::escape;

struct ReportArgs {
  std::string dir, out;
};

// What the report found under DIR, and what it could not use (said on the page and on stderr).
struct Found {
  std::map<std::string, std::string> image_ids;  // EXR path -> id in IMAGES
  std::string images_js = "{";
  std::vector<std::string> exrs, compares, tables, pngs;
  std::vector<std::string> warnings, unused;
  std::set<std::string> files;  // canonical paths of the regular files under DIR: all the report may read
};

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  if (!f) throw IoError(path + ": cannot be read");
  return ss.str();
}

// Sorts every file under DIR (hidden ones, e.g. temporaries, and the output skipped) by kind.
void scan(const ReportArgs& a, Found& f) {
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(a.dir); it != fs::recursive_directory_iterator(); ++it)
    if (it->is_regular_file() && it->path().filename().string()[0] != '.') files.push_back(it->path());
  std::sort(files.begin(), files.end());
  std::error_code ec;
  for (const fs::path& p : files) {
    if (fs::exists(a.out) && fs::equivalent(p, a.out, ec)) continue;
    f.files.insert(fs::weakly_canonical(p).string());
    const std::string ext = p.extension().string(), name = p.filename().string(), s = p.string();
    if (ext == ".exr") f.exrs.push_back(s);
    else if (ext == ".json") f.compares.push_back(s);  // checked below: compare metrics or not
    else if (name == "ladder.md" || name == "convergence.md") f.tables.push_back(s);
    else if (ext == ".png") f.pngs.push_back(s);
    else f.unused.push_back(s);
  }
}

std::string caption_of(const std::map<std::string, std::string>& attrs) {
  std::string c;
  auto get = [&](const char* k) { auto it = attrs.find(k); return it == attrs.end() ? std::string() : it->second; };
  if (!get("rendeq:integrator").empty()) c += get("rendeq:integrator");
  if (!get("rendeq:local").empty()) c += " (" + get("rendeq:local") + ")";
  if (!get("rendeq:spp").empty()) c += ", " + get("rendeq:spp") + " spp";
  if (!get("rendeq:render_seconds").empty()) c += ", " + get("rendeq:render_seconds") + " s";
  return c;
}

// Inlines every RGB EXR; one that is not (a partial render, a checkpoint) is a warning.
std::string images_section(Found& f) {
  std::string html, dir = "\x01";
  for (const std::string& path : f.exrs) {
    std::map<std::string, std::string> attrs;
    Image img;
    try {
      img = read_exr(path, "", &attrs);
    } catch (const std::exception& e) {
      f.warnings.push_back(std::string(e.what()) + " (not shown)");
      continue;
    }
    const std::string id = "i" + std::to_string(f.image_ids.size());
    f.image_ids[fs::weakly_canonical(path).string()] = id;
    f.images_js += (f.images_js.size() > 1 ? ",\n" : "\n") + id + ": {name: " +
                   report::script_string(fs::path(path).filename().string()) +
                   ", w: " + std::to_string(img.width) + ", h: " + std::to_string(img.height) + ", data: \"" +
                   report::half_base64(img) + "\"}";
    const std::string parent = fs::path(path).parent_path().string();
    if (parent != dir) html += std::string(dir == "\x01" ? "" : "</div>\n") + "<h3>" + escape(parent) +
                               "</h3>\n<div class=\"grid\">\n", dir = parent;
    html += "<figure><canvas class=\"hdr\" data-image=\"" + id + "\" width=\"" + std::to_string(img.width) +
            "\" height=\"" + std::to_string(img.height) + "\"></canvas><figcaption><b>" +
            escape(fs::path(path).filename().string()) + "</b> " + std::to_string(img.width) + "x" +
            std::to_string(img.height) + " " + escape(caption_of(attrs)) + "</figcaption></figure>\n";
  }
  if (!html.empty()) html = "<section><h2>Images</h2>\n" + html + "</div></section>\n";
  return html;
}

// A path named in a compare JSON: as given (relative to where compare ran), else beside the JSON; only
// a file found under DIR (a JSON may name any file: "/etc/passwd" is not read), else "".
std::string locate(const Found& f, const std::string& named, const std::string& json_path) {
  std::error_code ec;
  for (const fs::path& p : {fs::path(named), fs::path(json_path).parent_path() / fs::path(named).filename()}) {
    if (named.empty() || !fs::is_regular_file(p, ec)) continue;
    const std::string c = fs::weakly_canonical(p, ec).string();
    if (!ec && f.files.count(c)) return c;
  }
  return "";
}

std::string metrics_table(const nlohmann::json& js) {
  std::string t = "<table><tr><th>channel</th><th>RMSE</th><th>rel. RMSE</th><th>relMSE</th><th>MAE</th>"
                  "<th>PSNR (dB)</th></tr>\n";
  auto row = [&](const std::string& name, const nlohmann::json& s) {
    t += "<tr><td>" + name + "</td>";
    for (const char* k : {"rmse", "rel_rmse", "relmse", "mae", "psnr"}) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", s.value(k, 0.0));
      t += std::string("<td>") + (s.contains(k) && s[k].is_number() ? buf : "inf") + "</td>";
    }
    t += "</tr>\n";
  };
  for (const char* c : {"R", "G", "B"})
    if (js.contains("channels") && js["channels"].contains(c)) row(c, js["channels"][c]);
  row("overall", js["overall"]);
  return t + "</table>\n";
}

// One comparison: the swipe/flip between the image and its reference, the metrics, the error map. What
// can throw (a value of the wrong type: nlohmann::json::exception) comes before any change to `f`.
std::string comparison(Found& f, const std::string& json_path, const nlohmann::json& js) {
  const std::string table = metrics_table(js), image = js.value("image", ""), ref = js.value("reference", "");
  const bool has_heatmap = js.contains("heatmap") && js["heatmap"].is_object();
  const std::string heatmap = has_heatmap ? js["heatmap"].value("file", "") : "";
  const std::string heatmap_error = has_heatmap ? js["heatmap"].value("error", "") : "";
  const double heatmap_max = has_heatmap ? js["heatmap"].value("max", 0.0) : 0.0;
  const std::string a = locate(f, image, json_path), b = locate(f, ref, json_path);
  std::string html = "<h3>" + escape(image.empty() ? "?" : image) + " against " + escape(ref.empty() ? "?" : ref) +
                     "</h3>\n<div class=\"grid\">\n";
  if (f.image_ids.count(a) && f.image_ids.count(b))
    html += "<figure class=\"wide swipe\" data-a=\"" + f.image_ids[a] + "\" data-b=\"" + f.image_ids[b] +
            "\"><canvas></canvas><input class=\"split\" type=\"range\" min=\"0\" max=\"100\" value=\"50\" "
            "aria-label=\"swipe\"> <button data-mode=\"a\">image</button><button data-mode=\"b\">reference"
            "</button><button data-mode=\"swipe\">swipe</button><figcaption class=\"shown\"></figcaption></figure>\n";
  else
    f.warnings.push_back(json_path + ": its images are not among the EXRs shown: metrics only");
  if (has_heatmap) {
    const std::string h = locate(f, heatmap, json_path);
    std::string uri;
    try {
      uri = h.empty() ? "" : report::png_data_uri(h);
    } catch (const IoError& e) {
      f.warnings.push_back(json_path + ": its heat map " + e.what() + " (not shown)");
    }
    if (h.empty())
      f.warnings.push_back(json_path + ": its heat map '" + heatmap + "' is not a file under the report's directory (not shown)");
    if (!uri.empty()) {
      char scale[64];
      std::snprintf(scale, sizeof scale, "%.6g", heatmap_max);
      html += "<figure><img alt=\"error map\" src=\"" + uri + "\"><figcaption>error map: " +
              escape(heatmap_error) + ", colour bar from 0 to " + scale + "</figcaption></figure>\n";
      f.pngs.erase(std::remove_if(f.pngs.begin(), f.pngs.end(), [&](const std::string& p) {
                     return fs::weakly_canonical(p).string() == h;
                   }), f.pngs.end());
    }
  }
  return html + "</div>\n" + table;
}

std::string comparisons_section(Found& f) {
  std::string html;
  for (const std::string& path : f.compares) {
    nlohmann::json js;
    try {
      js = nlohmann::json::parse(read_file(path));
    } catch (const nlohmann::json::exception& e) {
      f.warnings.push_back(path + ": not JSON (" + e.what() + ")");
      continue;
    }
    if (!js.is_object() || !js.contains("overall") || !js.contains("image")) {
      f.unused.push_back(path);  // stats of a render, converge's summary, ...: shown elsewhere or not
      continue;
    }
    try {
      html += comparison(f, path, js);
    } catch (const nlohmann::json::exception& e) {
      std::string what = e.what();  // "[json.exception.type_error.302] type must be number, but is string"
      if (what.rfind("[json.exception.", 0) == 0 && what.find("] ") != std::string::npos) what = what.substr(what.find("] ") + 2);
      f.warnings.push_back(path + ": not a compare JSON as rendeq writes it (" + what + "): skipped");
    }
  }
  return html.empty() ? "" : "<section><h2>Comparisons</h2>\n" + html + "</section>\n";
}

// ladder.md and convergence.md with the images beside them (error maps, the strip, the plot).
std::string tables_section(Found& f) {
  std::string html;
  for (const std::string& t : f.tables) {
    const fs::path dir = fs::path(t).parent_path();
    const bool ladder = fs::path(t).filename() == "ladder.md";
    html += "<section><h2>" + std::string(ladder ? "Effect ladder" : "Convergence") + ": " + escape(dir.string()) +
            "</h2>\n" + report::markdown_tables(read_file(t)) + "<div class=\"grid\">\n";
    std::vector<std::string> rest;
    for (const std::string& p : f.pngs) {
      const std::string name = fs::path(p).filename().string();
      const bool mine = fs::path(p).parent_path() == dir &&
                        (ladder ? name.find("-error.png") != std::string::npos || name == "ladder-strip.png"
                                : name == "convergence.png");
      if (!mine) rest.push_back(p);
      else html += std::string("<figure") + (name == "ladder-strip.png" || !ladder ? " class=\"wide\"" : "") +
                   "><img alt=\"" + escape(name) + "\" src=\"" + report::png_data_uri(p) + "\"><figcaption>" +
                   escape(name) + "</figcaption></figure>\n";
    }
    f.pngs = rest;
    html += "</div></section>\n";
  }
  return html;
}

int run(const ReportArgs& a) {
  std::error_code ec;
  if (!fs::is_directory(a.dir, ec)) throw IoError(a.dir + ": not a directory");
  const std::string out = a.out.empty() ? (fs::path(a.dir) / "report.html").string() : a.out;
  check_outputs({out}, {});
  if (fs::path(out).extension() != ".html") throw IoError(out + ": the report is HTML: name it .html");
  Found f;
  scan({a.dir, out}, f);
  std::string body = images_section(f);
  body = comparisons_section(f) + body + tables_section(f);
  if (body.empty())
    throw IoError(a.dir + ": no outputs of rendeq (EXR images, compare JSON, ladder.md, convergence.md) found");
  for (const std::string& p : f.pngs) f.unused.push_back(p);  // previews of the EXRs shown, other pictures
  for (const std::string& w : f.warnings) std::fprintf(stderr, "rendeq: warning: %s\n", utf8_or_escaped(w).c_str());
  std::string notes;
  for (const std::string& w : f.warnings) notes += "<li class=\"warn\">" + escape(w) + "</li>\n";
  for (const std::string& u : f.unused) notes += "<li>not shown: " + escape(u) + "</li>\n";
  if (!notes.empty()) body += "<section><h2>Notes</h2><ul>\n" + notes + "</ul></section>\n";
  write_text(out, report::page("rendeq report: " + a.dir, body, f.images_js + "\n}"));
  std::fprintf(stderr, "%s: %zu images, %zu warnings, %zu files not shown\n", out.c_str(), f.image_ids.size(),
               f.warnings.size(), f.unused.size());
  return 0;
}

}  // namespace

Command add_report_command(CLI::App& app) {
  auto a = std::make_shared<ReportArgs>();
  auto* c = app.add_subcommand("report", "one self-contained HTML page of the outputs under DIR");
  c->add_option("DIR", a->dir, "directory of outputs of render, compare, ladder, converge")->required();
  c->add_option("-o,--output", a->out, "the page (default DIR/report.html)");
  return {c, [a] { return run(*a); }};
}

}  // namespace rendeq::cli
