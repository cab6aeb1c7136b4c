// MPI (when the build has it): 2 ranks on localhost give the single-process image bit for bit,
// also with a time budget the ranks agree on. Runs as root in CI, so --allow-run-as-root; no core
// binding, which would starve oneTBB.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include "rendeq/io/output.hpp"
#include "support.hpp"

using namespace rendeq;
using namespace rendeq::test;
namespace fs = std::filesystem;

#ifdef RENDEQ_MPIEXEC
TEST_CASE("mpirun -np 2 renders the single-process image bit for bit", "[mpi][cli]") {
  fs::path d = rendeq::test::test_temp_path("rendeq-test-mpi");
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string scene = source_path("scenes/cornell-box-spheres.json");
  const std::string args = " render " + scene + " -q --resolution 32x32 --spp 9 --seed 21 ";
  std::string single = (d / "single.exr").string(), mpi = (d / "mpi.exr").string(), stats = (d / "mpi.json").string();
  REQUIRE(std::system((std::string(RENDEQ_BINARY) + args + "-o " + single).c_str()) == 0);
  std::string cmd = std::string(RENDEQ_MPIEXEC) + " --allow-run-as-root --oversubscribe --bind-to none -np 2 " +
                    RENDEQ_BINARY + args + "-o " + mpi + " --stats " + stats + " > /dev/null 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  Image a = read_exr(single), b = read_exr(mpi);
  REQUIRE(a.px.size() == b.px.size());
  CHECK(std::memcmp(a.px.data(), b.px.data(), a.px.size() * sizeof(Color)) == 0);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(stats));
  CHECK(j["mpi"]["ranks"] == 2);
  CHECK(j["mpi"]["rank_seconds"].size() == 2);

  // A time budget: the ranks stop together; the image is the single-process image at the spp reached.
  std::string timed = (d / "timed.exr").string(), tstats = (d / "timed.json").string();
  cmd = std::string(RENDEQ_MPIEXEC) + " --allow-run-as-root --oversubscribe --bind-to none -np 2 " + RENDEQ_BINARY +
        " render " + scene + " -q --resolution 32x32 --seed 21 --time 0.5 -o " + timed + " --stats " + tstats +
        " > /dev/null 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  int spp = nlohmann::json::parse(std::ifstream(tstats))["spp"];
  REQUIRE(spp >= 1);
  std::string same = (d / "same.exr").string();
  REQUIRE(std::system((std::string(RENDEQ_BINARY) + " render " + scene + " -q --resolution 32x32 --seed 21 --spp " +
                       std::to_string(spp) + " -o " + same).c_str()) == 0);
  Image t = read_exr(timed), s = read_exr(same);
  CHECK(std::memcmp(t.px.data(), s.px.data(), t.px.size() * sizeof(Color)) == 0);
}

TEST_CASE("mpirun -np 2 renders bdpt and lighttrace images bit for bit, splats included", "[mpi][cli][bdpt]") {
  // The ranks' splat films are reduced as exact integer sums (docs/bdpt.md, "Splats and determinism").
  fs::path d = rendeq::test::test_temp_path("rendeq-test-mpi-bdpt");
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string scene = source_path("scenes/cornell-box-spheres.json");
  for (const char* integrator : {"bdpt", "lighttrace"}) {
    INFO(integrator);
    const std::string args = " render " + scene + " -q --resolution 32x32 --spp 9 --seed 21 --integrator " + integrator + " ";
    std::string single = (d / "single.exr").string(), mpi = (d / "mpi.exr").string();
    REQUIRE(std::system((std::string(RENDEQ_BINARY) + args + "-o " + single + " 2> /dev/null").c_str()) == 0);
    std::string cmd = std::string(RENDEQ_MPIEXEC) + " --allow-run-as-root --oversubscribe --bind-to none -np 2 " +
                      RENDEQ_BINARY + args + "-o " + mpi + " > /dev/null 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    Image a = read_exr(single), b = read_exr(mpi);
    REQUIRE(a.px.size() == b.px.size());
    CHECK(std::memcmp(a.px.data(), b.px.data(), a.px.size() * sizeof(Color)) == 0);
    double sum = 0;
    for (const Color& c : a.px) sum += double(c.x + c.y + c.z);
    CHECK(sum > 0);
  }
  fs::remove_all(d);
}
#endif
