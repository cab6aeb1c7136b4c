// The code cites the docs by page and heading, and every citation resolves (docs/testing.md,
// "Documentation"; the rule: tests/docs_support.hpp). Reads the source tree only.
#include <catch2/catch.hpp>
#include "docs_support.hpp"

using namespace rendeq::testing::docs;

TEST_CASE("docs: the citation rule", "[docs]") {
  const std::string d = "docs/", readme = "READ" "ME";  // split: this file's own text cites nothing
  auto c = citations("// (" + d + "a.md, \"X y\" and \"Z\"; " + d + "b.md, \"W\")");
  REQUIRE(c.size() == 2);
  CHECK(c[0].page == "a");
  CHECK(c[0].sections == std::vector<std::string>{"X y", "Z"});
  CHECK(c[1].sections == std::vector<std::string>{"W"});
  c = citations("\"help (" + d + "a.md, \\\"X\\\", \\\"Y\\\")\"");  // in a string literal
  REQUIRE(c.size() == 1);
  CHECK(c[0].sections == std::vector<std::string>{"X", "Y"});
  CHECK(citations("see " + d + "a.md, the page, and " + d + "b.md").empty());
  c = citations("// (" + d + "a.md, \"X and");
  REQUIRE(c.size() == 1);
  CHECK(c[0].problem.find("not closed") != std::string::npos);
  CHECK(cites_readme("// (" + readme + ", \"X\")"));
  CHECK(cites_readme("// (" + readme + " \"X\")"));
  CHECK(cites_readme("\"(" + readme + ", \\\"X\\\")\""));
  CHECK(cites_readme("// (" + readme + "; issue 12)"));
  CHECK(cites_readme("// checkpoints (" + readme + ","));
  CHECK_FALSE(cites_readme("# The " + readme + "'s first command; " + readme + ".md"));
  const auto h = headings({"# A b", "```", "# not a heading", "```", "**Run in.** text",
                           "- <a id=\"x\"></a>**Item** (y)", "text **not** a heading", "  **indented** no"});
  CHECK(h == std::set<std::string>{"A b", "Run in", "Item"});
  CHECK(comment_text("   // x // y") == "x // y");
  CHECK(comment_text("# x") == "x");
  CHECK(comment_text(" * x") == "x");
  int checked = 0;
  const std::vector<std::string> lines = {"// (" + d + "effects.md, \"Effect plan\")",
                                          "// (" + d + "effects.md, \"Effect plans\")",
                                          "// " + d + "nowhere.md",
                                          "// (" + readme + ", \"Effect plan\")",
                                          "// (" + d + "effects.md, \"The effect",
                                          "// ladder\"), (" + d + "effects.md,",
                                          "// \"Effect plan\" and \"Effect ladder\")",
                                          "// (" + d + "effects.md, \"Effect"};
  const auto p = citation_problems("f.cpp", lines, checked);
  CHECK(checked == 5);
  CHECK(p == std::vector<std::string>{"f.cpp:2: docs/effects.md has no heading \"Effect plans\"",
                                      "f.cpp:3: " + d + "nowhere.md does not exist",
                                      "f.cpp:4: cites the README; cite the docs page that holds the section",
                                      "f.cpp:6: docs/effects.md has no heading \"Effect ladder\"",
                                      "f.cpp:8: citation of docs/effects.md: the section's quote is not closed"});
}

TEST_CASE("docs: every docs citation in the code names a page and a heading in it, none cites the README",
          "[docs]") {
  int checked = 0;
  std::vector<std::string> problems;
  for (const auto& f : source_files()) {
    const std::string name = rel(f);
    for (const auto& p : citation_problems(name, read_lines(f), checked)) problems.push_back(p);
  }
  for (const auto& p : problems) FAIL_CHECK(p);
  CHECK(problems.empty());
  CHECK(checked > 50);  // the rule finds the citations (it is not silently matching nothing)
}
