// rendeq brdf-test on the command line: exit codes, did-you-mean errors, JSON output.
#include <catch2/catch.hpp>
#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include "support.hpp"

namespace {
int run(const std::string& args, const std::string& out) {
  std::string cmd = std::string(RENDEQ_BINARY) + " brdf-test " + args + " > " + out + " 2>&1";
  int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}
std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("rendeq brdf-test: exit codes, errors and JSON", "[bsdf][cli]") {
  auto dir = rendeq::test::test_temp_path("rendeq-brdf-test-cli");
  std::filesystem::create_directories(dir);
  std::string out = (dir / "out.txt").string(), js = (dir / "r.json").string();

  CHECK(run("--brdf lambert --samples 20000 --json " + js, out) == 0);
  std::string text = slurp(out);
  CHECK(text.find("lambert") != std::string::npos);
  CHECK(text.find("15 of 15 cases passed") != std::string::npos);
  auto j = nlohmann::json::parse(slurp(js));
  CHECK(j["pass"] == true);
  CHECK(j["cases"].size() == 15);
  CHECK(j["family_size"].get<int>() >= 1352);  // 1352 for the built-in list

  CHECK(run("--brdf phong --param kd=0.2 --param ks=0.3 --param shininess=50 --theta 0 45 --samples 20000", out) == 0);
  CHECK(slurp(out).find("2 of 2 cases passed") != std::string::npos);

  CHECK(run("--brdf lambrt", out) == 2);
  CHECK(slurp(out).find("did you mean 'lambert'") != std::string::npos);
  CHECK(run("--brdf phong --param shinyness=10", out) == 2);
  CHECK(slurp(out).find("did you mean 'shininess'") != std::string::npos);
  CHECK(run("--brdf phong --param kd=0.9 --param ks=0.9", out) == 2);  // kd + ks > 1
  CHECK(run("--param kd=0.5", out) == 2);                               // --param needs --brdf
  CHECK(run("--brdf phong --param kd=abc", out) == 2);
  std::filesystem::remove_all(dir);
}

TEST_CASE("rendeq brdf-test at the smallest --samples passes a correct BRDF", "[bsdf][cli]") {
  // 1000 samples: the chart shrinks from 16 x 24 cells (2.6 expected each; all pooled into one bin,
  // 0 dof and p = 0 before) to 11 x 17 (5.3 each), and the chi-square keeps ~186 dof. Fixed seed 1;
  // a correct BRDF fails a case with probability <= the Sidak per-test level (~7e-6).
  auto dir = rendeq::test::test_temp_path("rendeq-brdf-test-small");
  std::filesystem::create_directories(dir);
  std::string out = (dir / "out.txt").string(), js = (dir / "r.json").string();
  CHECK(run("--brdf lambert --samples 1000 --histograms none --json " + js, out) == 0);
  std::string text = slurp(out);
  INFO(text);
  CHECK(text.find("15 of 15 cases passed") != std::string::npos);
  CHECK(text.find("FAIL") == std::string::npos);
  CHECK(text.find("chi-square on 11 x 17 cells, not 16 x 24, so that a cell expects >= 5 samples") != std::string::npos);
  auto j = nlohmann::json::parse(slurp(js));
  CHECK(j["chart"]["rings"] == 11);
  CHECK(j["chart"]["sectors"] == 17);
  for (const auto& c : j["cases"]) {
    CHECK(c["dof"].get<double>() >= 150);  // about 1000 / 5 bins: the test has something to test
    CHECK(c["p_value"].get<double>() >= j["per_test_level"].get<double>());
  }
  // At the default count the full chart is used and nothing is said about it.
  CHECK(run("--brdf lambert --theta 30 --histograms none", out) == 0);
  CHECK(slurp(out).find("chi-square on") == std::string::npos);
  std::filesystem::remove_all(dir);
}
