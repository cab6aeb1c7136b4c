// Every BRDF of the list (bsdf/list.hpp) reaches every place that offers BRDFs: the name registry,
// the JSON loader, the MTL `rendeq_brdf` line, the CLI's brdf-test, the statistical suite, the local
// models and the documentation. A BRDF added to the list but missed by one of them fails here, with
// the place named. Each test iterates the list; none names a BRDF.
#include <catch2/catch.hpp>
#include <algorithm>
#include <set>
#include "cli_support.hpp"
#include "rendeq/bsdf/list.hpp"
#include "rendeq/bsdf/testing.hpp"
#include "rendeq/integrators/local.hpp"
#include "rendeq/scene/loader.hpp"

using namespace rendeq;
using namespace rendeq::testing;

namespace {

template <class B> std::size_t index_in_list() {
  std::size_t i = 0, found = std::tuple_size_v<BsdfTypes>;
  for_each_bsdf_type([&]<class T>() {
    if (std::is_same_v<T, B>) found = i;
    ++i;
  });
  return found;
}
// A JSON value for a parameter's default (a colour as an RGB triple, to exercise both forms).
std::string json_value(const ParamSpec& s) {
  const std::string v = std::to_string(s.default_value);
  return s.kind == ParamKind::kColor ? "[" + v + ", " + v + ", " + v + "]" : v;
}
const std::string kCamera =
    R"("camera": {"type": "pinhole", "position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 40, "resolution": [8, 8]})";

}  // namespace

TEST_CASE("bsdf registry: names are unique and every type is made by its name", "[bsdf][registry]") {
  std::set<std::string> seen;
  for_each_bsdf_type([&]<class B>() {
    INFO(B::kName);
    CHECK(seen.insert(std::string(B::kName)).second);
    const auto names = bsdf_names();
    CHECK(std::count(names.begin(), names.end(), std::string(B::kName)) == 1);
    REQUIRE(bsdf_params(B::kName));
    CHECK(bsdf_params(B::kName)->size() == B::kParams.size());
    const Bsdf b = make_bsdf(B::kName, B{}.params());
    CHECK(b.index() == index_in_list<B>());
    CHECK(bsdf_name(b) == B::kName);
  });
}

TEST_CASE("bsdf registry: defaults come from the parameter table only", "[bsdf][registry]") {
  for_each_bsdf_type([&]<class B>() {
    INFO(B::kName);
    // A default-constructed BRDF, one built from no parameters, and the table agree.
    const Params none = B::from_params(Params{}).params(), def = B{}.params();
    CHECK(none.to_string() == def.to_string());
    for (const ParamSpec& s : B::kParams) {
      INFO(s.name);
      CHECK(std::string(s.doc).size() > 0);
      // An optional parameter (an alternative to others) is absent unless given.
      if (s.optional) {
        CHECK(!def.has(s.name));
        continue;
      }
      REQUIRE(def.has(s.name));
      for (double v : def.values().at(s.name)) CHECK(float(v) == s.default_value);
      CHECK(std::string(s.doc).size() > 0);
    }
    // A default-constructed BRDF is the one built from no parameters, derived state included.
    const B a{}, b = B::from_params(Params{});
    for (const Vec3& wi : {Vec3(0.f, 0.f, 1.f), glm::normalize(Vec3(0.3f, 0.2f, 0.9f)), glm::normalize(Vec3(-0.6f, 0.f, 0.8f))}) {
      const Vec3 wo = glm::normalize(Vec3(0.3f, -0.1f, 0.9f));
      CHECK(a.eval(wo, wi) == b.eval(wo, wi));
      CHECK(a.pdf(wo, wi) == b.pdf(wo, wi));
    }
    // params() round-trips through from_params.
    for (const Params& p : B::test_grid()) CHECK(B::from_params(B::from_params(p).params()).params().to_string() ==
                                                 B::from_params(p).params().to_string());
  });
}

TEST_CASE("bsdf registry: the JSON loader accepts every BRDF with its parameters", "[bsdf][registry]") {
  for_each_bsdf_type([&]<class B>() {
    INFO(B::kName);
    std::string mat = R"({"type": ")" + std::string(B::kName) + "\"";
    for (const ParamSpec& s : B::kParams)
      if (!s.optional) mat += ", \"" + std::string(s.name) + "\": " + json_value(s);
    if (HasRenormalize<B>) mat += R"(, "renormalize": true)";
    mat += "}";
    const std::string text = "{" + kCamera + R"(, "materials": {"m": )" + mat +
                             R"(}, "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]})";
    LoadOptions lo;
    lo.commit = false;
    auto scene = load_scene_from_string(text, "registry.json", lo);
    const auto it = std::find_if(scene->materials.begin(), scene->materials.end(), [](const Material& m) { return m.name == "m"; });
    REQUIRE(it != scene->materials.end());
    CHECK(it->bsdf.index() == index_in_list<B>());
    CHECK(bsdf_renormalizes(B::kName) == HasRenormalize<B>);
  });
}

TEST_CASE("bsdf registry: an MTL file can choose every BRDF that has an MTL mapping", "[bsdf][registry]") {
  TempDir t("bsdf-registry-mtl");
  t.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
  const std::string scene = t.write("s.json", "{" + kCamera + R"(, "shapes": [{"type": "mesh", "file": "m.obj"}]})");
  for_each_bsdf_type([&]<class B>() {
    INFO(B::kName);
    const auto names = mtl_bsdf_names();
    CHECK(std::count(names.begin(), names.end(), std::string(B::kName)) == (HasMtlMapping<B> ? 1 : 0));
    if constexpr (HasMtlMapping<B>) {
      t.write("m.mtl", "newmtl red\nKd 0.4\nKs 0.3\nNs 20\nrendeq_brdf " + std::string(B::kName) + "\n");
      LoadOptions lo;
      lo.commit = false;
      auto s = load_scene(scene, lo);
      const auto it = std::find_if(s->materials.begin(), s->materials.end(), [](const Material& m) { return m.name == "red"; });
      REQUIRE(it != s->materials.end());
      CHECK(it->bsdf.index() == index_in_list<B>());
    }
  });
}

TEST_CASE("bsdf registry: the statistical suite and the CLI's brdf-test cover every BRDF", "[bsdf][registry]") {
  TempDir t("bsdf-registry-cli");
  for_each_bsdf_type([&]<class B>() {
    INFO(B::kName);
    REQUIRE(!B::test_grid().empty());
    // Every non-delta BRDF adds statistical tests to the family the suite corrects for, and so does
    // a delta BSDF with transmission (its binomial test of the lobe choice).
    const std::size_t n = bsdftest::statistical_test_count<B>(B::test_grid(), bsdftest::default_thetas());
    const unsigned flags = B::from_params(B::test_grid()[0]).flags();
    CHECK((n > 0) == (!(flags & kSpecular) || (flags & kTransmission) != 0u));
    // brdf-test knows it by name (one angle, the fewest samples: a smoke test, not the statistics).
    std::string out;
    const int rc = run_command(std::string(RENDEQ_BINARY) + " brdf-test --brdf " + std::string(B::kName) +
                                   " --theta 30 --samples 20000 -q --png-dir " + t.path("") + " --histograms none",
                               &out);
    INFO(out);
    CHECK(rc == 0);
  });
}

TEST_CASE("bsdf registry: the local models map every BRDF to energy-conserving coefficients", "[bsdf][registry]") {
  for_each_bsdf_type([&]<class B>() {
    for (const Params& p : B::test_grid()) {
      INFO(B::kName << " " << p.to_string());
      const LocalCoefficients c = B::from_params(p).local();
      CHECK(max_component(c.kd + c.ks) <= 1.f + 1e-6f);
      CHECK(c.shininess >= 0.f);
    }
  });
}

TEST_CASE("bsdf registry: the docs list every BRDF with its parameters", "[bsdf][registry][docs]") {
  const std::string scene_doc = read_text(std::string(RENDEQ_SOURCE_DIR) + "/docs/scene-format.md");
  const std::string tests_doc = read_text(std::string(RENDEQ_SOURCE_DIR) + "/docs/brdf-tests.md");
  REQUIRE(!scene_doc.empty());
  REQUIRE(!tests_doc.empty());
  for_each_bsdf_type([&]<class B>() {
    INFO(B::kName);
    // The material table of docs/scene-format.md: a row "| `name` | `param`, ... |".
    const std::string row = "| `" + std::string(B::kName) + "` |";
    const auto at = scene_doc.find(row);
    REQUIRE(at != std::string::npos);
    const std::string line = scene_doc.substr(at, scene_doc.find('\n', at) - at);
    for (const ParamSpec& s : B::kParams) CHECK(line.find("`" + std::string(s.name) + "`") != std::string::npos);
    // The results of the built-in BRDFs in docs/brdf-tests.md.
    const std::string name(B::kName);
    CHECK((tests_doc.find("\n" + name + " ") != std::string::npos || tests_doc.find("\n  " + name + " ") != std::string::npos));
  });
}
