// Owns finishing a regrasp-bench run, from its settings to its outputs: for the regrasp cases
// the cost model it is measured against, its trials' statistics, the printed table and the
// results JSON, OMPL log and figure; for --stitch and --suture their summaries and results
// JSON. regrasp-bench runs the trials on its threads; the Python sweep runs the same trials on a
// Dask cluster and finishes them here, so both print and write the same.
#pragma once

#include <ctime>
#include <ostream>
#include <string>
#include <vector>

#include "benchmark/bench_runner.h"
#include "core/bench_results.h"

namespace nr {

// The flags of a run that shape its outputs, as regrasp-bench takes them.
struct RegraspBenchOptions {
  std::string handoffs = "1,2,3", config = "default", out, ompl_log, plot, given_dir;
  int planner_threads = 1;
  int throws = 4;  // --suture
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

// regrasp-bench --stitch's and --suture's finish: the machine, the run's settings and the
// summary; and the results JSON when --out is given. `scene`: where the trials ran.
void printStitchRun(std::ostream& out, const RegraspBenchOptions& o, const std::string& scene,
                    const std::string& machine, const std::vector<StitchTrialResult>& results);
void writeStitchRun(const RegraspBenchOptions& o, const std::string& machine,
                    const std::vector<StitchTrialResult>& results);
void printSutureRun(std::ostream& out, const RegraspBenchOptions& o, const std::string& scene,
                    const std::string& machine, const std::vector<SutureTrialResult>& results);
void writeSutureRun(const RegraspBenchOptions& o, const std::string& machine,
                    const std::vector<SutureTrialResult>& results);

}  // namespace nr
