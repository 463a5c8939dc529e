// Owns growing one solve's RRT-Connect trees between its start and goal on the solve's threads:
// OMPL's own RRTConnect when there is one (deterministic given the seed), ParallelRRTConnect on
// shared trees when there are more. The first thread to connect the trees cancels the others'
// checks; the first thread's answers count again once the search is over (it polishes the plan).
#pragma once

#include <ompl/base/PlannerTerminationCondition.h>

#include <vector>

#include "planning/solve_threads.h"

namespace nr {

struct TreeResult {
  bool solved = false;
  std::vector<HybridState> path;
  int tree_nodes = 0;
};

TreeResult growTrees(SolveThreads& threads, double range, const HybridState& start,
                     const HybridState& goal, const ompl::base::PlannerTerminationCondition& ptc);

}  // namespace nr
