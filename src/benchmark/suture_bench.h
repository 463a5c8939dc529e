// Owns the running-suture benchmark (regrasp-bench --suture): seeded random wounds on the tissue
// pad from random starts (or given suture problems), each put through the pipeline (choose every
// throw's driver and puller, then per throw regrasp, drive, tip handoff and pull; with execute
// also re-check, execute, verify), and its printed summary. With one planner thread and no solve
// at the time limit, each result depends only on its seed, never on the schedule.
#pragma once

#include <atomic>
#include <ostream>
#include <vector>

#include "benchmark/bench_runner.h"
#include "core/bench_results.h"
#include "world/problem_generator.h"

namespace nr {

// The case number in a suture trial's problem seed (BenchRunner::problemSeed): the regrasp
// cases are 1-3 and the stitch's 0.
inline constexpr int kSutureCase = 4;

// `world` must be a suture scene's (one with a tissue pad). Of `settings`, the first config,
// `trials`, `seed`, `time_limit_s`, `threads`, `execute`, `write_problems_dir` and `problems`
// (suture problems, run instead of drawn ones) apply.
std::vector<SutureTrialResult> runSutureTrials(const World& world, const BenchSettings& settings,
                                               const SutureDrawParams& draw,
                                               const std::atomic<bool>& stop,
                                               const ProgressFn& progress = {});
// Only trials `which`, their results in that order (a trial's result depends on its number
// alone, so any split gives the same results).
std::vector<SutureTrialResult> runSutureTrials(const World& world, const BenchSettings& settings,
                                               const SutureDrawParams& draw,
                                               const std::vector<size_t>& which,
                                               const std::atomic<bool>& stop,
                                               const ProgressFn& progress = {});
// The trials that run: `trials`, or the given problems.
size_t sutureTrialCount(const BenchSettings& settings);

// Sutures and throws completed, psi_out and handoffs per throw, planning time per throw and per
// suture by part (median, mean, max), executed errors (max over throws), and every infeasible
// wound (which throw, why) and every miss.
void printSutureSummary(std::ostream& out, const std::vector<SutureTrialResult>& results,
                        bool executed);

}  // namespace nr
