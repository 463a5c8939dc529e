// Owns the regrasp benchmark's results as plain data (the paper's Table IV and more): one trial's
// result, the statistics of a (configuration, handoff case) over its trials (Table IV's mean,
// std, min and max, plus median and p95), and one level of a grasp-noise sweep; each with the
// field table that writes it into the results file and the Python dicts.
#pragma once

#include <string>
#include <vector>

#include "core/field_table.h"

namespace nr {

struct TrialResult {
  std::string config;
  int handoffs_needed = 0;
  int trial = 0;
  unsigned problem_seed = 0;  // the generator's seed of a drawn problem (0 for a file's)
  unsigned planner_seed = 0;  // the seed the solve ran with (the problem's)
  std::string problem_file;   // set when the problem came from a file
  bool finished = false;      // false: not run (interrupted)
  bool solved = false;
  double time_s = 0;
  int tree_nodes = 0;
  long state_checks = 0, motion_checks = 0, scene_queries = 0, distance_queries = 0;
  int plan_handoffs = 0;
  long routes_planned = 0;  // handoff free paths planned while solving
  // For a plan with more handoffs than N (-1 otherwise): both-holding states and handoff motions
  // found by sampling at the scarcest level of a shortest route (tasks/regrasp/direct_probe.h).
  int direct_states = -1, direct_motions = -1;
  bool executed = false, executed_ok = false;
  std::string failure;  // why execution or the re-check failed
  // Under a grasp-error model: what the run met and did (report.json's "uncertainty").
  bool noisy = false, dropped = false;
  int misses = 0, replans = 0, corrections = 0;
  double replan_s = 0;
  static const FieldTable<TrialResult>& fields();
};

struct CaseStats {
  std::string config;
  int handoffs = 0, trials = 0, successes = 0;
  double mean_s = 0, std_s = 0, min_s = 0, median_s = 0, p95_s = 0, max_s = 0;
  double mean_tree_nodes = 0, mean_validity_checks = 0, mean_scene_queries = 0;
  double mean_distance_queries = 0;  // of the scene queries, those with distances
  double cost_floor_s = 0;           // the scene queries' cost at the run's measured cost model
  // The share of the mean solve beyond that floor (1 - cost_floor_s / mean_s): what the planner
  // spends outside the scene's queries (making and bounding motions, trees, routing). NaN
  // unless every trial was solved (the floor counts them all, the mean only the solved).
  double overhead_share = 0;
  int executed_ok = 0, executed = 0;
  // Under a grasp-error model: misses, replans and drops summed over the trials, and the
  // planning time replanning added, per trial.
  bool noisy = false;
  int misses = 0, replans = 0, drops = 0;
  double mean_replan_s = 0;
  int extra_handoff_plans = 0;  // solved plans with more handoffs than Table I's N
  // Of those: no both-holding state found (infeasible), states but no handoff motion, and a
  // direct handoff motion found (the planner missed it).
  int extra_infeasible = 0, extra_no_motion = 0, extra_missed = 0;
  static const FieldTable<CaseStats>& fields();
};

// Over the finished trials of each (config, case), in order of first appearance; times of
// solved trials only (NaN when none solved).
std::vector<CaseStats> summarize(const std::vector<TrialResult>& results);

// One level and mode of regrasp-bench --noise-sweep: grasp noise of `level` mm and 5 x `level`
// deg, closed-loop or open-loop, and its cases' statistics.
struct NoiseSweepEntry {
  double level = 0;
  bool closed_loop = true;
  std::vector<CaseStats> stats;
};

}  // namespace nr
