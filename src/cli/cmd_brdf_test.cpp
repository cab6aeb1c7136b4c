// rendeq brdf-test: the statistical BRDF tests of include/rendeq/bsdf/testing.hpp on the command line
// (docs/brdf-tests.md). Exit codes: 0 every test passed, 1 a test failed, 2 bad usage.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include "cli/commands.hpp"
#include "cli/values.hpp"
#include "rendeq/bsdf/testing.hpp"
#include "rendeq/io/output.hpp"

namespace rendeq::cli {

namespace {

struct BrdfTestArgs {
  std::string brdf, json, png_dir = ".", histograms = "failed";
  std::vector<std::string> params;
  std::vector<double> thetas;
  std::uint64_t samples = 100000, seed = 1;
  bool sweep = false, quiet = false;
};

Params parse_params(const std::vector<std::string>& kvs) {
  Params p;
  for (const std::string& kv : kvs) {
    auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw CLI::ValidationError("--param", "expected k=v, got '" + kv + "'");
    std::vector<double> v;
    std::stringstream ss(kv.substr(eq + 1));
    std::string item;
    while (std::getline(ss, item, ',')) {
      try {
        std::size_t used = 0;
        v.push_back(std::stod(item, &used));
        if (used != item.size()) throw std::invalid_argument(item);
      } catch (const std::exception&) {
        throw CLI::ValidationError("--param", "'" + kv + "': '" + item + "' is not a number");
      }
    }
    if (v.empty()) throw CLI::ValidationError("--param", "'" + kv + "' has no value");
    p.set(kv.substr(0, eq), v);
  }
  return p;
}

// The chi-square chart for `samples`: the default rings x sectors, both scaled by one factor to at
// most samples / 5 cells, so that each cell of an even spread expects >= 5 samples [Cochran 1954,
// "Some methods for strengthening the common chi^2 tests"]; cells still expecting fewer are pooled
// (src/bsdftest/histogram.cpp, chi_square).
void fit_chart(std::uint64_t samples, bsdftest::TestOptions& opt) {
  const double cells = double(opt.rings) * opt.sectors, fit = double(samples) / 5.0;
  if (fit >= cells) return;
  const double k = std::sqrt(fit / cells);
  opt.rings = std::max(1, int(opt.rings * k));
  opt.sectors = std::max(1, int(opt.sectors * k));
}

// The options of the tests, with the outputs checked before any test runs.
bsdftest::TestOptions test_options(const BrdfTestArgs& a) {
  using namespace bsdftest;
  TestOptions opt;
  opt.samples = a.samples;
  opt.albedo_samples = a.samples;
  opt.seed = a.seed;
  fit_chart(a.samples, opt);
  opt.thetas_deg = a.sweep ? sweep_thetas() : default_thetas();
  // The Sidak family is the whole fixed grid (default or sweep), whatever subset runs.
  opt.family_size = suite_test_count(opt.thetas_deg);
  if (!a.thetas.empty()) opt.thetas_deg = a.thetas;
  opt.png_dir = a.histograms == "none" ? std::string() : a.png_dir;
  opt.all_histograms = a.histograms == "all";
  if (opt.all_histograms) check_writable(a.png_dir + "/brdf-test.png");  // a histogram per case: fail now, not per case
  if (!a.json.empty()) {
    check_outputs({a.json}, {});
    // The histograms' paths go into the JSON, which is UTF-8 (docs/rendering.md, "Outputs are never lost").
    if (utf8_or_escaped(a.png_dir) != a.png_dir)
      throw CLI::ValidationError("--png-dir", utf8_or_escaped(a.png_dir) + " is not valid UTF-8 (its files are named in the --json output)");
  }
  return opt;
}

// Every case of the BRDFs asked for (--brdf, --param), printed as it is done.
std::vector<bsdftest::CaseResult> run_cases(const BrdfTestArgs& a, const bsdftest::TestOptions& opt,
                                            const std::optional<Params>& custom) {
  using namespace bsdftest;
  std::vector<CaseResult> all;
  for_each_bsdf_type([&]<class B>() {
    if (!a.brdf.empty() && a.brdf != B::kName) return;
    std::vector<Params> grid = custom ? std::vector<Params>{*custom} : B::test_grid();
    auto res = run_bsdf_tests<B>(grid, opt);
    for (const auto& r : res) {
      if (!a.quiet || !r.pass()) std::printf("%s\n", table_row(r).c_str());
      if (!r.png.empty() && (!a.quiet || !r.pass())) std::printf("  histogram: %s\n", r.png.c_str());
    }
    all.insert(all.end(), res.begin(), res.end());
  });
  return all;
}

// The maximum albedo over theta_o for each BRDF and parameter set (unless quiet) and the verdict;
// returns the number of failed cases.
std::size_t print_summary(const BrdfTestArgs& a, const std::vector<bsdftest::CaseResult>& all) {
  struct Max {
    float albedo = -1.f, sigma = 0.f;
    double theta = 0.0;
  };
  std::map<std::pair<std::string, std::string>, Max> max_albedo;
  std::vector<std::pair<std::string, std::string>> order;
  std::size_t failed = 0;
  double seconds = 0.0;
  for (const auto& r : all) {
    auto key = std::make_pair(r.brdf, r.params);
    if (!max_albedo.count(key)) order.push_back(key), max_albedo[key] = Max{};
    auto& m = max_albedo[key];
    if (r.max_albedo() > m.albedo) {
      int c = r.albedo.x >= r.albedo.y && r.albedo.x >= r.albedo.z ? 0 : (r.albedo.y >= r.albedo.z ? 1 : 2);
      m = {r.max_albedo(), r.albedo_sigma[c], r.theta_deg};
    }
    failed += !r.pass();
    seconds += r.seconds;
  }
  if (!a.quiet) {
    std::printf("\nmaximum albedo over theta_o (max channel, +- one standard error):\n");
    for (const auto& k : order)
      std::printf("  %-12s %-46s %.5f +- %.5f at theta_o = %.1f\n", k.first.c_str(), k.second.c_str(),
                  max_albedo[k].albedo, max_albedo[k].sigma, max_albedo[k].theta);
  }
  std::printf("%zu of %zu cases passed (%.1f s of test time)%s\n", all.size() - failed, all.size(), seconds,
              failed ? "; FAILED" : "");
  return failed;
}

int run(const BrdfTestArgs& a) {
  using namespace bsdftest;
  const TestOptions opt = test_options(a);
  std::optional<Params> custom;
  try {
    if (!a.params.empty()) {
      if (a.brdf.empty()) throw CLI::ValidationError("--param", "needs --brdf NAME (parameters belong to one BRDF)");
      custom = parse_params(a.params);
    }
    if (!a.brdf.empty()) make_bsdf(a.brdf, custom.value_or(Params{}));  // validates the name and parameters (did-you-mean)
  } catch (const ParamError& e) {
    std::cerr << "rendeq brdf-test: " << e.what() << "\n";
    return 2;
  }
  if (!a.quiet) {
    std::printf("rendeq brdf-test: %llu samples per case, seed %llu; alpha = %.2g, Sidak-corrected over T = %zu "
                "tests -> per-test level %.3g\n",
                (unsigned long long)opt.samples, (unsigned long long)opt.seed, kAlpha, opt.family_size,
                sidak_level(kAlpha, opt.family_size));
    const TestOptions full;
    if (opt.rings != full.rings || opt.sectors != full.sectors)
      std::printf("chi-square on %d x %d cells, not %d x %d, so that a cell expects >= 5 samples (the full chart "
                  "needs >= %d samples)\n", opt.rings, opt.sectors, full.rings, full.sectors,
                  5 * full.rings * full.sectors);
    std::printf("%s\n", table_header().c_str());
  }
  const std::vector<CaseResult> all = run_cases(a, opt, custom);
  const std::size_t failed = print_summary(a, all);
  if (!a.json.empty()) write_text(a.json, results_json(all, opt));
  return failed ? 1 : 0;
}

}  // namespace

Command add_brdf_test_command(CLI::App& app) {
  auto a = std::make_shared<BrdfTestArgs>();
  auto* c = app.add_subcommand("brdf-test", "statistical tests of the BRDFs (chi-square, energy, reciprocity)");
  c->add_option("--brdf", a->brdf, "test only this BRDF (default: every BRDF of the list)");
  c->add_option("--param", a->params, "k=v or k=r,g,b: test this parameter set instead of the grid (needs --brdf)")
      ->take_all();
  c->add_option("--samples", a->samples, "chi-square samples per case (albedo: as many, x4 at grazing)")
      ->check(CLI::Range(std::uint64_t(1000), std::uint64_t(1) << 32));
  c->add_option_function<std::string>(
      "--seed", [a](const std::string& s) { a->seed = parse_u64("--seed", s); }, "random seed, 0 to 2^64 - 1")
      ->default_str(std::to_string(a->seed));
  c->add_option("--json", a->json, "write every result as JSON");
  c->add_option("--png-dir", a->png_dir, "directory for the chi-square histograms (PNG)");
  c->add_option("--histograms", a->histograms, "which chi-square histograms to write: failed (the failed tests), all, none")
      ->check(CLI::IsMember({"failed", "all", "none"}));
  c->add_option("--theta", a->thetas, "outgoing polar angles in degrees (default: the grid's)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 89.99));
  c->add_flag("--sweep", a->sweep, "the larger sweep: 15 angles from 0 to 89.9 degrees");
  c->add_flag("-q,--quiet", a->quiet, "print only failed cases and the summary");
  return {c, [a] { return run(*a); }};
}

}  // namespace rendeq::cli
