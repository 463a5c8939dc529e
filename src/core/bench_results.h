// Owns the results of benchmark trials as plain data, and their statistics per configuration
// and handoff case: the paper's Table IV columns (mean, std, min, max) plus median and p95.
#pragma once

#include <string>
#include <vector>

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
  // found by sampling at the scarcest level of a shortest route (benchmark/bench_runner.h).
  int direct_states = -1, direct_motions = -1;
  bool executed = false, executed_ok = false;
  std::string failure;  // why execution or the re-check failed
  // Under a grasp-error model: what the run met and did (report.json's "uncertainty").
  bool noisy = false, dropped = false;
  int misses = 0, replans = 0, corrections = 0;
  double replan_s = 0;
};

struct CaseStats {
  std::string config;
  int handoffs = 0, trials = 0, successes = 0;
  double mean_s = 0, std_s = 0, min_s = 0, median_s = 0, p95_s = 0, max_s = 0;
  double mean_tree_nodes = 0, mean_validity_checks = 0, mean_scene_queries = 0;
  double mean_distance_queries = 0;  // of the scene queries, those with distances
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
};

// The q-quantile (0..1) with linear interpolation between closest ranks; NaN when empty.
double quantile(std::vector<double> values, double q);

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

// One random stitch (regrasp-bench --stitch): the holder choice, the regrasp into its pre-drive
// state, the drive, and with execution the stitch errors measured in the executed run.
struct StitchTrialResult {
  int trial = 0;
  unsigned problem_seed = 0;
  double bite_mm = 0;
  bool finished = false;  // false: not run (interrupted)
  // No allowed holder can drive it (the best candidate's first failure in `failure`): the
  // stitch is infeasible, not a planner miss.
  bool infeasible = false;
  int holders_feasible = 0;  // of the 296
  int arm = 0, grasp = -1;
  double drive_margin = 0;
  int handoffs = 0, handoffs_needed = 0;
  bool solved = false;  // the regrasp into the pre-drive state
  // Planning time: choosing the holder, the regrasp, making the drive; `time_s` is their sum.
  double choice_s = 0, regrasp_s = 0, drive_s = 0, time_s = 0;
  bool executed = false, verified = false;
  double entry_error_mm = 0, exit_error_mm = 0, max_off_circle_mm = 0;
  std::string failure;
};

// One random running suture (regrasp-bench --suture): every throw's choice, regrasp, drive, tip
// handoff and pull, and with execution each throw's errors measured in the executed run.
struct SutureTrialResult {
  int trial = 0;
  unsigned problem_seed = 0;
  std::string problem;  // the file it was read from, with --problems
  int throws = 0;       // asked for
  double bite_mm = 0, spacing_mm = 0;
  bool finished = false;  // false: not run (interrupted)
  // No (driver, puller) pair can make one of its throws (`infeasible_throw`, from 1; the reason
  // in `failure`): the wound is infeasible, not a planner miss.
  bool infeasible = false;
  int infeasible_throw = 0;
  bool solved = false;  // every throw's regrasp
  // Per throw planned, in order: its psi_out, the regrasp's handoffs, its planning time (choice,
  // regrasp, drive, tip handoff and pull).
  std::vector<double> psi_out, throw_time_s;
  std::vector<int> handoffs;
  // The suture's planning time, by part; `time_s` is their sum.
  double choice_s = 0, regrasp_s = 0, drive_s = 0, pull_s = 0, time_s = 0;
  bool executed = false, verified = false;
  int throws_verified = 0;
  // Over its throws, as executed: the largest errors, and the lowest pulled height.
  double entry_error_mm = 0, exit_error_mm = 0, max_off_circle_mm = 0, pull_off_circle_mm = 0;
  double pulled_height_mm = 0;
  std::string failure;
};

}  // namespace nr
