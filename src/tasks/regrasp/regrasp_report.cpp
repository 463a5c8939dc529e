#include "tasks/regrasp/regrasp_report.h"

#include <ompl/base/PlannerStatus.h>
#include <ompl/config.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "core/columns.h"
#include "core/stats.h"

namespace nr {

namespace {

// Table IV's columns, read from the case statistics' field table.
std::vector<Column<CaseStats>> tableColumns(bool executed) {
  using C = Column<CaseStats>;
  std::vector<C> cols{C::of("config", 9, "config").leftAligned(),
                      C::made("case", 11,
                              [](const CaseStats& s) {
                                return std::to_string(s.handoffs) +
                                       (s.handoffs == 1 ? " handoff" : " handoffs");
                              })
                          .leftAligned(),
                      C::made("success", 9,
                              [](const CaseStats& s) {
                                return std::to_string(s.successes) + "/" + std::to_string(s.trials);
                              }),
                      C::of("mean s", 10, "mean_s"),
                      C::of("std s", 10, "std_s"),
                      C::of("min s", 10, "min_s"),
                      C::of("median s", 10, "median_s"),
                      C::of("p95 s", 10, "p95_s"),
                      C::of("max s", 10, "max_s"),
                      C::of("nodes", 8, "mean_tree_nodes", 1),
                      C::of("checks", 9, "mean_validity_checks", 0),
                      C::of(">N", 8, "extra_handoff_plans"),
                      C::of("infeasible", 12, "extra_infeasible"),
                      C::of("no motion", 11, "extra_no_direct_motion"),
                      C::of("missed", 8, "extra_missed")};
  if (executed)
    cols.push_back(C::made("executed", 10, [](const CaseStats& s) {
      return std::to_string(s.executed_ok) + "/" + std::to_string(s.executed);
    }));
  return cols;
}

}  // namespace

void printTable(std::ostream& out, const std::vector<CaseStats>& stats, bool executed) {
  const std::vector<Column<CaseStats>> cols = tableColumns(executed);
  printHeader(out, cols);
  out << "\n";
  for (const CaseStats& s : stats) {
    printRow(out, CaseStats::fields(), cols, s);
    if (s.noisy)
      out << "  misses " << s.misses << ", replans " << s.replans << ", drops " << s.drops
          << ", replanning " << std::fixed << std::setprecision(4) << s.mean_replan_s
          << " s per trial";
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

void printNoiseSweep(std::ostream& out, const std::vector<NoiseSweepEntry>& sweep) {
  out << "grasp noise sweep (each level x: slide x mm, roll 5x deg; observation as set)\n";
  out << std::left << std::setw(10) << "level mm" << std::setw(8) << "mode";
  if (!sweep.empty())
    for (const CaseStats& c : sweep.front().stats)
      out << std::setw(13) << (std::to_string(c.handoffs) + " handoffs");
  out << std::right << std::setw(8) << "misses" << std::setw(9) << "replans" << std::setw(7)
      << "drops" << std::setw(15) << "replan s/trial" << std::setw(15) << "per replan s"
      << "\n";
  for (const NoiseSweepEntry& e : sweep) {
    std::ostringstream level;
    level << e.level;
    out << std::left << std::setw(10) << level.str() << std::setw(8)
        << (e.closed_loop ? "closed" : "open");
    int misses = 0, replans = 0, drops = 0, trials = 0;
    double replan_s = 0;
    for (const CaseStats& c : e.stats) {
      out << std::setw(13) << (std::to_string(c.executed_ok) + "/" + std::to_string(c.executed));
      misses += c.misses;
      replans += c.replans;
      drops += c.drops;
      replan_s += c.mean_replan_s * c.trials;
      trials += c.trials;
    }
    out << std::right << std::setw(8) << misses << std::setw(9) << replans << std::setw(7) << drops
        << std::fixed << std::setprecision(4) << std::setw(15)
        << (trials > 0 ? replan_s / trials : 0.0) << std::setw(15)
        << (replans > 0 ? replan_s / replans : 0.0) << "\n";
    out.unsetf(std::ios::fixed);
  }
}

std::string noiseSweepSvg(const std::vector<NoiseSweepEntry>& sweep) {
  const int left = 70, width = 560, top = 50, height = 320;
  double top_level = 0;
  for (const NoiseSweepEntry& e : sweep) top_level = std::max(top_level, e.level);
  if (top_level <= 0) top_level = 1;
  auto x = [&](double level) { return left + width * level / top_level; };
  auto y = [&](double share) { return top + height * (1 - share); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << left + width + 170 << "\" height=\""
    << top + height + 60 << "\" font-family=\"sans-serif\" font-size=\"13\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"" << left
    << "\" y=\"24\" font-size=\"15\">Executed and verified against grasp noise (x mm, 5x deg)"
    << "</text>\n";
  for (int p = 0; p <= 100; p += 20)
    o << "<line x1=\"" << left << "\" y1=\"" << y(p / 100.0) << "\" x2=\"" << left + width
      << "\" y2=\"" << y(p / 100.0) << "\" stroke=\"#ddd\"/>\n<text x=\"" << left - 8 << "\" y=\""
      << y(p / 100.0) + 4 << "\" text-anchor=\"end\">" << p << "%</text>\n";
  for (const NoiseSweepEntry& e : sweep)
    if (e.closed_loop)
      o << "<text x=\"" << x(e.level) << "\" y=\"" << top + height + 20
        << "\" text-anchor=\"middle\">" << e.level << "</text>\n";
  o << "<text x=\"" << left + width / 2 << "\" y=\"" << top + height + 42
    << "\" text-anchor=\"middle\">grasp noise level (mm)</text>\n";
  const char* colours[] = {"#2471a3", "#c0392b", "#1e8449", "#7d3c98"};
  const size_t cases = sweep.empty() ? 0 : sweep.front().stats.size();
  for (size_t c = 0; c < cases; ++c)
    for (bool closed : {true, false}) {
      o << "<polyline fill=\"none\" stroke=\"" << colours[c % 4] << "\" stroke-width=\"2\""
        << (closed ? "" : " stroke-dasharray=\"6 4\"") << " points=\"";
      for (const NoiseSweepEntry& e : sweep) {
        if (e.closed_loop != closed || c >= e.stats.size()) continue;
        const CaseStats& s = e.stats[c];
        o << x(e.level) << "," << y(s.executed ? double(s.executed_ok) / s.executed : 0) << " ";
      }
      const int row = static_cast<int>(c * 2 + (closed ? 0 : 1));
      o << "\"/>\n<text x=\"" << left + width + 12 << "\" y=\"" << top + 14 + 20 * row
        << "\" fill=\"" << colours[c % 4] << "\">" << sweep.front().stats[c].handoffs
        << " handoffs, " << (closed ? "closed" : "open") << "</text>\n";
    }
  o << "</svg>\n";
  return o.str();
}

}  // namespace nr
