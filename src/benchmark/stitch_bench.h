// Owns the stitch benchmark (regrasp-bench --stitch): seeded random stitches on the tissue pad
// from random starts, each put through the pipeline (choose the holder, regrasp into its
// pre-drive state, drive; with execute also re-check, execute, verify), and its printed summary.
// With one planner thread and no solve at the time limit, each result depends only on its seed,
// never on the schedule.
#pragma once

#include <atomic>
#include <ostream>
#include <vector>

#include "benchmark/bench_runner.h"
#include "core/bench_results.h"
#include "world/problem_generator.h"

namespace nr {

// `world` must be a suture scene's (one with a tissue pad). Of `settings`, the first config,
// `trials`, `seed`, `time_limit_s`, `threads`, `execute` and `write_problems_dir` apply.
std::vector<StitchTrialResult> runStitchTrials(const World& world, const BenchSettings& settings,
                                               const StitchDrawParams& draw,
                                               const std::atomic<bool>& stop,
                                               const ProgressFn& progress = {});
// Only trials `which`, their results in that order (a trial's result depends on its number
// alone, so any split gives the same results).
std::vector<StitchTrialResult> runStitchTrials(const World& world, const BenchSettings& settings,
                                               const StitchDrawParams& draw,
                                               const std::vector<size_t>& which,
                                               const std::atomic<bool>& stop,
                                               const ProgressFn& progress = {});
// The trials that run: `trials`, or the given problems.
size_t stitchTrialCount(const BenchSettings& settings);

// Success, holders feasible per stitch, the chosen margin, planning time and executed errors
// (median and extremes), and every miss with its reason.
void printStitchSummary(std::ostream& out, const std::vector<StitchTrialResult>& results,
                        bool executed);

}  // namespace nr
