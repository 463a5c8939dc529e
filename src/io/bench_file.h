// Owns the benchmark results file (format "needle-regrasp-bench/1", INTERFACES.md): the
// per-case statistics and every finished trial; and the stitch and suture benchmarks'.
#pragma once

#include <string>
#include <vector>

#include "core/bench_results.h"

namespace nr {

struct BenchRunInfo {
  std::string configs;  // "paper", "default" or "both"
  unsigned seed = 1;
  std::string machine;
  std::string problems_dir;   // set when the problems came from files
  int planner_threads = 1;    // threads per solve
  double scene_query_us = 0;  // one of the planner's own scene queries, in the run's mix
  double clearance_query_us = 0, distance_query_us = 0;  // its two kinds
  double distance_query_share = 0;                       // of the run's queries
  double full_query_us = 0;  // mj_kinematics + mj_collision on the full physics model
};

std::string benchJson(const std::vector<CaseStats>& stats, const std::vector<TrialResult>& results,
                      const BenchRunInfo& info);

// regrasp-bench --noise-sweep's results (format "needle-regrasp-noise-sweep/1"): one entry per
// level and mode, its grasp and observation noise and its cases as benchJson gives them.
std::string noiseSweepJson(const std::vector<NoiseSweepEntry>& sweep, double observe_mm,
                           double observe_deg, const BenchRunInfo& info);

// The stitch benchmark's results (format "needle-regrasp-stitch-bench/1", docs/INTERFACES.md):
// every finished trial as it ran.
std::string stitchBenchJson(const std::vector<StitchTrialResult>& results, unsigned seed,
                            const std::string& machine);

// The running-suture benchmark's results (format "needle-regrasp-suture-bench/1",
// docs/INTERFACES.md): every finished trial.
std::string sutureBenchJson(const std::vector<SutureTrialResult>& results, unsigned seed,
                            const std::string& machine);

}  // namespace nr
