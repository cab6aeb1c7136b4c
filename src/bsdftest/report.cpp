// Text table and JSON report of the statistical BRDF tests.
#include <cstdio>
#include <nlohmann/json.hpp>
#include "rendeq/bsdf/testing.hpp"

namespace rendeq::bsdftest {

std::string table_header() {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-12s %-46s %6s %9s %5s %9s %9s %8s %8s  %s", "BRDF", "parameters", "theta",
                "chi2", "dof", "p-value", "mass", "albedo", "recip", "verdict");
  return buf;
}

std::string table_row(const CaseResult& r) {
  char buf[512];
  std::string verdict = r.pass() ? "pass" : "FAIL";
  for (std::size_t i = 0; i < r.failures.size(); ++i) verdict += (i ? "," : " ") + r.failures[i];
  if (r.delta)
    std::snprintf(buf, sizeof buf, "%-12s %-46s %6.1f %9s %5s %9s %9.6f %8.5f %8.1e  %s (delta, err %.1e)",
                  r.brdf.c_str(), r.params.c_str(), r.theta_deg, "-", "-", "-", r.sampled_mass, r.max_albedo(),
                  r.reciprocity_error, verdict.c_str(), r.delta_error);
  else
    std::snprintf(buf, sizeof buf, "%-12s %-46s %6.1f %9.2f %5.0f %9.3g %9.6f %8.5f %8.1e  %s", r.brdf.c_str(),
                  r.params.c_str(), r.theta_deg, r.chi2, r.dof, r.p_value, r.pdf_mass, r.max_albedo(),
                  r.reciprocity_error, verdict.c_str());
  return buf;
}

std::string results_json(const std::vector<CaseResult>& results, const TestOptions& opt) {
  using nlohmann::json;
  std::size_t family = opt.family_size ? opt.family_size : suite_test_count();
  json j;
  j["alpha"] = kAlpha;
  j["family_size"] = family;
  j["per_test_level"] = sidak_level(kAlpha, family);
  j["samples"] = opt.samples;
  j["chart"] = {{"rings", opt.rings}, {"sectors", opt.sectors}};  // the chi-square cells
  j["seed"] = opt.seed;
  j["thetas_deg"] = opt.thetas_deg;
  j["tolerances"] = {{"reciprocity", kReciprocityTol}, {"consistency", kConsistencyTol},
                     {"mass", kMassTol}, {"albedo", kAlbedoTol}, {"delta", kDeltaTol}};
  json cases = json::array();
  std::size_t failed = 0;
  for (const CaseResult& r : results) {
    auto rgb = [](const Color& c) { return json::array({c.x, c.y, c.z}); };
    json c{{"brdf", r.brdf}, {"params", r.params}, {"theta_deg", r.theta_deg}, {"delta", r.delta},
           {"chi2", r.chi2}, {"dof", r.dof}, {"p_value", r.p_value}, {"pdf_mass", r.pdf_mass},
           {"sampled_mass", r.sampled_mass}, {"mass_tolerance", r.mass_tolerance}, {"albedo", rgb(r.albedo)}, {"albedo_sigma", rgb(r.albedo_sigma)},
           {"albedo_samples", r.albedo_samples}, {"reciprocity_error", r.reciprocity_error},
           {"weight_error", r.weight_error}, {"pdf_error", r.pdf_error},
           {"zero_pdf_samples", r.zero_pdf_samples}, {"unsampled_support", r.unsampled_support}, {"bad_values", r.bad_values},
           {"delta_error", r.delta_error}, {"failures", r.failures}, {"pass", r.pass()},
           {"seconds", r.seconds}};
    if (r.reference) c["reference_albedo"] = rgb(*r.reference);
    if (!r.png.empty()) c["png"] = r.png;
    if (!std::isfinite(r.chi2)) c["chi2"] = nullptr;
    failed += !r.pass();
    cases.push_back(std::move(c));
  }
  j["cases"] = std::move(cases);
  // Maximum albedo (max channel) over theta_o for each BRDF and parameter set.
  json maxima = json::array();
  for (const CaseResult& r : results) {
    json* m = nullptr;
    for (auto& x : maxima)
      if (x["brdf"] == r.brdf && x["params"] == r.params) m = &x;
    if (!m) {
      maxima.push_back({{"brdf", r.brdf}, {"params", r.params}, {"max_albedo", -1.0}, {"theta_deg", 0.0}});
      m = &maxima.back();
    }
    if (r.max_albedo() > (*m)["max_albedo"].get<double>()) {
      (*m)["max_albedo"] = r.max_albedo();
      (*m)["theta_deg"] = r.theta_deg;
      int c = r.albedo.x >= r.albedo.y && r.albedo.x >= r.albedo.z ? 0 : (r.albedo.y >= r.albedo.z ? 1 : 2);
      (*m)["sigma"] = r.albedo_sigma[c];
    }
  }
  j["max_albedo"] = std::move(maxima);
  j["failed"] = failed;
  j["pass"] = failed == 0;
  return j.dump(2) + "\n";
}

}  // namespace rendeq::bsdftest
