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

std::vector<TextBlock> study_blocks(const Study& st) {
  std::vector<TextBlock> blocks;
  blocks.push_back({"Convergence of `" + st.scene + "` (" + std::to_string(st.width) + "x" + std::to_string(st.height) +
                    ") against " + st.origin + " (its own estimated relative RMSE " + fmt(st.ref_err, 3) + ").", {}, {}});
  TextBlock t{"", {"series", "sampler", "slope (log rel. RMSE / log time)", "time to 10%", "5%", "2%", "1%",
                   "efficiency 1/(MSE·s)", "last point", "rel. RMSE", "relMSE", "note"}, {}};
  for (std::size_t i = 0; i < st.sums.size(); ++i) {
    const EstimatorSummary& s = st.sums[i];
    std::ostringstream slope;
    slope << std::setprecision(3) << s.slope;
    std::vector<std::string> r{s.estimator, s.sampler, s.biased || s.fitted < 2 ? "not fitted" : slope.str()};
    for (double time : s.time_to) r.push_back(s.biased ? "-" : time < 0 ? "not reached" : fmt(time, 3) + " s");
    r.push_back(s.fitted > 0 ? fmt(s.efficiency, 3) : "-");
    if (st.series[i].pts.empty()) {
      r.insert(r.end(), {"-", "-", "-"});
    } else {
      const ConvergencePoint& last = st.series[i].pts.back();
      r.insert(r.end(), {std::to_string(last.spp) + " spp, " + fmt(last.seconds, 3) + " s", fmt(last.rel_rmse, 3),
                         fmt(last.relmse, 3)});
    }
    r.push_back(s.biased ? "biased: misses " + s.misses : "unbiased");
    t.rows.push_back(r);
  }
  blocks.push_back(t);
  // With independent samples and another sampler (sobol, or a +adaptive variant): how much each
  // estimator gains from it, against independent samples as the baseline.
  const bool baseline = std::find(st.samplers.begin(), st.samplers.end(), "independent") != st.samplers.end();
  if (baseline && st.samplers.size() > 1) {
    blocks.push_back({"Each sampler against independent samples, per estimator (ratios of the rows above):", {}, {}});
    TextBlock ratios{"", {"estimator", "sampler", "efficiency sampler / independent",
                          "rel. RMSE independent / sampler at the last common spp"}, {}};
    for (const std::string& e : st.estimators) {
      std::size_t in = st.sums.size();
      for (std::size_t i = 0; i < st.sums.size(); ++i)
        if (st.series[i].estimator == e && st.series[i].sampler == "independent") in = i;
      for (std::size_t i = 0; i < st.sums.size() && in < st.sums.size(); ++i) {
        if (st.series[i].estimator != e || i == in) continue;
        const EstimatorSummary &so = st.sums[i], &si = st.sums[in];
        const Series &sso = st.series[i], &sin = st.series[in];
        const std::size_t n = std::min(sso.pts.size(), sin.pts.size());
        ratios.rows.push_back(
            {e, sso.sampler,
             so.fitted > 0 && si.fitted > 0 && si.efficiency > 0 ? fmt(so.efficiency / si.efficiency, 3) : "-",
             n > 0 && sso.pts[n - 1].rel_rmse > 0 ? fmt(sin.pts[n - 1].rel_rmse / sso.pts[n - 1].rel_rmse, 3) + " (" +
                                                        std::to_string(sso.pts[n - 1].spp) + " spp)"
                                                  : "-"});
      }
    }
    blocks.push_back(ratios);
  }
  if (!st.local_pts.empty()) {
    blocks.push_back({"The classic local models, one point each (" + std::to_string(st.local_spp) +
                      " spp; biased: no shadows, no interreflection):", {}, {}});
    TextBlock local{"", {"model", "time (s)", "rel. RMSE", "relMSE"}, {}};
    for (const auto& p : st.local_pts)
      local.rows.push_back({p.estimator, fmt(p.seconds, 3), fmt(p.rel_rmse, 3), fmt(p.relmse, 3)});
    blocks.push_back(local);
  }
  return blocks;
}

std::string study_markdown(const Study& st) { return blocks_markdown(study_blocks(st)); }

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
  j["blocks"] = blocks_json(study_blocks(st));  // convergence.md's text and tables, for `rendeq report`
  make_utf8(j);  // paths are bytes
  return j;

}

}  // namespace rendeq::cli
