// The documentation resolves (issue 13): README.md is the front page, and every repository path,
// link, image and anchor in README.md and docs/*.md points at something that exists
// (docs/testing.md, "Documentation"; the rules: tests/docs_support.hpp). Reads the source tree only.
#include <catch2/catch.hpp>
#include "docs_support.hpp"

using namespace rendeq::testing::docs;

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
