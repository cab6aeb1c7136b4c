// The documentation resolves (issue 13): README.md is the front page, and every repository path,
// link, image and anchor in README.md and docs/*.md points at something that exists
// (docs/testing.md, "Documentation"; the rules: tests/docs_support.hpp). Reads the source tree only.
#include <catch2/catch.hpp>
#include <map>
#include "docs_support.hpp"

using namespace rendeq::testing::docs;

namespace {

// The packages of the PKGS=( ... ) list of scripts/install-deps.sh (a '#' starts a comment).
std::vector<std::string> installed_packages(const std::vector<std::string>& script) {
  std::vector<std::string> pkgs;
  bool in = false;
  for (const std::string& line : script) {
    if (line.rfind("PKGS=(", 0) == 0) { in = true; continue; }
    if (in && line.rfind(")", 0) == 0) break;
    if (!in) continue;
    std::istringstream words(line.substr(0, line.find('#')));
    for (std::string w; words >> w;) pkgs.push_back(w);
  }
  return pkgs;
}

// How README.md names each Debian package (a package missing here is a failure: add it, and name it).
const std::map<std::string, std::string> kReadmeName = {
    {"build-essential", "build-essential"}, {"cmake", "CMake"}, {"pkg-config", "pkg-config"},
    {"libembree-dev", "Embree 3"}, {"libopenexr-dev", "OpenEXR 3.1"}, {"libglm-dev", "GLM"},
    {"libtbb-dev", "oneTBB"}, {"catch2", "Catch2 v2"}, {"nlohmann-json3-dev", "nlohmann-json"},
    {"libtinyobjloader-dev", "tinyobjloader"}, {"libcli11-dev", "CLI11"}, {"libassimp-dev", "Assimp"},
    {"libpng-dev", "libpng"}, {"libpcg-cpp-dev", "pcg-cpp"}, {"libbenchmark-dev", "Google Benchmark"},
    {"libstb-dev", "stb_image"}, {"libopenmpi-dev", "OpenMPI"}, {"openmpi-bin", "OpenMPI"},
    {"python3", "Python 3"}, {"python3-matplotlib", "matplotlib"}, {"python3-numpy", "numpy"},
    {"pybind11-dev", "pybind11"}, {"python3-pybind11", "pybind11"}, {"python3-pytest", "pytest"},
    {"python3-setuptools", "setuptools"}, {"python3-pip", "pip"}, {"python3-wheel", "wheel"}, {"chromium", "Chromium"},
    {"clang", "clang"}, {"libclang-rt-14-dev", "libclang-rt-14-dev"}};

// The README's paragraph of dependencies: from "Both install their dependencies" to the empty line.
std::string dependency_paragraph(const std::vector<std::string>& readme) {
  std::string par;
  bool in = false;
  for (const std::string& l : readme) {
    if (l.rfind("Both install their dependencies", 0) == 0) in = true;
    if (in && l.empty()) break;
    if (in) par += l + " ";
  }
  return par;
}

// The packages of `pkgs` that the paragraph does not name (or that have no README name).
std::vector<std::string> unnamed(const std::vector<std::string>& pkgs, const std::string& paragraph) {
  std::vector<std::string> out;
  for (const std::string& p : pkgs) {
    const auto it = kReadmeName.find(p);
    if (it == kReadmeName.end()) out.push_back(p + " (no README name in tests/test_docs.cpp's table)");
    else if (paragraph.find(it->second) == std::string::npos) out.push_back(p + " (\"" + it->second + "\")");
  }
  return out;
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

TEST_CASE("docs: README.md names every package scripts/install-deps.sh installs", "[docs]") {
  const std::vector<std::string> pkgs = installed_packages(read_lines(kRoot / "scripts" / "install-deps.sh"));
  const std::string paragraph = dependency_paragraph(read_lines(kRoot / "README.md"));
  CHECK(pkgs.size() > 20);  // the list is found
  for (const std::string& p : unnamed(pkgs, paragraph)) FAIL_CHECK("README.md does not name " << p);
  // The check fails when a name is missing or a package is new.
  CHECK(unnamed({"libassimp-dev", "libfoo-dev"}, "Embree 3") ==
        std::vector<std::string>{"libassimp-dev (\"Assimp\")", "libfoo-dev (no README name in tests/test_docs.cpp's table)"});
  CHECK(installed_packages({"X=1", "PKGS=(", "  a b  # c d", "e", ")", "f"}) == std::vector<std::string>{"a", "b", "e"});
}
