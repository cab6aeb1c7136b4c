// rendeq report DIR -o report.html: the outputs of render, compare, ladder and converge under DIR on
// one self-contained page (docs/report.md, "The HTML report"; the page itself: report_page.hpp).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <sstream>
#include <nlohmann/json.hpp>
#include "cli/commands.hpp"
#include "cli/report_page.hpp"
#include "rendeq/io/output.hpp"

namespace rendeq::cli {

namespace {

namespace fs = std::filesystem;
struct ReportArgs {
  std::string dir, out;
};

// What the report found under DIR, and what it could not use (said on the page and on stderr).
struct Found {
  std::map<std::string, std::string> image_ids;  // EXR path -> id in the page's images
  nlohmann::json data = {{"images", nlohmann::json::object()}, {"groups", nlohmann::json::array()},
                         {"comparisons", nlohmann::json::array()}, {"tables", nlohmann::json::array()},
                         {"notes", nlohmann::json::array()}};  // the page's data (report_template.html)
  std::vector<std::string> exrs, compares, tables, pngs, markdown;
  std::vector<std::string> warnings, unused;
  std::set<std::string> shown_tables;  // the ladder.json and summary.json shown (paths as found)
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
    else if (name == "ladder.json") f.tables.push_back(s);
    else if (ext == ".json") f.compares.push_back(s);  // checked below: compare metrics, converge's summary
    else if (name == "ladder.md" || name == "convergence.md") f.markdown.push_back(s);  // its JSON is read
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

// Inlines every RGB EXR, grouped by directory; one that is not (a partial render, a checkpoint) is a warning.
void images(Found& f) {
  std::string dir;
  for (const std::string& path : f.exrs) {
    std::map<std::string, std::string> attrs;
    Image img;
    try {
      img = read_exr(path, "", &attrs);
    } catch (const std::exception& e) {
      f.warnings.push_back(std::string(e.what()) + " (not shown)");
      continue;
    }
    const std::string id = "i" + std::to_string(f.image_ids.size()), name = fs::path(path).filename().string();
    f.image_ids[fs::weakly_canonical(path).string()] = id;
    f.data["images"][id] = {{"name", name}, {"w", img.width}, {"h", img.height}, {"data", report::half_base64(img)}};
    const std::string parent = fs::path(path).parent_path().string();
    if (f.data["groups"].empty() || parent != dir)
      f.data["groups"].push_back({{"dir", parent}, {"figures", nlohmann::json::array()}}), dir = parent;
    f.data["groups"].back()["figures"].push_back(
        {{"id", id}, {"name", name},
         {"caption", std::to_string(img.width) + "x" + std::to_string(img.height) + " " + caption_of(attrs)}});
  }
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

nlohmann::json metrics_table(const nlohmann::json& js) {
  nlohmann::json t = {{"header", {"channel", "RMSE", "rel. RMSE", "relMSE", "MAE", "PSNR (dB)"}},
                      {"rows", nlohmann::json::array()}};
  auto row = [&](const std::string& name, const nlohmann::json& s) {
    std::vector<std::string> r{name};
    for (const char* k : {"rmse", "rel_rmse", "relmse", "mae", "psnr"}) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", s.value(k, 0.0));
      r.push_back(s.contains(k) && s[k].is_number() ? buf : "inf");
    }
    t["rows"].push_back(r);
  };
  for (const char* c : {"R", "G", "B"})
    if (js.contains("channels") && js["channels"].contains(c)) row(c, js["channels"][c]);
  row("overall", js["overall"]);
  return t;
}

// One comparison: the swipe/flip between the image and its reference, the metrics, the error map. What
// can throw (a value of the wrong type: nlohmann::json::exception) comes before any change to `f`.
void comparison(Found& f, const std::string& json_path, const nlohmann::json& js) {
  const nlohmann::json table = metrics_table(js);
  const std::string image = js.value("image", ""), ref = js.value("reference", "");
  const bool has_heatmap = js.contains("heatmap") && js["heatmap"].is_object();
  const std::string heatmap = has_heatmap ? js["heatmap"].value("file", "") : "";
  const std::string heatmap_error = has_heatmap ? js["heatmap"].value("error", "") : "";
  const double heatmap_max = has_heatmap ? js["heatmap"].value("max", 0.0) : 0.0;
  const std::string a = locate(f, image, json_path), b = locate(f, ref, json_path);
  nlohmann::json c = {{"title", (image.empty() ? "?" : image) + " against " + (ref.empty() ? "?" : ref)},
                      {"a", nullptr}, {"b", nullptr}, {"heatmap", nullptr}, {"metrics", table}};
  if (f.image_ids.count(a) && f.image_ids.count(b)) c["a"] = f.image_ids[a], c["b"] = f.image_ids[b];
  else f.warnings.push_back(json_path + ": its images are not among the EXRs shown: metrics only");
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
      c["heatmap"] = {{"uri", uri}, {"caption", "error map: " + heatmap_error + ", colour bar from 0 to " + scale}};
      f.pngs.erase(std::remove_if(f.pngs.begin(), f.pngs.end(), [&](const std::string& p) {
                     return fs::weakly_canonical(p).string() == h;
                   }), f.pngs.end());
    }
  }
  f.data["comparisons"].push_back(c);
}

// The blocks of converge's summary.json (a "blocks" array of objects): its tables are shown.
bool convergence_summary(const nlohmann::json& js) {
  return js.is_object() && js.contains("series") && js.contains("blocks") && js["blocks"].is_array();
}

// A JSON that is neither a compare JSON nor converge's summary (a render's stats, ...) is not shown.
void comparisons(Found& f) {
  for (const std::string& path : f.compares) {
    nlohmann::json js;
    try {
      js = nlohmann::json::parse(read_file(path));
    } catch (const nlohmann::json::exception& e) {
      f.warnings.push_back(path + ": not JSON (" + e.what() + ")");
      continue;
    }
    if (convergence_summary(js)) {
      f.tables.push_back(path);
      continue;
    }
    if (!js.is_object() || !js.contains("overall") || !js.contains("image")) {
      f.unused.push_back(path);
      continue;
    }
    try {
      comparison(f, path, js);
    } catch (const nlohmann::json::exception& e) {
      std::string what = e.what();  // "[json.exception.type_error.302] type must be number, but is string"
      if (what.rfind("[json.exception.", 0) == 0 && what.find("] ") != std::string::npos) what = what.substr(what.find("] ") + 2);
      f.warnings.push_back(path + ": not a compare JSON as rendeq writes it (" + what + "): skipped");
    }
  }
}

// The text blocks of a JSON: paragraphs ({"text"}) and tables ({"header", "rows"}) of strings; anything
// else is a warning and the section is not shown.
nlohmann::json text_blocks(const nlohmann::json& js) {
  const nlohmann::json& bs = js.at("blocks");
  if (!bs.is_array()) throw std::invalid_argument("\"blocks\" is not an array");
  auto strings = [](const nlohmann::json& a) {
    if (!a.is_array()) return false;
    for (const auto& s : a) if (!s.is_string()) return false;
    return true;
  };
  nlohmann::json out = nlohmann::json::array();
  for (const auto& b : bs) {
    if (b.is_object() && b.contains("text") && b["text"].is_string()) out.push_back({{"text", b["text"]}});
    else if (b.is_object() && strings(b.value("header", nlohmann::json())) && b.value("rows", nlohmann::json()).is_array()) {
      for (const auto& r : b["rows"]) if (!strings(r)) throw std::invalid_argument("a row is not an array of strings");
      out.push_back({{"header", b["header"]}, {"rows", b["rows"]}});
    } else {
      throw std::invalid_argument("a block is neither {\"text\"} nor {\"header\", \"rows\"}");
    }
  }
  return out;
}

// ladder.json and converge's summary.json as tables, with the images beside them (error maps, the
// strip, the plot).
void tables(Found& f) {
  std::sort(f.tables.begin(), f.tables.end());
  for (const std::string& t : f.tables) {
    const fs::path dir = fs::path(t).parent_path();
    const bool ladder = fs::path(t).filename() == "ladder.json";
    nlohmann::json blocks;
    try {
      blocks = text_blocks(nlohmann::json::parse(read_file(t)));
    } catch (const std::exception& e) {  // nlohmann::json::exception, std::invalid_argument
      f.warnings.push_back(t + ": not a " + (ladder ? "ladder" : "converge summary") + " JSON as rendeq writes it (" +
                           e.what() + "): skipped");
      continue;
    }
    nlohmann::json section = {{"heading", std::string(ladder ? "Effect ladder" : "Convergence") + ": " + dir.string()},
                              {"blocks", blocks}, {"figures", nlohmann::json::array()}};
    std::vector<std::string> rest;
    for (const std::string& p : f.pngs) {
      const std::string name = fs::path(p).filename().string();
      const bool mine = fs::path(p).parent_path() == dir &&
                        (ladder ? name.find("-error.png") != std::string::npos || name == "ladder-strip.png"
                                : name == "convergence.png");
      if (!mine) rest.push_back(p);
      else section["figures"].push_back({{"name", name}, {"uri", report::png_data_uri(p)},
                                         {"wide", name == "ladder-strip.png" || !ladder}});
    }
    f.pngs = rest;
    f.data["tables"].push_back(section);
    f.shown_tables.insert(t);
  }
  for (const std::string& md : f.markdown) {  // shown as its JSON, else not shown
    const fs::path p(md);
    if (!f.shown_tables.count((p.parent_path() / (p.filename() == "ladder.md" ? "ladder.json" : "summary.json")).string()))
      f.unused.push_back(md);
  }
}

int run(const ReportArgs& a) {
  std::error_code ec;
  if (!fs::is_directory(a.dir, ec)) throw IoError(a.dir + ": not a directory");
  const std::string out = a.out.empty() ? (fs::path(a.dir) / "report.html").string() : a.out;
  check_outputs({out}, {});
  if (fs::path(out).extension() != ".html") throw IoError(out + ": the report is HTML: name it .html");
  Found f;
  scan({a.dir, out}, f);
  images(f);
  comparisons(f);
  tables(f);
  if (f.image_ids.empty() && f.data["comparisons"].empty() && f.data["tables"].empty())
    throw IoError(a.dir + ": no outputs of rendeq (EXR images, compare JSON, ladder.json, converge's summary.json) found");
  for (const std::string& p : f.pngs) f.unused.push_back(p);  // previews of the EXRs shown, other pictures
  for (const std::string& w : f.warnings) std::fprintf(stderr, "rendeq: warning: %s\n", utf8_or_escaped(w).c_str());
  for (const std::string& w : f.warnings) f.data["notes"].push_back({{"warn", true}, {"text", w}});
  for (const std::string& u : f.unused) f.data["notes"].push_back({{"warn", false}, {"text", u}});
  f.data["title"] = "rendeq report: " + a.dir;
  write_text(out, report::page(f.data));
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
