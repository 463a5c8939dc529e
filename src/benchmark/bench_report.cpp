#include "benchmark/bench_report.h"

#include <ompl/base/PlannerStatus.h>
#include <ompl/config.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

namespace nr {

void printTable(std::ostream& out, const std::vector<CaseStats>& stats, bool executed) {
  out << std::left << std::setw(9) << "config" << std::setw(11) << "case" << std::right
      << std::setw(9) << "success" << std::setw(10) << "mean s" << std::setw(10) << "std s"
      << std::setw(10) << "min s" << std::setw(10) << "median s" << std::setw(10) << "p95 s"
      << std::setw(10) << "max s" << std::setw(8) << "nodes" << std::setw(9) << "checks"
      << std::setw(8) << ">N" << std::setw(12) << "infeasible" << std::setw(11) << "no motion"
      << std::setw(8) << "missed";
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
        << std::setw(9) << s.mean_validity_checks << std::setw(8) << s.extra_handoff_plans
        << std::setw(12) << s.extra_infeasible << std::setw(11) << s.extra_no_motion << std::setw(8)
        << s.extra_missed;
    if (executed)
      out << std::setw(10) << (std::to_string(s.executed_ok) + "/" + std::to_string(s.executed));
    if (s.noisy)
      out << "  misses " << s.misses << ", replans " << s.replans << ", drops " << s.drops
          << ", replanning " << std::setprecision(4) << s.mean_replan_s << " s per trial";
    out << "\n";
  }
  out.unsetf(std::ios::fixed);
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
  // Debian's ompl/config.h leaves OMPL_VERSION empty; the numbers are in its parts.
  o << "OMPL version " << OMPL_MAJOR_VERSION << "." << OMPL_MINOR_VERSION << "."
    << OMPL_PATCH_VERSION << "\n";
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
