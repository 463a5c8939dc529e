// Owns running benchmark trials like the paper's Table IV: for each configuration and handoff
// case, seeded random problems (the same problems for every configuration), each put through
// the pipeline (plan; with execute also re-check, execute, verify). Trials run on worker
// threads; each result depends only on its seed, never on the schedule.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "core/bench_results.h"
#include "planning/regrasp_planner.h"

namespace nr {

struct BenchSettings {
  std::vector<PlannerConfig> configs;
  std::vector<int> cases{1, 2, 3};
  int trials = 100;
  unsigned seed = 1;
  double time_limit_s = 60;
  int threads = 1;
  bool execute = false;
  std::string write_problems_dir;  // when set, every generated problem is saved there
};

using ProgressFn = std::function<void(int done, int total)>;

class BenchRunner {
 public:
  BenchRunner(const World& world, BenchSettings settings);
  // Runs every trial; stops starting new ones once `stop` is set. Results are in a fixed order
  // (config, case, trial); unfinished ones have finished = false.
  std::vector<TrialResult> run(const std::atomic<bool>& stop, const ProgressFn& progress = {});
  static unsigned problemSeed(unsigned seed, int handoffs, int trial);

 private:
  const World& world_;
  BenchSettings s_;
};

// The cost of one scene query, measured now on states like the planner's (one arm holding the
// needle somewhere in reach, the other at home), each with its own allowed contacts.
struct QueryCost {
  double scene_query_us = 0;  // the planner's own query (planning model, contact filter)
  double full_query_us = 0;   // plain mj_kinematics + mj_collision on the physics model
};
std::vector<WorldSample> costModelSamples(const World& world, int count, unsigned seed);
QueryCost measureQueryCost(const World& world, const std::vector<WorldSample>& samples);

}  // namespace nr
