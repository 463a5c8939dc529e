// Owns running benchmark trials like the paper's Table IV: for each configuration and handoff
// case, seeded random problems (the same problems for every configuration), solved with a time
// limit, optionally built into plans, re-checked and executed. Trials run on worker threads;
// each result depends only on its seed, never on the schedule.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "planning/regrasp_planner.h"

namespace nr {

struct TrialResult {
  std::string config;
  int handoffs_needed = 0;
  int trial = 0;
  unsigned problem_seed = 0;
  bool finished = false;  // false: not run (interrupted)
  bool solved = false;
  double time_s = 0;
  int tree_nodes = 0;
  long state_checks = 0, motion_checks = 0, samples_checked = 0;
  int plan_handoffs = 0;
  bool executed = false, executed_ok = false;
  std::string failure;  // why execution or the re-check failed
};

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
  BenchRunner(const RegraspContext& ctx, BenchSettings settings);
  // Runs every trial; stops starting new ones once `stop` is set. Results are in a fixed order
  // (config, case, trial); unfinished ones have finished = false.
  std::vector<TrialResult> run(const std::atomic<bool>& stop, const ProgressFn& progress = {});
  static unsigned problemSeed(unsigned seed, int handoffs, int trial);

 private:
  const RegraspContext& ctx_;
  BenchSettings s_;
};

}  // namespace nr
