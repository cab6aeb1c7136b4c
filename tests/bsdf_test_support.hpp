#pragma once
// What the BRDF tester's own tests ask of its results (tests/test_bsdf_broken.cpp, test_dielectric.cpp,
// test_ggx_albedo.cpp, test_ggx_aniso.cpp): whether a case failed a given check, and the table rows to
// print when a test fails.
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>
#include "rendeq/bsdf/testing.hpp"

namespace rendeq::bsdftest {

// True if the case failed the check `what` (one of CaseResult::failures, e.g. "chi2", "mass").
inline bool flagged(const CaseResult& r, const std::string& what) {
  return std::find(r.failures.begin(), r.failures.end(), what) != r.failures.end();
}
// The cases as the CLI's table rows, one a line.
inline std::string rows(const std::vector<CaseResult>& res) {
  std::ostringstream os;
  for (const auto& r : res) os << table_row(r) << "\n";
  return os.str();
}

}  // namespace rendeq::bsdftest
