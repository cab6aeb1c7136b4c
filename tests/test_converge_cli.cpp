// rendeq converge end to end: CSV, table, plot; BSDF sampling reported biased with point lights; the
// local models as single points; both samplers compared as separate series; a bad sampler name.
// Every run works inside its own temporary directory (the cached reference goes to its .cache/).
#include <sys/wait.h>
#include <unistd.h>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include "support.hpp"

using namespace rendeq::test;
namespace fs = std::filesystem;

namespace {

// A fresh directory of this test process; removed when the case ends.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() / ("rendeq-test-converge-" + tag + "-" + std::to_string(getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// Runs `rendeq converge ARGS` inside `dir`; stdout and stderr go to dir/log. Returns the exit code.
int converge(const fs::path& dir, const std::string& args) {
  std::string cmd = "cd '" + dir.string() + "' && " + RENDEQ_BINARY + " converge " + args + " > '" +
                    (dir / "log").string() + "' 2>&1";
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("converge writes CSV, table and plot, and reports a biased estimator", "[converge][cli]") {
  TempDir t("one");
  fs::path d = t.path / "out";
  REQUIRE(converge(t.path, source_path("scenes/effects/delta-lights.json") + " -o " + d.string() +
                               " --resolution 16x16 --max-spp 8 --ref-spp 64") == 0);
  const std::string c = slurp(d / "convergence.csv"), m = slurp(d / "convergence.md");
  // One sampler (the default, sobol): the series keep the estimators' names.
  CHECK_THAT(c, Catch::StartsWith("series,estimator,sampler,spp,seconds,rmse,relmse,rel_rmse\n"));
  for (const char* e : {"\nbsdf,bsdf,sobol,1,", "\nnee,nee,sobol,8,", "\nmis,mis,sobol,4,", "\nlocal-flat,local-flat,sobol,",
                        "\nlocal-phong,"})
    CHECK_THAT(c, Catch::Contains(e));
  CHECK_THAT(m, Catch::Contains("| bsdf | sobol | not fitted") && Catch::Contains("biased: misses light from point"));
  // A slope is fitted for mis (against log time: at 16x16 pixels the times are milliseconds, so its
  // value and even its sign follow the machine's load; ctest -j2 on a busy machine gave a positive one).
  CHECK_THAT(m, Catch::Matches("(.|\n)*\\| mis \\| sobol \\| -?[0-9]+\\.[0-9]+ \\|(.|\n)*"));
  CHECK_THAT(m, Catch::Contains("| 8 spp, "));  // the last point, with its rel. RMSE and relMSE
  CHECK(fs::exists(d / "convergence.png"));
  // The reference was rendered for the study and cached inside the run's own directory.
  CHECK(!fs::is_empty(t.path / ".cache" / "references"));
}

TEST_CASE("converge --samplers compares both samplers, one series per (estimator, sampler)", "[converge][cli]") {
  TempDir t("samplers");
  fs::path d = t.path / "out";
  REQUIRE(converge(t.path, source_path("scenes/cornell-box.json") + " -o " + d.string() +
                               " --resolution 16x16 --max-spp 4 --max-time 0.05 --ref-spp 32 --estimators nee,mis"
                               " --samplers independent,sobol --no-local") == 0);
  const std::string c = slurp(d / "convergence.csv"), m = slurp(d / "convergence.md");
  CHECK_THAT(c, Catch::StartsWith("series,estimator,sampler,spp,seconds,rmse,relmse,rel_rmse\n"));
  for (const char* e : {"\nmis/independent,mis,independent,1,", "\nmis/sobol,mis,sobol,1,", "\nnee/independent,nee,independent,1,",
                        "\nnee/sobol,nee,sobol,1,"})
    CHECK_THAT(c, Catch::Contains(e));
  CHECK_THAT(c, !Catch::Contains("local-"));
  for (const char* e : {"| mis/independent | independent | ", "| mis/sobol | sobol | ", "| nee/sobol | sobol | ",
                        "efficiency sampler / independent", "| mis | sobol | ", "| relMSE |"})
    CHECK_THAT(m, Catch::Contains(e));

  auto j = nlohmann::json::parse(slurp(d / "summary.json"));
  CHECK(j["study"]["samplers"] == nlohmann::json({"independent", "sobol"}));
  CHECK(j["study"]["estimators"] == nlohmann::json({"nee", "mis"}));
  REQUIRE(j["series"].size() == 4);
  // "blocks": convergence.md's text and tables (what `rendeq report` shows), the series table first.
  REQUIRE(j["blocks"].size() == 4);
  CHECK_THAT(m, Catch::StartsWith(j["blocks"][0]["text"].get<std::string>() + "\n\n| series |"));
  CHECK(j["blocks"][1]["rows"].size() == 4);
  CHECK(j["blocks"][3]["header"][0] == "estimator");
  for (const char* name : {"mis/independent", "mis/sobol", "nee/independent", "nee/sobol"}) {
    INFO(name);
    const auto& s = j["series"][name];
    REQUIRE(s.is_object());
    CHECK(s["sampler"] == std::string(name).substr(4));
    CHECK(s["points"].get<int>() >= 1);
    CHECK(s["efficiency"].is_number());
    CHECK((s["slope"].is_null() || s["slope"].is_number()));
    // 16x16 pixels and at most 4 spp are nowhere near 1%: a time not reached is JSON null.
    CHECK(s["seconds_to_rel_rmse"]["0.01"].is_null());
    for (const char* k : {"0.1", "0.05", "0.02"})
      CHECK((s["seconds_to_rel_rmse"][k].is_null() || s["seconds_to_rel_rmse"][k].get<double>() > 0));
    CHECK(s["last"]["relmse"].is_number());
  }
  CHECK(fs::exists(d / "convergence.png"));
}

TEST_CASE("converge refuses an unknown sampler before rendering anything", "[converge][cli]") {
  TempDir t("bad");
  fs::path d = t.path / "out";
  CHECK(converge(t.path, source_path("scenes/cornell-box.json") + " -o " + d.string() +
                             " --resolution 8x8 --samplers sobol,halton") == 2);
  const std::string log = slurp(t.path / "log");
  CHECK_THAT(log, Catch::Contains("unknown sampler 'halton'") && Catch::Contains("independent, sobol"));
  CHECK(!fs::exists(d));
  CHECK(converge(t.path, source_path("scenes/cornell-box.json") + " -o " + d.string() + " --samplers ,") == 2);
  CHECK_THAT(slurp(t.path / "log"), Catch::Contains("--samplers"));
}
