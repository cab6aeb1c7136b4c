// Cost of the BRDFs' hot calls (docs/speed.md, "BRDF cost"): what one path vertex asks of its BRDF,
// one sample() and one eval_pdf() (next-event estimation), through the Bsdf variant as the
// integrators call it. Google Benchmark; every BRDF of the list at its defaults, and Phong, GGX and
// the rough dielectric at matched lobe widths (alpha = sqrt(2 / (n + 2)) [Walter et al. 2007, sec. 5.2]), so the issue's
// "a GGX sample + eval costs at most 2x a Phong one" can be read off one run.
//
//   cmake --build build --target bsdf_bench && build/bsdf_bench --benchmark_repetitions=7
#include <benchmark/benchmark.h>
#include <cmath>
#include <random>
#include <string>
#include <vector>
#include "rendeq/bsdf/list.hpp"
#include "rendeq/math/warp.hpp"

using namespace rendeq;

namespace {

// Directions and random numbers drawn once (a fixed seed), so every BRDF sees the same inputs.
struct Inputs {
  static constexpr std::size_t kN = 4096;
  std::vector<Vec3> wo, wi;
  std::vector<Vec2> u;
  std::vector<float> ulobe;
  Inputs() {
    std::mt19937 gen(12345);
    std::uniform_real_distribution<float> U(0.f, 1.f);
    for (std::size_t i = 0; i < kN; ++i) {
      wo.push_back(warp::cosine_hemisphere(Vec2(U(gen), U(gen))));
      wi.push_back(warp::cosine_hemisphere(Vec2(U(gen), U(gen))));
      u.push_back(Vec2(U(gen), U(gen)));
      ulobe.push_back(U(gen));
    }
  }
};
const Inputs& inputs() {
  static const Inputs in;
  return in;
}

// One path vertex's BRDF work: a sample and an evaluation with its pdf, through std::visit.
void vertex(benchmark::State& state, const Bsdf& bsdf) {
  const Inputs& in = inputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & (Inputs::kN - 1);
    std::visit(
        [&](const auto& b) {
          const BsdfSample s = b.sample(in.wo[k], in.ulobe[k], in.u[k]);
          const BsdfEval e = b.eval_pdf(in.wo[k], in.wi[k]);
          benchmark::DoNotOptimize(s);
          benchmark::DoNotOptimize(e);
        },
        bsdf);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()));
}

Bsdf with(const std::string& name, std::initializer_list<std::pair<const char*, double>> values) {
  Params p;
  for (const auto& [k, v] : values) p.set(k, {v});
  return make_bsdf(name, p);
}

void register_all() {
  for (const std::string& name : bsdf_names())
    benchmark::RegisterBenchmark(("defaults/" + name).c_str(), vertex, make_bsdf(name, Params{}));
  // Matched lobes: Phong exponent n against GGX alpha = sqrt(2 / (n + 2)).
  for (double n : {10.0, 100.0, 1000.0}) {
    const std::string tag = "/n=" + std::to_string(int(n));
    benchmark::RegisterBenchmark(("matched/phong" + tag).c_str(), vertex,
                                 with("phong", {{"kd", 0.0}, {"ks", 0.9}, {"shininess", n}}));
    benchmark::RegisterBenchmark(("matched/blinn_phong" + tag).c_str(), vertex,
                                 with("blinn_phong", {{"kd", 0.0}, {"ks", 0.9}, {"shininess", n}}));
    benchmark::RegisterBenchmark(("matched/ggx" + tag).c_str(), vertex,
                                 with("ggx", {{"roughness", std::sqrt(2.0 / (n + 2.0))}}));
    benchmark::RegisterBenchmark(("matched/dielectric" + tag).c_str(), vertex,
                                 with("dielectric", {{"roughness", std::sqrt(2.0 / (n + 2.0))}, {"ior", 1.5}}));
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
