#include "planning/regrasp_planner.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Time.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <thread>

#include "planning/hybrid_path_simplifier.h"
#include "planning/regrasp_checkers.h"

namespace nr {
namespace ob = ompl::base;
namespace og = ompl::geometric;

PlannerConfig PlannerConfig::paper() {
  PlannerConfig c;
  c.name = "paper";
  c.space.mu = 100;
  c.space.transfer_probability = 0.4;
  c.space.candidates_must_be_valid = false;
  c.range = 100;
  c.simplify = false;
  return c;
}

PlannerConfig PlannerConfig::defaults() {
  PlannerConfig c;
  c.name = "default";
  c.space.candidates_must_be_valid = true;
  c.space.route_only = true;
  c.space.bridge_probability = 0.5;
  c.simplify = true;
  c.plan_routes = true;
  c.route_after_motion_checks = 300;
  c.fewest_handoff_attempts = 1000;
  return c;
}

int PlanningResult::handoffs() const { return countHandoffs(path); }

RegraspPlanner::RegraspPlanner(const World& ctx, PlannerConfig config)
    : ctx_(ctx), config_(std::move(config)), primitives_(ctx, config_.resolution) {}

PlanningResult RegraspPlanner::solve(const HybridState& start, const HybridState& goal,
                                     double time_limit_s, unsigned seed,
                                     const std::atomic<bool>* stop) const {
  const int threads = std::max(1, config_.planner_threads);
  SceneQuery& own = ctx_.queries.local();  // this thread's, looked up once
  if (threads == 1) return search(own, start, goal, time_limit_s, seed, stop, nullptr);
  // The helper searches' queries belong to the planner and are kept for its next solve.
  while (static_cast<int>(helper_queries_.size()) < threads - 1)
    helper_queries_.push_back(std::make_unique<SceneQuery>(ctx_.scene));
  // Several searches with different seeds, each solving and polishing its own plan; the first
  // to have a finished plan ends the others (the polish is a good part of a solve: racing only
  // the trees would leave it on one core).
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<bool> found{false};
  std::vector<PlanningResult> results(static_cast<size_t>(threads));
  auto run = [&](int i) {
    // The first search uses the seed itself, as a single search would.
    const unsigned s = i == 0 ? seed : seed * 2654435761u + static_cast<unsigned>(i);
    SceneQuery& query = i == 0 ? own : *helper_queries_[static_cast<size_t>(i - 1)];
    results[static_cast<size_t>(i)] = search(query, start, goal, time_limit_s, s, stop, &found);
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(run, i);
  run(0);
  for (std::thread& t : pool) t.join();
  size_t winner = 0;
  for (size_t i = 0; i < results.size(); ++i)
    if (results[i].finished_first) winner = i;
  PlanningResult r = results[winner];
  // What all searches cost, and how long until the first had its plan.
  r.state_checks = r.motion_checks = r.scene_queries = r.distance_queries = 0;
  for (const PlanningResult& each : results) {
    r.state_checks += each.state_checks;
    r.motion_checks += each.motion_checks;
    r.scene_queries += each.scene_queries;
    r.distance_queries += each.distance_queries;
    r.routes_planned += each.routes_planned;
  }
  // Wall time of the whole solve: starting and joining the helpers counts.
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.searches = threads;
  return r;
}

PlanningResult RegraspPlanner::search(SceneQuery& query, const HybridState& start,
                                      const HybridState& goal, double time_limit_s, unsigned seed,
                                      const std::atomic<bool>* stop, std::atomic<bool>* found,
                                      bool leg) const {
  auto space = std::make_shared<HybridStateSpace>(ctx_, config_.space);
  space->setSeed(seed);
  space->setRoute(start.held, goal.held);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  CheckCounters counters;
  counters.abandon = found;
  // Every check of this search runs on its own query.
  auto checker = std::make_shared<RegraspStateValidityChecker>(si, primitives_, query, counters);
  auto validator = std::make_shared<RegraspMotionValidator>(si, primitives_, query, counters,
                                                            config_.plan_routes, seed,
                                                            config_.route_after_motion_checks);
  const ProblemEnds ends{{start, goal}};
  checker->setEnds(ends);
  validator->setEnds(ends);
  si->setStateValidityChecker(checker);
  si->setMotionValidator(validator);
  space->setHoldTest([checker](const Pose& p, const HeldBy& h) { return checker->isValid(p, h); });
  si->setup();

  ob::ScopedState<> s(space), g(space);
  HybridStateSpace::set(s.get(), start.needle, start.held);
  HybridStateSpace::set(g.get(), goal.needle, goal.held);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g, 1e-9);

  auto planner = std::make_shared<og::RRTConnect>(si);
  planner->setRange(config_.range);
  planner->setProblemDefinition(pdef);
  // Trees are small (tens to hundreds of nodes) and linear search is deterministic. This also
  // runs the planner's setup.
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();

  PlanningResult r;
  const long queries0 = query.queries(), distance0 = query.distanceQueries();
  const auto t0 = ompl::time::now();
  ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(time_limit_s);
  if (stop || found)
    ptc = ob::plannerOrTerminationCondition(ptc, ob::PlannerTerminationCondition([stop, found] {
                                              return (stop && stop->load()) ||
                                                     (found && found->load());
                                            }));
  const ob::PlannerStatus status = planner->solve(ptc);
  r.solved = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  // A search that another has beaten stops at its next check, in its tree or in its polish
  // (whose checks then fail and change nothing); its result is not kept.
  if (r.solved) {
    auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    for (const ob::State* st : path->getStates())
      r.path.push_back(HybridState{HybridStateSpace::pose(st), HybridStateSpace::heldBy(st)});
    if (config_.simplify) {
      // Simplifying shares the solve's time limit, and takes at most kSimplifyBudget of it: it
      // is a polish, not a second search.
      constexpr double kSimplifyBudget = 0.2;
      const double left = std::max(0.0, time_limit_s - ompl::time::seconds(ompl::time::now() - t0));
      const auto deadline = std::chrono::steady_clock::now() +
                            std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(std::min(left, kSimplifyBudget)));
      HybridPathSimplifier simplifier(ctx_, *checker, *validator, deadline, &counters);
      simplifier.reduceHandoffs(r.path);
      if (!leg && config_.fewest_handoff_attempts > 0 &&
          countHandoffs(r.path) > handoffCount(ctx_.grasps, start.held, goal.held)) {
        // Its own share of the limit: a search for a way the tree did not find.
        const double share =
            std::min(config_.fewest_handoff_share * time_limit_s,
                     std::max(0.0, time_limit_s - ompl::time::seconds(ompl::time::now() - t0)));
        const auto until = std::chrono::steady_clock::now() +
                           std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(share));
        HybridPathSimplifier direct(ctx_, *checker, *validator, until, &counters);
        // A leg the straight transfer cannot make is searched like a problem of its own, on
        // this thread's query, briefly: a pose whose leg is hard is one of many.
        constexpr double kLegLimit = 0.1;
        unsigned legs = 0;
        auto connect = [&](const HybridState& a, const HybridState& b,
                           std::vector<HybridState>* out) {
          const double left =
              std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count();
          if (left <= 0) return false;
          const PlanningResult way = search(query, a, b, std::min(left, kLegLimit),
                                            seed * 2654435761u + ++legs, stop, found, true);
          counters.state_checks += way.state_checks;
          counters.motion_checks += way.motion_checks;
          if (!way.solved || way.handoffs() != 0) return false;
          out->insert(out->end(), way.path.begin() + 1, way.path.end() - 1);
          return true;
        };
        std::mt19937 rng(seed * 2246822519u + 7);
        // Racing searches do not share the attempts: halved, each misses what one search finds
        // (measured: one more plan over N per 100 with two threads).
        r.fewer_found =
            direct.fewestHandoffs(r.path, rng, config_.fewest_handoff_attempts, connect);
      }
      simplifier.mergeTransfers(r.path);
    }
  }
  // The route each handoff of the path takes, as checked.
  for (size_t i = 1; i < r.path.size(); ++i)
    r.routes.push_back(
        r.path[i - 1].held == r.path[i].held
            ? HandoffRoute{}
            : validator->route(r.path[i - 1].needle, r.path[i - 1].held, r.path[i].held));
  r.routes_planned = validator->routesPlanned();
  if (found && r.solved && !leg) {
    bool none = false;
    r.finished_first = found->compare_exchange_strong(none, true);
  }
  r.time_s = ompl::time::seconds(ompl::time::now() - t0);
  ob::PlannerData data(si);
  planner->getPlannerData(data);
  r.tree_nodes = static_cast<int>(data.numVertices());
  r.state_checks = counters.state_checks;
  r.motion_checks = counters.motion_checks;
  r.scene_queries = query.queries() - queries0;
  r.distance_queries = query.distanceQueries() - distance0;
  return r;
}

}  // namespace nr
