// The layers of docs/layout.md hold: every #include "rendeq/X/..." in include/ and src/ goes to the
// file's own layer or to one below it (a lower rank in the table of docs/layout.md, which this test
// reads: the table is the one statement of the order), never to a higher one nor to a peer of the
// same rank. Every file of include/ and src/ lies in a layer.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>
#include "support.hpp"

using namespace rendeq::test;
namespace fs = std::filesystem;

namespace {

std::string text_of(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct Layer {
  std::string name;
  int rank = 0;
};

// The table of docs/layout.md: rows "| rank | layer | dir/, dir/ | what |"; each directory to its layer.
std::map<std::string, Layer> read_layers(const std::string& markdown) {
  std::map<std::string, Layer> dirs;
  std::istringstream in(markdown);
  const std::regex row(R"(^\|\s*(\d+)\s*\|\s*([a-z_]+)\s*\|([^|]*)\|)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, row)) continue;
    std::istringstream list(m[3].str());
    for (std::string d; std::getline(list, d, ',');) {
      d.erase(0, d.find_first_not_of(" \t"));
      d.erase(d.find_last_not_of(" \t") + 1);
      if (!d.empty()) dirs[d] = Layer{m[2].str(), std::stoi(m[1].str())};
    }
  }
  return dirs;
}

// The layer of a path relative to the source root: its longest directory prefix in the table.
const Layer* layer_of(const std::map<std::string, Layer>& dirs, const std::string& rel) {
  const Layer* best = nullptr;
  std::size_t len = 0;
  for (const auto& [d, l] : dirs)
    if (rel.compare(0, d.size(), d) == 0 && d.size() > len) best = &l, len = d.size();
  return best;
}

// "" if a file of layer `from` may include a header of layer `to`, else why not.
std::string include_problem(const Layer& from, const Layer& to) {
  if (to.name == from.name || to.rank < from.rank) return "";
  return from.name + " (rank " + std::to_string(from.rank) + ") includes " + to.name + " (rank " +
         std::to_string(to.rank) + (to.rank == from.rank ? ", a peer)" : ", a higher layer)");
}

// Every violation under the source root `root` ("FILE:LINE: from includes to").
std::vector<std::string> violations(const fs::path& root, const std::map<std::string, Layer>& dirs, int& files,
                                    int& includes) {
  std::vector<std::string> bad;
  const std::regex inc(R"(^\s*#\s*include\s*"rendeq/([a-z_]+)/[^"]*")");
  for (const char* top : {"include", "src"})
    for (const auto& e : fs::recursive_directory_iterator(root / top)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".h")) continue;
      const std::string rel = fs::relative(e.path(), root).generic_string();
      const Layer* from = layer_of(dirs, rel);
      if (!from) {
        bad.push_back(rel + ": in no layer of docs/layout.md");
        continue;
      }
      ++files;
      std::ifstream f(e.path());
      int n = 0;
      for (std::string line; std::getline(f, line);) {
        ++n;
        std::smatch m;
        if (!std::regex_search(line, m, inc)) continue;
        ++includes;
        const Layer* to = layer_of(dirs, "include/rendeq/" + m[1].str() + "/");
        const std::string why = to ? include_problem(*from, *to) : "includes rendeq/" + m[1].str() + "/, in no layer";
        if (!why.empty()) bad.push_back(rel + ":" + std::to_string(n) + ": " + why);
      }
    }
  return bad;
}

}  // namespace

TEST_CASE("the include graph follows the layers of docs/layout.md", "[layers][docs]") {
  const std::map<std::string, Layer> dirs = read_layers(text_of(source_path("docs/layout.md")));
  REQUIRE(dirs.size() >= 20);  // the table was read (two directories for most of its 12 layers)
  int files = 0, includes = 0;
  const std::vector<std::string> bad = violations(fs::path(source_path("")), dirs, files, includes);
  std::string all;
  for (const std::string& b : bad) all += b + "\n";
  INFO(files << " files, " << includes << " includes of rendeq headers; violations:\n" << all);
  CHECK(files > 150);  // the scan found the tree (158 files, 290 includes when written)
  CHECK(includes > 250);
  CHECK(bad.empty());
}

TEST_CASE("the layer rule refuses an include upwards and between peers", "[layers]") {
  const std::map<std::string, Layer> dirs = read_layers(text_of(source_path("docs/layout.md")));
  const auto at = [&](const std::string& rel) {
    const Layer* l = layer_of(dirs, rel);
    REQUIRE(l);
    return *l;
  };
  // io's stats JSON once included integrators/render.hpp, scene its EXR reader: both directions named.
  CHECK(include_problem(at("src/io/x.cpp"), at("include/rendeq/integrators/")) != "");
  CHECK(include_problem(at("src/scene/x.cpp"), at("include/rendeq/io/")) == "");
  CHECK(include_problem(at("src/io/x.cpp"), at("include/rendeq/input/")) == "");
  CHECK(include_problem(at("src/python/x.cpp"), at("src/cli/")) != "");  // peers
  CHECK(include_problem(at("src/bsdftest/x.cpp"), at("include/rendeq/bsdf/")) == "");
  CHECK(at("src/scene/x.cpp").rank < at("src/app/x.cpp").rank);
}
