#include "planning/regrasp_planner.h"

#include <ompl/util/Console.h>
#include <ompl/util/Time.h>

#include <stdexcept>

#include "core/problem.h"
#include "core/worker_pool.h"
#include "planning/path_polish.h"
#include "planning/solve_threads.h"
#include "planning/tree_search.h"

namespace nr {
namespace ob = ompl::base;

void keepOnlyPlannerWarnings() { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }

RegraspPlanner::RegraspPlanner(const World& ctx, PlannerConfig config)
    : ctx_(ctx), config_(std::move(config)), primitives_(ctx, config_.resolution) {
  const int threads = std::max(1, config_.planner_threads);
  if (threads > 1) pool_ = std::make_unique<WorkerPool>(threads - 1);
  threads_ = std::make_unique<SolveThreads>(ctx_, config_, primitives_, threads, pool_.get());
}

RegraspPlanner::~RegraspPlanner() = default;

PlanningResult RegraspPlanner::solve(const HybridState& start, const HybridState& goal,
                                     double time_limit_s, unsigned seed,
                                     const std::atomic<bool>* stop) {
  if (!validTimeLimit(time_limit_s))
    throw std::invalid_argument("RegraspPlanner::solve: a time limit " +
                                std::string(kTimeLimitRule));
  const auto t0 = std::chrono::steady_clock::now();
  threads_->prepare(start, goal, seed, tether_);
  PlanningResult r = search(*threads_, start, goal, time_limit_s, seed, stop, nullptr, true);
  // Wall time of the whole solve: preparing the threads counts.
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.searches = static_cast<int>(threads_->size());
  return r;
}

PlanningResult RegraspPlanner::searchLeg(SolveThread& on, const HybridState& a,
                                         const HybridState& b, double time_limit_s, unsigned seed,
                                         const std::atomic<bool>* stop) {
  SolveThreads leg(ctx_, config_, primitives_, on);
  leg.prepare(a, b, seed, tether_);
  return search(leg, a, b, time_limit_s, seed, stop, &on.cancel, false);
}

PlanningResult RegraspPlanner::search(SolveThreads& threads, const HybridState& start,
                                      const HybridState& goal, double time_limit_s, unsigned seed,
                                      const std::atomic<bool>* stop, const CancelToken* abandon,
                                      bool direct_search) {
  const auto t0 = ompl::time::now();
  const auto time_left = [&] {
    return std::max(0.0, time_limit_s - ompl::time::seconds(ompl::time::now() - t0));
  };
  std::vector<long> queries0, distance0;
  for (size_t i = 0; i < threads.size(); ++i) {
    queries0.push_back(threads[i].query.queries());
    distance0.push_back(threads[i].query.distanceQueries());
  }
  ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(time_left());
  if (stop || abandon)
    ptc = ob::plannerOrTerminationCondition(ptc, ob::PlannerTerminationCondition([stop, abandon] {
                                              return (stop && stop->load()) ||
                                                     (abandon && abandon->cancelled());
                                            }));
  const TreeResult tree = growTrees(threads, config_.range, start, goal, ptc);
  const double searched_s = ompl::time::seconds(ompl::time::now() - t0);
  PlanningResult r;
  r.solved = tree.solved;
  r.path = tree.path;
  r.tree_nodes = tree.tree_nodes;
  if (r.solved && config_.simplify) {
    const PathPolish::LegSearch legs = [&](size_t i, const HybridState& a, const HybridState& b,
                                           double limit_s, unsigned leg_seed) {
      return searchLeg(threads[i], a, b, limit_s, leg_seed, stop);
    };
    PathPolish polish(ctx_, config_, threads);
    r.fewer_found = polish.polish(r.path, start, goal, seed, {time_left, time_limit_s, searched_s},
                                  direct_search ? &legs : nullptr);
  }
  // The route each handoff of the path takes, as checked.
  for (size_t i = 1; i < r.path.size(); ++i)
    r.routes.push_back(r.path[i - 1].held == r.path[i].held
                           ? HandoffRoute{}
                           : threads[0].validator->route(r.path[i - 1].needle, r.path[i - 1].held,
                                                         r.path[i].held));
  // What every thread asked.
  for (size_t i = 0; i < threads.size(); ++i) {
    const SolveThread& t = threads[i];
    r.routes_planned += t.validator->routesPlanned() + (t.paired ? t.paired->routesPlanned() : 0);
    r.state_checks += t.counters.state_checks;
    r.motion_checks += t.counters.motion_checks;
    r.scene_queries += t.query.queries() - queries0[i];
    r.distance_queries += t.query.distanceQueries() - distance0[i];
  }
  r.time_s = ompl::time::seconds(ompl::time::now() - t0);
  return r;
}

}  // namespace nr
