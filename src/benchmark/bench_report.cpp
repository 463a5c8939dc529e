#include "benchmark/bench_report.h"

#include <ompl/base/PlannerStatus.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

namespace nr {

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  // Linear interpolation between closest ranks.
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

std::vector<CaseStats> summarize(const std::vector<TrialResult>& results) {
  std::vector<CaseStats> out;
  std::map<std::pair<std::string, int>, size_t> index;
  std::vector<std::vector<double>> times;
  for (const TrialResult& r : results) {
    if (!r.finished) continue;
    auto key = std::make_pair(r.config, r.handoffs_needed);
    if (!index.count(key)) {
      index[key] = out.size();
      CaseStats s;
      s.config = r.config;
      s.handoffs = r.handoffs_needed;
      out.push_back(s);
      times.emplace_back();
    }
    const size_t i = index[key];
    CaseStats& s = out[i];
    ++s.trials;
    s.mean_tree_nodes += r.tree_nodes;
    s.mean_validity_checks += static_cast<double>(r.state_checks + r.motion_checks);
    s.mean_queries += static_cast<double>(r.state_checks + r.samples_checked);
    if (r.solved) {
      ++s.successes;
      times[i].push_back(r.time_s);
      if (r.plan_handoffs > r.handoffs_needed) ++s.extra_handoff_plans;
    }
    if (r.executed) ++s.executed;
    if (r.executed_ok) ++s.executed_ok;
  }
  for (size_t i = 0; i < out.size(); ++i) {
    CaseStats& s = out[i];
    const std::vector<double>& t = times[i];
    if (s.trials > 0) {
      s.mean_tree_nodes /= s.trials;
      s.mean_validity_checks /= s.trials;
      s.mean_queries /= s.trials;
    }
    if (t.empty()) {
      s.mean_s = s.std_s = s.min_s = s.median_s = s.p95_s = s.max_s = std::nan("");
      continue;
    }
    double sum = 0;
    for (double x : t) sum += x;
    s.mean_s = sum / static_cast<double>(t.size());
    double var = 0;
    for (double x : t) var += (x - s.mean_s) * (x - s.mean_s);
    s.std_s = t.size() > 1 ? std::sqrt(var / static_cast<double>(t.size() - 1)) : 0.0;
    s.min_s = *std::min_element(t.begin(), t.end());
    s.max_s = *std::max_element(t.begin(), t.end());
    s.median_s = quantile(t, 0.5);
    s.p95_s = quantile(t, 0.95);
  }
  return out;
}

void printTable(std::ostream& out, const std::vector<CaseStats>& stats, bool executed) {
  out << std::left << std::setw(9) << "config" << std::setw(11) << "case" << std::right
      << std::setw(9) << "success" << std::setw(10) << "mean s" << std::setw(10) << "std s"
      << std::setw(10) << "min s" << std::setw(10) << "median s" << std::setw(10) << "p95 s"
      << std::setw(10) << "max s" << std::setw(8) << "nodes" << std::setw(9) << "checks"
      << std::setw(8) << ">N";
  if (executed) out << std::setw(10) << "executed";
  out << "\n";
  for (const CaseStats& s : stats) {
    std::ostringstream c, ok;
    c << s.handoffs << (s.handoffs == 1 ? " handoff" : " handoffs");
    ok << s.successes << "/" << s.trials;
    out << std::left << std::setw(9) << s.config << std::setw(11) << c.str() << std::right
        << std::setw(9) << ok.str() << std::fixed << std::setprecision(4) << std::setw(10)
        << s.mean_s << std::setw(10) << s.std_s << std::setw(10) << s.min_s << std::setw(10)
        << s.median_s << std::setw(10) << s.p95_s << std::setw(10) << s.max_s
        << std::setprecision(1) << std::setw(8) << s.mean_tree_nodes << std::setprecision(0)
        << std::setw(9) << s.mean_validity_checks << std::setw(8) << s.extra_handoff_plans;
    if (executed)
      out << std::setw(10) << (std::to_string(s.executed_ok) + "/" + std::to_string(s.executed));
    out << "\n";
  }
  out.unsetf(std::ios::fixed);
}

std::string benchJson(const std::vector<CaseStats>& stats, const std::vector<TrialResult>& results,
                      const std::string& configs, unsigned seed, const std::string& machine,
                      double query_us) {
  using nlohmann::json;
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json cases = json::array();
  for (const CaseStats& s : stats)
    cases.push_back({{"config", s.config},
                     {"handoffs", s.handoffs},
                     {"trials", s.trials},
                     {"successes", s.successes},
                     {"mean_s", num(s.mean_s)},
                     {"std_s", num(s.std_s)},
                     {"min_s", num(s.min_s)},
                     {"median_s", num(s.median_s)},
                     {"p95_s", num(s.p95_s)},
                     {"max_s", num(s.max_s)},
                     {"mean_tree_nodes", s.mean_tree_nodes},
                     {"mean_validity_checks", s.mean_validity_checks},
                     {"mean_scene_queries", s.mean_queries},
                     {"cost_floor_s", s.mean_queries * query_us * 1e-6},
                     {"extra_handoff_plans", s.extra_handoff_plans},
                     {"executed_ok", s.executed_ok}});
  json trials = json::array();
  for (const TrialResult& r : results) {
    if (!r.finished) continue;
    json t{{"config", r.config},
           {"handoffs_needed", r.handoffs_needed},
           {"trial", r.trial},
           {"problem_seed", r.problem_seed},
           {"solved", r.solved},
           {"time_s", r.time_s},
           {"tree_nodes", r.tree_nodes},
           {"state_checks", r.state_checks},
           {"motion_checks", r.motion_checks},
           {"plan_handoffs", r.plan_handoffs}};
    if (r.executed) {
      t["executed_ok"] = r.executed_ok;
      if (!r.failure.empty()) t["failure"] = r.failure;
    }
    trials.push_back(t);
  }
  json j{{"format", "needle-regrasp-bench/1"},
         {"config", configs},
         {"seed", seed},
         {"machine", machine},
         {"scene_query_us", query_us},
         {"cases", cases},
         {"trials", trials}};
  return j.dump(2) + "\n";
}

std::string omplBenchmarkLog(const std::vector<TrialResult>& results, const OmplLogInfo& info) {
  // The text format of ompl::tools::Benchmark::saveResultsToStream (OMPL 1.5), one experiment
  // with one "planner" per configuration and handoff case.
  std::map<std::string, std::vector<const TrialResult*>> planners;
  std::vector<std::string> order;
  for (const TrialResult& r : results) {
    if (!r.finished) continue;
    const std::string name =
        "RRTConnect_" + r.config + "_" + std::to_string(r.handoffs_needed) + "handoffs";
    if (!planners.count(name)) order.push_back(name);
    planners[name].push_back(&r);
  }
  std::ostringstream o;
  o.precision(10);
  o << "OMPL version 1.5.2\n";
  o << "Experiment needle-regrasp\n";
  o << "Running on " << (info.host.empty() ? "UNKNOWN" : info.host) << "\n";
  o << "Starting at " << info.start_time << "\n";
  o << "<<<|\n" << info.setup << "\n|>>>\n";
  o << "<<<|\n" << info.cpu << "\n|>>>\n";
  o << info.seed << " is the random seed\n";
  o << info.time_limit_s << " seconds per run\n";
  o << 0 << " MB per run\n";
  o << info.runs_per_planner << " runs per planner\n";
  o << info.total_s << " seconds spent to collect the data\n";
  o << "1 enum type\nstatus";
  for (int i = 0; i < ompl::base::PlannerStatus::TYPE_COUNT; ++i)
    o << '|'
      << ompl::base::PlannerStatus(static_cast<ompl::base::PlannerStatus::StatusType>(i))
             .asString();
  o << "\n" << order.size() << " planners\n";
  const bool executed =
      std::any_of(results.begin(), results.end(), [](const TrialResult& r) { return r.executed; });
  for (const std::string& name : order) {
    o << name << "\n";
    o << "1 common properties\nhandoffs needed = " << planners[name].front()->handoffs_needed
      << "\n";
    std::vector<std::string> props = {"graph states INTEGER",
                                      "handoffs INTEGER",
                                      "motion checks INTEGER",
                                      "solved BOOLEAN",
                                      "state checks INTEGER",
                                      "status ENUM",
                                      "time REAL"};
    if (executed) props.push_back("verified BOOLEAN");
    o << props.size() << " properties for each run\n";
    for (const std::string& p : props) o << p << "\n";
    o << planners[name].size() << " runs\n";
    for (const TrialResult* r : planners[name]) {
      const int status = r->solved ? ompl::base::PlannerStatus::EXACT_SOLUTION
                                   : ompl::base::PlannerStatus::TIMEOUT;
      o << r->tree_nodes << "; " << r->plan_handoffs << "; " << r->motion_checks << "; "
        << (r->solved ? 1 : 0) << "; " << r->state_checks << "; " << status << "; " << r->time_s
        << "; ";
      if (executed) o << (r->executed_ok ? 1 : 0) << "; ";
      o << "\n";
    }
    o << ".\n";
  }
  return o.str();
}

std::string planningTimeSvg(const std::vector<TrialResult>& results, double time_limit_s) {
  // One row per (config, case): every solved trial a dot, the median a bar; log-scale time.
  std::vector<std::pair<std::string, int>> rows;
  for (const TrialResult& r : results)
    if (r.finished && std::find(rows.begin(), rows.end(),
                                std::make_pair(r.config, r.handoffs_needed)) == rows.end())
      rows.emplace_back(r.config, r.handoffs_needed);
  double tmin = 1e9, tmax = 0;
  for (const TrialResult& r : results)
    if (r.finished && r.solved) {
      tmin = std::min(tmin, r.time_s);
      tmax = std::max(tmax, r.time_s);
    }
  if (tmax <= 0) tmin = 1e-3, tmax = time_limit_s;
  const double lo = std::pow(10.0, std::floor(std::log10(std::max(tmin, 1e-5))));
  const double hi = std::pow(10.0, std::ceil(std::log10(std::max(tmax, lo * 10))));
  const int left = 190, width = 620, top = 40, row_h = 44;
  const int height = top + row_h * static_cast<int>(rows.size()) + 60;
  auto x = [&](double t) {
    return left + width * (std::log10(std::max(t, lo)) - std::log10(lo)) /
                      (std::log10(hi) - std::log10(lo));
  };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << left + width + 30 << "\" height=\""
    << height << "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << left
    << "\" y=\"22\" font-size=\"15\">Planning time per trial (log scale), solved trials</text>\n";
  for (double d = lo; d <= hi * 1.0001; d *= 10) {
    o << "<line x1=\"" << x(d) << "\" y1=\"" << top << "\" x2=\"" << x(d) << "\" y2=\""
      << height - 50 << "\" stroke=\"#ccc\"/>\n";
    std::ostringstream label;
    label << d << " s";
    o << "<text x=\"" << x(d) << "\" y=\"" << height - 32 << "\" text-anchor=\"middle\">"
      << label.str() << "</text>\n";
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    const int y = top + row_h * static_cast<int>(i) + row_h / 2;
    const bool paper = rows[i].first == "paper";
    const char* colour = paper ? "#c0392b" : "#2471a3";
    o << "<text x=\"" << left - 10 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">"
      << rows[i].first << ", " << rows[i].second << (rows[i].second == 1 ? " handoff" : " handoffs")
      << "</text>\n";
    std::vector<double> t;
    int k = 0;
    for (const TrialResult& r : results) {
      if (!r.finished || !r.solved || r.config != rows[i].first ||
          r.handoffs_needed != rows[i].second)
        continue;
      t.push_back(r.time_s);
      const double jitter = ((k++ * 7919) % 21 - 10) * 1.2;
      o << "<circle cx=\"" << x(r.time_s) << "\" cy=\"" << y + jitter << "\" r=\"2.5\" fill=\""
        << colour << "\" fill-opacity=\"0.5\"/>\n";
    }
    if (!t.empty()) {
      const double m = quantile(t, 0.5);
      o << "<line x1=\"" << x(m) << "\" y1=\"" << y - 16 << "\" x2=\"" << x(m) << "\" y2=\""
        << y + 16 << "\" stroke=\"black\" stroke-width=\"2\"/>\n";
    }
  }
  o << "<text x=\"" << left + width / 2 << "\" y=\"" << height - 10
    << "\" text-anchor=\"middle\">planning time (dots: trials, bar: median)</text>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace nr
