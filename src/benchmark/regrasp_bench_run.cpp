#include "benchmark/regrasp_bench_run.h"

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <thread>

#include "benchmark/bench_report.h"
#include "benchmark/stitch_bench.h"
#include "benchmark/suture_bench.h"
#include "core/input_error.h"
#include "io/atomic_file.h"
#include "io/bench_file.h"

namespace nr {

std::string machineDescription() {
  char host[256] = "unknown";
  gethostname(host, sizeof(host) - 1);
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return std::string(host) + ", " + model + ", " +
         std::to_string(std::thread::hardware_concurrency()) + " threads";
}

std::vector<int> parseHandoffCases(const std::string& text) {
  std::vector<int> cases;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item != "1" && item != "2" && item != "3")
      throw InputError("--handoffs", "", "each case must be 1, 2 or 3, got \"" + item + "\"");
    cases.push_back(std::stoi(item));
  }
  if (cases.empty()) throw InputError("--handoffs", "", "no cases given");
  return cases;
}

std::vector<PlannerConfig> benchConfigs(const std::string& config, int planner_threads) {
  std::vector<PlannerConfig> configs;
  if (config == "paper" || config == "both") configs.push_back(PlannerConfig::paper());
  if (config == "default" || config == "both") configs.push_back(PlannerConfig::defaults());
  if (configs.empty())
    throw InputError("--config", "", "must be paper, default or both, not \"" + config + "\"");
  for (PlannerConfig& c : configs) c.planner_threads = planner_threads;
  return configs;
}

RegraspRun beginRegraspRun(const World& world) {
  RegraspRun run;
  run.cost = measureQueryCost(world, costModelSamples(world, 2000, 12345));
  run.machine = machineDescription();
  run.started = std::time(nullptr);
  return run;
}

void finishRegraspRun(RegraspRun& run, std::vector<TrialResult> results, double total_s) {
  run.results = std::move(results);
  run.total_s = total_s;
  run.stats = summarize(run.results);
  // The planner asks two kinds of query; one of its queries costs their mix in this run.
  double all = 0, with_distances = 0;
  for (const TrialResult& r : run.results)
    if (r.finished) {
      all += static_cast<double>(r.scene_queries);
      with_distances += static_cast<double>(r.distance_queries);
    }
  run.distance_share = all > 0 ? with_distances / all : 0;
}

namespace {

void printCostModel(std::ostream& out, const RegraspRun& run) {
  const QueryCost& cost = run.cost;
  out << std::fixed << std::setprecision(2) << "\ncost model, measured now: a planner query "
      << cost.planner_query_us(run.distance_share) << " us (validity " << cost.clearance_query_us
      << " us, with distances " << cost.distance_query_us << " us, " << std::setprecision(0)
      << 100 * run.distance_share << std::setprecision(2) << "% of them); a full-model query "
      << cost.full_query_us << " us\n";
  for (const CaseStats& c : run.stats) {
    const double floor_us =
        (c.mean_scene_queries - c.mean_distance_queries) * cost.clearance_query_us +
        c.mean_distance_queries * cost.distance_query_us;
    out << "  " << c.config << ", " << c.handoffs << " handoffs: " << c.mean_scene_queries
        << " queries/solve (" << c.mean_distance_queries << " with distances) = " << floor_us * 1e-3
        << " ms floor; measured mean " << c.mean_s * 1e3 << " ms\n";
  }
}

}  // namespace

void printRegraspRun(std::ostream& out, const RegraspBenchOptions& o, const RegraspRun& run) {
  const BenchSettings& s = o.s;
  out << "machine: " << run.machine << "\n";
  if (s.problems.empty())
    out << "seed " << s.seed << ", " << s.trials << " trials per case";
  else
    out << s.problems.size() << " problems from " << o.given_dir;
  out << ", limit " << s.time_limit_s << " s, " << s.threads << " thread(s), " << o.planner_threads
      << " planner thread(s) per solve\n\n";
  printTable(out, run.stats, s.execute);
  printCostModel(out, run);
  int at_limit = 0;
  double overshoot = 0;
  for (const TrialResult& r : run.results)
    if (r.finished && !r.solved) {
      ++at_limit;
      overshoot = std::max(overshoot, r.time_s - s.time_limit_s);
    }
  if (at_limit > 0)
    out << "\n"
        << at_limit
        << " solves ended at the time limit; the most any ran past it: " << overshoot * 1e3
        << " ms\n";
  if (o.config != "both") return;
  out << "\npaper / default:\n";
  for (const CaseStats& p : run.stats)
    for (const CaseStats& d : run.stats)
      if (p.config == "paper" && d.config == "default" && p.handoffs == d.handoffs)
        out << "  " << p.handoffs << " handoffs: mean " << p.mean_s / d.mean_s << "x, median "
            << p.median_s / d.median_s << "x\n";
}

void writeRegraspRun(const RegraspBenchOptions& o, const RegraspRun& run) {
  const BenchSettings& s = o.s;
  if (!o.out.empty()) {
    BenchRunInfo info;
    info.configs = o.config;
    info.seed = s.seed;
    info.machine = run.machine;
    info.problems_dir = o.given_dir;
    info.planner_threads = o.planner_threads;
    info.scene_query_us = run.cost.planner_query_us(run.distance_share);
    info.clearance_query_us = run.cost.clearance_query_us;
    info.distance_query_us = run.cost.distance_query_us;
    info.distance_query_share = run.distance_share;
    info.full_query_us = run.cost.full_query_us;
    writeFileAtomically(o.out, benchJson(run.stats, run.results, info));
  }
  if (!o.ompl_log.empty()) {
    OmplLogInfo info;
    info.host = run.machine.substr(0, run.machine.find(','));
    info.cpu = run.machine;
    info.setup = "needle regrasp, configs " + o.config + ", cases " + o.handoffs;
    char when[32];
    std::strftime(when, sizeof(when), "%Y-%m-%dT%H:%M:%S", std::gmtime(&run.started));
    info.start_time = when;
    info.seed = s.seed;
    info.time_limit_s = s.time_limit_s;
    info.total_s = run.total_s;
    info.runs_per_planner = s.trials;
    writeFileAtomically(o.ompl_log, omplBenchmarkLog(run.results, info));
  }
  if (!o.plot.empty()) writeFileAtomically(o.plot, planningTimeSvg(run.results, s.time_limit_s));
}

namespace {

void printSettings(std::ostream& out, const RegraspBenchOptions& o) {
  const PlannerConfig& config = o.s.configs.front();
  out << ", config " << config.name << ", limit " << o.s.time_limit_s << " s, " << o.s.threads
      << " thread(s), " << config.planner_threads << " planner thread(s) per solve\n\n";
}

}  // namespace

void printStitchRun(std::ostream& out, const RegraspBenchOptions& o, const std::string& scene,
                    const std::string& machine, const std::vector<StitchTrialResult>& results) {
  out << "machine: " << machine << "\n"
      << "stitches in " << scene << ", seed " << o.s.seed;
  printSettings(out, o);
  printStitchSummary(out, results, o.s.execute);
}

void writeStitchRun(const RegraspBenchOptions& o, const std::string& machine,
                    const std::vector<StitchTrialResult>& results) {
  if (!o.out.empty()) writeFileAtomically(o.out, stitchBenchJson(results, o.s.seed, machine));
}

void printSutureRun(std::ostream& out, const RegraspBenchOptions& o, const std::string& scene,
                    const std::string& machine, const std::vector<SutureTrialResult>& results) {
  out << "machine: " << machine << "\n";
  if (o.s.problems.empty())
    out << "sutures of " << o.throws << " throws in " << scene << ", seed " << o.s.seed;
  else
    out << o.s.problems.size() << " suture problems from " << o.given_dir;
  printSettings(out, o);
  printSutureSummary(out, results, o.s.execute);
}

void writeSutureRun(const RegraspBenchOptions& o, const std::string& machine,
                    const std::vector<SutureTrialResult>& results) {
  if (!o.out.empty()) writeFileAtomically(o.out, sutureBenchJson(results, o.s.seed, machine));
}

}  // namespace nr
