#include "cli/converge_report.hpp"
#include <algorithm>
#include <iomanip>
#include <sstream>
#include "rendeq/app/stats.hpp"

namespace rendeq::cli {

namespace {
std::string fmt(double v, int prec = 4) {
  if (v < 0) return "not reached";
  std::ostringstream os;
  os << std::setprecision(prec) << v;
  return os.str();
}

// A time in the summary JSON: null when the target was not reached.
nlohmann::json time_json(double t) { return t < 0 ? nlohmann::json(nullptr) : nlohmann::json(t); }
}  // namespace

std::string study_csv(const Study& st) {
  // CSV: one row per point. `series` is the curve's name, `estimator` the estimator (or local model).
  std::ostringstream csv;
  csv << "series,estimator,sampler,spp,seconds,rmse,relmse,rel_rmse\n" << std::setprecision(9);
  for (const Series& s : st.series)
    for (const auto& p : s.pts)
      csv << s.name << "," << s.estimator << "," << s.sampler << "," << p.spp << "," << p.seconds << "," << p.rmse << ","
          << p.relmse << "," << p.rel_rmse << "\n";
  for (const auto& p : st.local_pts)
    csv << p.estimator << "," << p.estimator << "," << p.sampler << "," << p.spp << "," << p.seconds << "," << p.rmse
        << "," << p.relmse << "," << p.rel_rmse << "\n";
  return csv.str();

}

std::string study_markdown(const Study& st) {
  std::ostringstream md;
  md << "Convergence of `" << st.scene << "` (" << st.width << "x" << st.height
     << ") against " << st.origin << " (its own estimated relative RMSE " << fmt(st.ref_err, 3) << ").\n\n"
     << "| series | sampler | slope (log rel. RMSE / log time) | time to 10% | 5% | 2% | 1% | efficiency 1/(MSE·s) | "
        "last point | rel. RMSE | relMSE | note |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t i = 0; i < st.sums.size(); ++i) {
    const EstimatorSummary& s = st.sums[i];
    std::ostringstream slope;
    slope << std::setprecision(3) << s.slope;
    md << "| " << s.estimator << " | " << s.sampler << " | "
       << (s.biased || s.fitted < 2 ? "not fitted" : slope.str());
    for (double t : s.time_to) md << " | " << (s.biased ? "-" : t < 0 ? "not reached" : fmt(t, 3) + " s");
    md << " | " << (s.fitted > 0 ? fmt(s.efficiency, 3) : "-");
    if (st.series[i].pts.empty()) {
      md << " | - | - | -";
    } else {
      const ConvergencePoint& last = st.series[i].pts.back();
      md << " | " << last.spp << " spp, " << fmt(last.seconds, 3) << " s | " << fmt(last.rel_rmse, 3) << " | "
         << fmt(last.relmse, 3);
    }
    md << " | " << (s.biased ? "biased: misses " + s.misses : "unbiased") << " |\n";
  }
  // With independent samples and another sampler (sobol, or a +adaptive variant): how much each
  // estimator gains from it, against independent samples as the baseline.
  const bool baseline = std::find(st.samplers.begin(), st.samplers.end(), "independent") != st.samplers.end();
  if (baseline && st.samplers.size() > 1) {
    md << "\nEach sampler against independent samples, per estimator (ratios of the rows above):\n\n"
       << "| estimator | sampler | efficiency sampler / independent | rel. RMSE independent / sampler at the last common spp |\n"
       << "| --- | --- | --- | --- |\n";
    for (const std::string& e : st.estimators) {
      std::size_t in = st.sums.size();
      for (std::size_t i = 0; i < st.sums.size(); ++i)
        if (st.series[i].estimator == e && st.series[i].sampler == "independent") in = i;
      for (std::size_t i = 0; i < st.sums.size() && in < st.sums.size(); ++i) {
        if (st.series[i].estimator != e || i == in) continue;
        const EstimatorSummary &so = st.sums[i], &si = st.sums[in];
        const Series &sso = st.series[i], &sin = st.series[in];
        md << "| " << e << " | " << sso.sampler << " | "
           << (so.fitted > 0 && si.fitted > 0 && si.efficiency > 0 ? fmt(so.efficiency / si.efficiency, 3) : "-") << " | ";
        std::size_t n = std::min(sso.pts.size(), sin.pts.size());
        if (n > 0 && sso.pts[n - 1].rel_rmse > 0)
          md << fmt(sin.pts[n - 1].rel_rmse / sso.pts[n - 1].rel_rmse, 3) << " (" << sso.pts[n - 1].spp << " spp)";
        else
          md << "-";
        md << " |\n";
      }
    }
  }
  if (!st.local_pts.empty()) {
    md << "\nThe classic local models, one point each (" << st.local_spp
       << " spp; biased: no shadows, no interreflection):\n\n| model | time (s) | rel. RMSE | relMSE |\n| --- | --- | --- | --- |\n";
    for (const auto& p : st.local_pts)
      md << "| " << p.estimator << " | " << fmt(p.seconds, 3) << " | " << fmt(p.rel_rmse, 3) << " | " << fmt(p.relmse, 3)
         << " |\n";
  }
  return md.str();

}

nlohmann::json study_json(const Study& st) {
  // summary.json: per series; a target not reached is null, as is the slope of fewer than two points.
  nlohmann::json j;
  j["scene"] = st.scene;
  j["resolution"] = {st.width, st.height};
  j["reference"] = st.origin;
  j["reference_estimated_rel_rmse"] = st.ref_err;
  j["study"] = {{"estimators", st.estimators}, {"samplers", st.samplers}, {"max_time", st.max_time}, {"max_spp", st.max_spp},
                {"seed", st.seed}};
  j["series"] = nlohmann::json::object();
  for (std::size_t i = 0; i < st.sums.size(); ++i) {
    const EstimatorSummary& s = st.sums[i];
    nlohmann::json to = {{"0.1", time_json(s.time_to[0])}, {"0.05", time_json(s.time_to[1])},
                         {"0.02", time_json(s.time_to[2])}, {"0.01", time_json(s.time_to[3])}};
    nlohmann::json last = nullptr;
    if (!st.series[i].pts.empty()) {
      const ConvergencePoint& p = st.series[i].pts.back();
      last = {{"spp", p.spp}, {"seconds", p.seconds}, {"rmse", p.rmse}, {"relmse", p.relmse}, {"rel_rmse", p.rel_rmse}};
    }
    j["series"][s.estimator] = {
        {"estimator", st.series[i].estimator},
        {"sampler", s.sampler},
        {"biased", s.biased},
        {"misses", s.misses},
        {"slope", s.fitted >= 2 ? nlohmann::json(s.slope) : nlohmann::json(nullptr)},
        {"points", st.series[i].pts.size()},
        {"seconds_to_rel_rmse", to},
        {"efficiency", s.fitted > 0 ? nlohmann::json(s.efficiency) : nlohmann::json(nullptr)},
        {"last", last}};
  }
  j["local"] = nlohmann::json::object();
  for (const auto& p : st.local_pts)
    j["local"][p.estimator] = {{"spp", p.spp}, {"seconds", p.seconds}, {"rmse", p.rmse}, {"relmse", p.relmse},
                               {"rel_rmse", p.rel_rmse}};
  make_utf8(j);  // paths are bytes
  return j;

}

}  // namespace rendeq::cli
