// The documentation resolves (issue 13): README.md is the front page, and every repository path,
// link, image and anchor in README.md and docs/*.md points at something that exists
// (docs/testing.md, "Documentation"). Reads the source tree only.
//
// The rule for a repository path mentioned in the text (in backticks, in a code block or bare): a
// token that starts, at a word boundary, with one of the tracked top-level directories and a '/'
// (kTopDirs), or is README.md or CMakeLists.txt, and ends at white space or one of `'"()[]|;,:=.
// It is relative to the repository root, wherever it is written. Outputs and user files (out/...,
// build/..., part-*.exr, mesh.obj) do not start with a tracked directory and are not references.
// Skipped as patterns or placeholders: a token with * { } < > $ "..." or "…", and one with a
// component whose stem is all capitals (NAME.hpp, DIR), README excepted.
// A markdown link or image, [text](target) or ![alt](target), outside code: a target that is not a
// URL is relative to the page that holds it and must exist; a #anchor must be a heading of the
// target page (GitHub's rule: lowercase, spaces to '-', punctuation other than '-' and '_' dropped,
// "-1", "-2" for repeats) or an explicit <a id="..."> in it.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = RENDEQ_SOURCE_DIR;
const std::vector<std::string> kTopDirs = {"docs",  "scripts",   "scenes", "tests", "include",
                                           "src",   "reference", "fuzz",   ".ci"};
const std::vector<std::string> kTopFiles = {"README.md", "CMakeLists.txt"};

std::vector<std::string> read_lines(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  REQUIRE(in);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

bool is_fence(const std::string& line) { return line.rfind("```", 0) == 0; }

bool is_terminator(char c) {
  return std::isspace(static_cast<unsigned char>(c)) || std::string_view("`'\"()[]|;,:=").find(c) !=
                                                            std::string_view::npos;
}

// A token may start here: at the start of the line or after a character that cannot be part of a
// path (so "../scripts/x", "a/tests/x" and "https://x/src/y" do not yield "scripts/x", "tests/x", "src/y").
bool at_boundary(const std::string& s, std::size_t i) {
  if (i == 0) return true;
  const unsigned char c = static_cast<unsigned char>(s[i - 1]);
  return !(std::isalnum(c) || c == '_' || c == '.' || c == '/' || c == '-' || c == '~' || c == '$' ||
           c >= 0x80);
}

bool placeholder(const std::string& t) {
  if (t.find_first_of("*{}<>$") != std::string::npos) return true;
  if (t.find("...") != std::string::npos || t.find("\xE2\x80\xA6") != std::string::npos) return true;
  std::stringstream ss(t);
  for (std::string comp; std::getline(ss, comp, '/');) {
    const std::string stem = comp.substr(0, comp.find('.'));
    if (stem.size() >= 2 && stem != "README" &&
        std::all_of(stem.begin(), stem.end(), [](char c) { return std::isupper(static_cast<unsigned char>(c)) || c == '_'; }))
      return true;
  }
  return false;
}

// The repository paths a line mentions, by the rule above.
std::vector<std::string> repo_paths(const std::string& line) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (!at_boundary(line, i)) continue;
    bool starts = false;
    for (const auto& d : kTopDirs)
      if (line.compare(i, d.size() + 1, d + "/") == 0) starts = true;
    for (const auto& f : kTopFiles)
      if (line.compare(i, f.size(), f) == 0 && (i + f.size() == line.size() || is_terminator(line[i + f.size()]) || line[i + f.size()] == '.'))
        starts = true;
    if (!starts) continue;
    std::size_t j = i;
    while (j < line.size() && !is_terminator(line[j])) ++j;
    std::string tok = line.substr(i, j - i);
    i = j;
    if (placeholder(tok)) continue;
    while (!tok.empty() && tok.back() == '.') tok.pop_back();  // the end of a sentence
    out.push_back(tok);
  }
  return out;
}

// GitHub's anchor of a heading's text.
std::string slug(const std::string& heading) {
  std::string s;
  for (char ch : heading) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '-' || c == '_' || c >= 0x80)  // non-ASCII letters are kept
      s += static_cast<char>(std::tolower(c));
    else if (c == ' ')
      s += '-';
  }
  return s;
}

// The line with its inline code spans blanked (a [x](y) inside backticks is not a link).
std::string without_code_spans(const std::string& line) {
  std::string s = line;
  std::size_t i = 0;
  while ((i = s.find('`', i)) != std::string::npos) {
    std::size_t n = 1;
    while (i + n < s.size() && s[i + n] == '`') ++n;
    const std::size_t end = s.find(std::string(n, '`'), i + n);
    if (end == std::string::npos) break;
    std::fill(s.begin() + static_cast<std::ptrdiff_t>(i), s.begin() + static_cast<std::ptrdiff_t>(end + n), ' ');
    i = end + n;
  }
  return s;
}

struct Link {
  std::string target;
  int line;
};

// The targets of [text](target) and ![alt](target) outside code.
std::vector<Link> links(const std::vector<std::string>& lines) {
  std::vector<Link> out;
  bool fence = false;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    if (is_fence(lines[n])) fence = !fence;
    if (fence || is_fence(lines[n])) continue;
    const std::string s = without_code_spans(lines[n]);
    for (std::size_t i = 0; (i = s.find("](", i)) != std::string::npos; i += 2) {
      const std::size_t end = s.find(')', i + 2);
      if (end == std::string::npos) break;
      out.push_back({s.substr(i + 2, end - i - 2), static_cast<int>(n + 1)});
    }
  }
  return out;
}

// The anchors of a page: its headings' slugs (outside code) and explicit <a id="..."> / <a name="...">.
std::set<std::string> anchors(const std::vector<std::string>& lines) {
  std::set<std::string> out;
  std::map<std::string, int> seen;
  bool fence = false;
  for (const auto& line : lines) {
    if (is_fence(line)) { fence = !fence; continue; }
    if (fence) continue;
    std::size_t h = 0;
    while (h < line.size() && line[h] == '#') ++h;
    if (h >= 1 && h <= 6 && h < line.size() && line[h] == ' ') {
      const std::string base = slug(line.substr(h + 1));
      const int k = seen[base]++;
      out.insert(k == 0 ? base : base + "-" + std::to_string(k));
    }
    for (const char* attr : {"<a id=\"", "<a name=\""}) {
      for (std::size_t i = 0; (i = line.find(attr, i)) != std::string::npos;) {
        i += std::string(attr).size();
        const std::size_t end = line.find('"', i);
        if (end == std::string::npos) break;
        out.insert(line.substr(i, end - i));
      }
    }
  }
  return out;
}

std::vector<fs::path> doc_files() {
  std::vector<fs::path> files = {kRoot / "README.md"};
  std::vector<fs::path> pages;
  for (const auto& e : fs::directory_iterator(kRoot / "docs"))
    if (e.is_regular_file() && e.path().extension() == ".md") pages.push_back(e.path());
  std::sort(pages.begin(), pages.end());
  files.insert(files.end(), pages.begin(), pages.end());
  return files;
}

std::string rel(const fs::path& p) { return p.lexically_relative(kRoot).generic_string(); }

bool is_url(const std::string& t) {
  return t.rfind("http://", 0) == 0 || t.rfind("https://", 0) == 0 || t.rfind("mailto:", 0) == 0;
}

// Every broken reference and link of a page, as "FILE:LINE: problem".
std::vector<std::string> problems_of(const fs::path& file, const std::vector<std::string>& lines, int& checked) {
  std::vector<std::string> problems;
  const std::string name = rel(file);
  for (std::size_t n = 0; n < lines.size(); ++n)
    for (const auto& p : repo_paths(lines[n])) {
      ++checked;
      if (!fs::exists(kRoot / p))
        problems.push_back(name + ":" + std::to_string(n + 1) + ": '" + p + "' does not exist in the repository");
    }
  for (const auto& l : links(lines)) {
    if (is_url(l.target)) continue;
    ++checked;
    const std::size_t hash = l.target.find('#');
    const std::string path = l.target.substr(0, hash);
    const std::string anchor = hash == std::string::npos ? "" : l.target.substr(hash + 1);
    const fs::path target = path.empty() ? file : (file.parent_path() / path).lexically_normal();
    const std::string where = name + ":" + std::to_string(l.line) + ": link '" + l.target + "': ";
    if (!fs::exists(target)) {
      problems.push_back(where + rel(target) + " does not exist");
      continue;
    }
    if (anchor.empty()) continue;
    if (target.extension() != ".md") {
      problems.push_back(where + "an anchor into a file that is not a markdown page");
      continue;
    }
    const auto a = anchors(path.empty() ? lines : read_lines(target));
    if (!a.count(anchor)) problems.push_back(where + "no heading or <a id> '" + anchor + "' in " + rel(target));
  }
  return problems;
}

}  // namespace

TEST_CASE("docs: the reference rule and GitHub's anchors", "[docs]") {
  using V = std::vector<std::string>;
  CHECK(repo_paths("see `scripts/bench.py`, scenes/furnace.json. and (tests/test_oracles.cpp)") ==
        V{"scripts/bench.py", "scenes/furnace.json", "tests/test_oracles.cpp"});
  CHECK(repo_paths("out/cb.exr build/rendeq part-*.exr mesh.obj `tests/test_bsdf_*.cpp`").empty());
  CHECK(repo_paths("reference/NAME.exr include/rendeq/bsdf/<name>.hpp fuzz/corpus/{scene,obj}/ src/...").empty());
  CHECK(repo_paths("../scripts/x.py https://example.org/src/y a/tests/z").empty());
  CHECK(repo_paths("`README.md` and CMakeLists.txt; .ci/run") == V{"README.md", "CMakeLists.txt", ".ci/run"});
  CHECK(slug("Robustness: hard cases and bad input") == "robustness-hard-cases-and-bad-input");
  CHECK(slug("kd + ks > 1 and `\"renormalize\"`") == "kd--ks--1-and-renormalize");
  CHECK(slug("Local models (the classic course models)") == "local-models-the-classic-course-models");
  const auto a = anchors({"# A b", "```", "# not a heading", "```", "## A b", "<a id=\"x-y\"></a>text"});
  CHECK(a == std::set<std::string>{"a-b", "a-b-1", "x-y"});
  const auto l = links({"[a](b.md#c) `[no](link)` ![i](figures/p.png)", "```", "[no](link)", "```"});
  REQUIRE(l.size() == 2);
  CHECK(l[0].target == "b.md#c");
  CHECK(l[1].target == "figures/p.png");
}

TEST_CASE("docs: every path, link, image and anchor in README.md and docs/*.md resolves", "[docs]") {
  int checked = 0;
  std::vector<std::string> problems;
  for (const auto& f : doc_files()) {
    const auto p = problems_of(f, read_lines(f), checked);
    problems.insert(problems.end(), p.begin(), p.end());
  }
  for (const auto& p : problems) FAIL_CHECK(p);
  CHECK(problems.empty());
  CHECK(checked > 100);  // the rule finds the references (it is not silently matching nothing)
}

TEST_CASE("docs: README.md is the front page", "[docs]") {
  const auto lines = read_lines(kRoot / "README.md");
  INFO("README.md has " << lines.size() << " lines");
  CHECK(lines.size() < 250);
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  // The two commands, byte for byte: CI (.ci/run) runs exactly the README's test command.
  const std::string commands =
      "## The two commands (fresh Debian 12 machine)\n"
      "\n"
      "```sh\n"
      "scripts/demo.sh    # installs dependencies, builds build/rendeq, renders the demo into out/\n"
      "scripts/test.sh    # installs what is missing, builds, runs the whole test suite (ctest), then the\n"
      "                   # AddressSanitizer/UBSan subset and brief fuzz runs (scripts/ci-extra.sh)\n"
      "```\n";
  CHECK(text.find(commands) != std::string::npos);
  // Every docs page is linked from the front page.
  for (const auto& f : doc_files()) {
    if (f.parent_path().filename() != "docs") continue;
    const std::string link = "](docs/" + f.filename().string();
    INFO("README.md does not link " << rel(f));
    CHECK(text.find(link) != std::string::npos);
  }
}
