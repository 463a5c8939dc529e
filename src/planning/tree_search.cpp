#include "planning/tree_search.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include "planning/parallel_rrt_connect.h"

namespace nr {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// The goal is the goal state itself: OMPL's threshold only absorbs its rounding.
constexpr double kGoalThreshold = 1e-9;

ob::PlannerPtr makePlanner(SolveThreads& threads, double range,
                           const ob::ProblemDefinitionPtr& pdef) {
  if (threads.size() == 1) {
    auto rrt = std::make_shared<og::RRTConnect>(threads[0].si);
    rrt->setRange(range);
    rrt->setProblemDefinition(pdef);
    // Trees are small (tens to hundreds of nodes) and linear search is deterministic. This also
    // runs the planner's setup.
    rrt->setNearestNeighbors<ompl::NearestNeighborsLinear>();
    return rrt;
  }
  std::vector<ob::SpaceInformationPtr> sis;
  for (size_t i = 0; i < threads.size(); ++i) sis.push_back(threads[i].si);
  auto p = std::make_shared<ParallelRRTConnect>(sis, range, *threads.pool());
  // While the trees grow, what any thread checks is not the plan yet: once one has connected
  // them, every other check under way ends within a query.
  p->setOnDone([&threads] { threads.cancelAll(); });
  p->setProblemDefinition(pdef);
  p->setup();
  return p;
}

}  // namespace

TreeResult growTrees(SolveThreads& threads, double range, const HybridState& start,
                     const HybridState& goal, const ob::PlannerTerminationCondition& ptc) {
  const ob::SpaceInformationPtr& si = threads[0].si;
  ob::ScopedState<> s(si), g(si);
  HybridStateSpace::set(s.get(), start.needle, start.held);
  HybridStateSpace::set(g.get(), goal.needle, goal.held);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g, kGoalThreshold);
  const ob::PlannerPtr planner = makePlanner(threads, range, pdef);
  const ob::PlannerStatus status = planner->solve(ptc);
  // From here on the first thread checks the plan: never cut short. (One thread is not
  // cancelled by its own search; a leg's token is its searching thread's, not to be re-armed
  // here.)
  if (threads.size() > 1) threads[0].cancel.reset();
  TreeResult r;
  r.solved = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  if (r.solved)
    for (const ob::State* st : pdef->getSolutionPath()->as<og::PathGeometric>()->getStates())
      r.path.push_back(HybridState{HybridStateSpace::pose(st), HybridStateSpace::heldBy(st)});
  ob::PlannerData data(si);
  planner->getPlannerData(data);
  r.tree_nodes = static_cast<int>(data.numVertices());
  return r;
}

}  // namespace nr
