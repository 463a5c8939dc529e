// Owns the regrasp benchmark (regrasp-bench, the paper's Table IV and more): for each planner
// configuration and Table I case, seeded random problems (the same for every configuration) or the
// problem files given, in a fixed order (configuration, case, trial); each trial's result (its
// planning, and with execution its verdict); and what a run prints and writes: the table, the
// cost model the run is measured against, the results JSON, the OMPL log and the figure, or a
// grasp-noise sweep's table, JSON and figure.
#pragma once

#include <memory>

#include "tasks/task_bench.h"

namespace nr {

std::unique_ptr<TrialSet> regraspTrials(const World& world, const BenchSettings& s);
std::unique_ptr<Bench> regraspBench(const BenchOptions& o);

}  // namespace nr
