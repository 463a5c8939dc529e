// Owns one regrasp benchmark run as regrasp-bench makes it, from its settings to its outputs:
// the cost model it is measured against, its trials' statistics, the printed table and the
// results JSON, OMPL log and figure. regrasp-bench runs the trials on its threads; the Python
// sweep runs the same trials on a Dask cluster and finishes them here, so both print and write
// the same.
#pragma once

#include <ctime>
#include <ostream>
#include <string>
#include <vector>

#include "benchmark/bench_runner.h"

namespace nr {

// The flags of a regrasp run that shape its outputs, as regrasp-bench takes them.
struct RegraspBenchOptions {
  std::string handoffs = "1,2,3", config = "default", out, ompl_log, plot, given_dir;
  int planner_threads = 1;
  BenchSettings s;
};

// "host, CPU model, N threads"
std::string machineDescription();

// "1,2,3" -> {1, 2, 3}; InputError naming --handoffs otherwise.
std::vector<int> parseHandoffCases(const std::string& text);

// The planner configurations `config` names ("paper", "default", "both"), each with
// `planner_threads`.
std::vector<PlannerConfig> benchConfigs(const std::string& config, int planner_threads);

// A run's trials, and what they were measured against.
struct RegraspRun {
  std::vector<TrialResult> results;
  std::vector<CaseStats> stats;
  QueryCost cost;
  double distance_share = 0;  // of the run's scene queries, those with distances
  std::string machine;
  std::time_t started = 0;
  double total_s = 0;
};

// The cost model measured now in `world`, the machine, and the start time: what a run's
// trials are then added to.
RegraspRun beginRegraspRun(const World& world);
// Takes the finished trials (in the runner's order) and the wall time they took.
void finishRegraspRun(RegraspRun& run, std::vector<TrialResult> results, double total_s);

void printRegraspRun(std::ostream& out, const RegraspBenchOptions& o, const RegraspRun& run);
// Writes --out, --ompl-log and --plot, each whole, those that were asked for.
void writeRegraspRun(const RegraspBenchOptions& o, const RegraspRun& run);

}  // namespace nr
