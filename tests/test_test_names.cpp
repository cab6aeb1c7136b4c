// Every test case runs under ctest: catch_discover_tests registers each name as its own ctest test
// and runs the binary with that name as the test spec. A name holding ';' is split by CMake into two
// specs that match nothing, and Catch2 v2 exits 0 when nothing matched ("No tests ran"), so the test
// passed without running (ten did, found 2026-12-17); a name starting with '-' is read as an option.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include "support.hpp"

using namespace rendeq::test;

TEST_CASE("every test case name survives ctest's discovery: no semicolon, no leading dash", "[docs][tests]") {
  const std::regex name(R"re(TEST_CASE\(\s*"([^"]*)")re");
  int seen = 0;
  for (const auto& e : std::filesystem::directory_iterator(source_path("tests"))) {
    if (e.path().extension() != ".cpp") continue;
    std::ifstream f(e.path());
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    for (std::sregex_iterator it(text.begin(), text.end(), name), end; it != end; ++it) {
      const std::string n = (*it)[1].str();
      ++seen;
      INFO(e.path().filename().string() << ": \"" << n << "\"");
      CHECK(n.find(';') == std::string::npos);
      CHECK((n.empty() || n[0] != '-'));
    }
  }
  CHECK(seen > 200);  // the scan found the suite
}
