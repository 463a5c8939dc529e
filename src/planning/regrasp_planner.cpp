#include "planning/regrasp_planner.h"

#include <ompl/base/Planner.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Time.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <optional>
#include <random>

#include "planning/hybrid_path_simplifier.h"
#include "planning/parallel_rrt_connect.h"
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
  // A problem whose shortest route cannot be driven needs a holder off it: at 0.05 its tree
  // waited for one (1 handoff's three such problems of the benchmark, 24 seeds each: mean
  // 297 ms at 0.05, 127 ms at 0.2); the others do not notice.
  c.space.off_route_probability = 0.2;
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
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = std::max(1, config_.planner_threads);
  std::vector<SceneQuery*> queries{&ctx_.queries.local()};  // this thread's, looked up once
  // The helper threads' queries belong to the planner and are kept for its next solve.
  while (static_cast<int>(helper_queries_.size()) < threads - 1)
    helper_queries_.push_back(std::make_unique<SceneQuery>(ctx_.scene));
  if (threads > 1 && (!helpers_ || helpers_->size() < threads - 1))
    helpers_ = std::make_unique<HelperThreads>(threads - 1);
  for (int i = 0; i + 1 < threads; ++i) {
    queries.push_back(helper_queries_[static_cast<size_t>(i)].get());
    // Between solves the helpers sleep; woken now, they wait for the trees spinning while this
    // thread builds the searches (waking a sleeping thread costs tens of microseconds).
    helpers_->wake(i);
  }
  PlanningResult r = search(queries, start, goal, time_limit_s, seed, stop);
  // Wall time of the whole solve: building the searches' spaces and the helpers counts.
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.searches = threads;
  return r;
}

namespace {

std::chrono::steady_clock::time_point deadlineIn(double seconds) {
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
             std::chrono::duration<double>(seconds));
}

}  // namespace

// One thread's view of a search: its space (interpolation, sampler seed), and its checkers
// asking its own scene query.
struct RegraspPlanner::SearchThread {
  SceneQuery* query = nullptr;
  std::shared_ptr<HybridStateSpace> space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<RegraspStateValidityChecker> checker;
  std::shared_ptr<RegraspMotionValidator> validator;
  std::unique_ptr<CheckCounters> counters = std::make_unique<CheckCounters>();
};

RegraspPlanner::~RegraspPlanner() = default;

RegraspPlanner::SearchThread RegraspPlanner::makeThread(SceneQuery& query) const {
  SearchThread t;
  t.query = &query;
  t.space = std::make_shared<HybridStateSpace>(ctx_, config_.space);
  t.si = std::make_shared<ob::SpaceInformation>(t.space);
  t.checker = std::make_shared<RegraspStateValidityChecker>(t.si, primitives_, query, *t.counters);
  // Its route seed and answers are each solve's (RegraspMotionValidator::startSolve).
  t.validator = std::make_shared<RegraspMotionValidator>(t.si, primitives_, query, *t.counters,
                                                         config_.plan_routes, 1,
                                                         config_.route_after_motion_checks);
  t.si->setStateValidityChecker(t.checker);
  t.si->setMotionValidator(t.validator);
  auto checker = t.checker;
  const CheckCounters* counters = t.counters.get();
  t.space->setHoldTest([checker, counters](const Pose& p, const HeldBy& h) -> std::optional<bool> {
    const bool ok = checker->isValid(p, h);
    // A helper's answers after the trees are connected are not checks; the threads share
    // what they remember.
    if (!ok && counters->abandoned()) return std::nullopt;
    return ok;
  });
  t.si->setup();
  return t;
}

PlanningResult RegraspPlanner::search(const std::vector<SceneQuery*>& queries,
                                      const HybridState& start, const HybridState& goal,
                                      double time_limit_s, unsigned seed,
                                      const std::atomic<bool>* stop, bool leg,
                                      const std::atomic<bool>* abandon) const {
  const auto t0 = ompl::time::now();
  // What is left of the time limit.
  const auto time_left = [&] {
    return std::max(0.0, time_limit_s - ompl::time::seconds(ompl::time::now() - t0));
  };
  const ProblemEnds ends{{start, goal}};
  // Set once the trees are connected: the helpers' checks then answer at once.
  std::atomic<bool> trees_done{false};
  // A search keeps its threads' spaces, checkers and validators for the planner's next one
  // (building them, an OMPL space's setup most of it, took 0.12 ms a thread: 3% of an ordinary
  // one-handoff solve on one thread, 9% on two); a leg of the direct search, which runs beside
  // it, has its own.
  std::vector<SearchThread> leg_threads;
  std::vector<SearchThread>& threads = leg ? leg_threads : kept_threads_;
  threads.resize(queries.size());
  // A helper's query answers at once while its search is abandoned (CheckCounters::cancels), so
  // that waiting for a helper costs a query, not a motion check. The first thread's is too, but
  // only while what it checks is not the plan yet (the trees a helper grows with it, its try at
  // a direct way): never while it checks the plan. The queries outlive the solve: their flags
  // end with it.
  struct Uncancel {
    std::vector<SearchThread>& threads;
    ~Uncancel() {
      for (SearchThread& t : threads) t.counters->abandonWith(nullptr);
    }
  } uncancel{threads};
  // One set of motion answers for all threads, and one seed for the routes they plan: a
  // handoff's route is the same whichever thread checks it first.
  const auto answers = std::make_shared<MotionAnswers>();
  for (size_t i = 0; i < threads.size(); ++i) {
    SearchThread& t = threads[i];
    if (t.query != queries[i]) t = makeThread(*queries[i]);
    // The first thread uses the seed itself, as a single search does.
    const unsigned s = i == 0 ? seed : seed * 2654435761u + static_cast<unsigned>(i);
    t.space->setSeed(s);
    if (i == 0) {
      t.space->setRoute(start.held, goal.held);
      t.space->forgetHoldAnswers();
    } else {
      t.space->setRoute(*threads[0].space);
      t.space->shareHoldAnswers(*threads[0].space);
    }
    t.counters->reset();
    // The first thread's checks are not cut short here (it polishes the plan; a leg's ends must
    // check): `abandon` ends its search between iterations. (A leg runs on the query of the
    // thread that searches it, cancelled with the direct search: then its answer is dropped.)
    t.counters->cancels = i == 0 ? nullptr : queries[i];
    t.counters->abandonWith(i == 0 ? nullptr : &trees_done);
    t.validator->startSolve(seed, answers);
    t.checker->setEnds(ends);
    t.validator->setEnds(ends);
  }
  // The polish is the first thread's (the helpers test candidates for it).
  const auto& si = threads[0].si;
  const auto& checker = threads[0].checker;
  const auto& validator = threads[0].validator;
  CheckCounters& counters = *threads[0].counters;

  ob::ScopedState<> s(si), g(si);
  HybridStateSpace::set(s.get(), start.needle, start.held);
  HybridStateSpace::set(g.get(), goal.needle, goal.held);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g, 1e-9);

  ob::PlannerPtr planner;
  ParallelRRTConnect* parallel = nullptr;
  if (threads.size() == 1) {
    auto rrt = std::make_shared<og::RRTConnect>(si);
    rrt->setRange(config_.range);
    rrt->setProblemDefinition(pdef);
    // Trees are small (tens to hundreds of nodes) and linear search is deterministic. This also
    // runs the planner's setup.
    rrt->setNearestNeighbors<ompl::NearestNeighborsLinear>();
    planner = rrt;
  } else {
    std::vector<ob::SpaceInformationPtr> sis;
    for (const SearchThread& t : threads) sis.push_back(t.si);
    auto p = std::make_shared<ParallelRRTConnect>(sis, config_.range, *helpers_);
    p->setDoneFlag(&trees_done);
    p->setProblemDefinition(pdef);
    // While the trees grow, what the first thread checks is not the plan yet: once a helper
    // has connected them, its check under way ends within a query (else it runs to its end, a
    // motion check of up to half a millisecond, in the half of the solves a helper ends).
    threads[0].counters->cancels = queries[0];
    threads[0].counters->abandonWith(&trees_done);
    p->setup();
    parallel = p.get();
    planner = p;
  }

  PlanningResult r;
  std::vector<long> queries0, distance0;
  for (const SceneQuery* q : queries) {
    queries0.push_back(q->queries());
    distance0.push_back(q->distanceQueries());
  }
  ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(time_left());
  if (stop || abandon)
    ptc = ob::plannerOrTerminationCondition(ptc, ob::PlannerTerminationCondition([stop, abandon] {
                                              return (stop && stop->load()) ||
                                                     (abandon && abandon->load());
                                            }));
  const ob::PlannerStatus status = planner->solve(ptc);
  // From here on the first thread checks the plan: never cut short.
  threads[0].counters->abandonWith(nullptr);
  threads[0].counters->cancels = nullptr;
  const double searched_s = ompl::time::seconds(ompl::time::now() - t0);
  r.solved = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  if (r.solved) {
    auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    for (const ob::State* st : path->getStates())
      r.path.push_back(HybridState{HybridStateSpace::pose(st), HybridStateSpace::heldBy(st)});
    if (config_.simplify) {
      // The polish shares the solve's time limit, and takes at most its own budget of it.
      const auto deadline = deadlineIn(std::min(time_left(), config_.polish_budget_s));
      HybridPathSimplifier simplifier(ctx_, *checker, *validator, deadline, &counters);
      // The helpers test candidates of the polish too, each on its own checkers.
      std::vector<std::unique_ptr<HybridPathSimplifier>> helper_simplifiers;
      std::vector<SharedFirstOf::Thread> polishers{{&simplifier, &counters}};
      if (parallel) {
        parallel->joinHelpers();  // they are done with the trees
        for (size_t i = 1; i < threads.size(); ++i) {
          SearchThread& t = threads[i];
          helper_simplifiers.push_back(std::make_unique<HybridPathSimplifier>(
              ctx_, *t.checker, *t.validator, deadline, t.counters.get()));
          polishers.push_back({helper_simplifiers.back().get(), t.counters.get()});
        }
      }
      const SharedFirstOf shared_first_of(helpers_.get(), polishers);
      if (parallel)
        simplifier.setFirstOf([&shared_first_of](size_t n, const HybridPathSimplifier::Test& test) {
          return shared_first_of(n, test);
        });
      simplifier.reduceHandoffs(r.path);
      // What is left of the polish's budget, for the merge: the direct search's time is its own.
      const double polish_left_s =
          std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
      if (!leg && config_.fewest_handoff_attempts > 0 &&
          countHandoffs(r.path) > handoffCount(ctx_.grasps, start.held, goal.held)) {
        // Its own share of the limit, and in proportion to what the search took (with a floor,
        // for searches of a millisecond): a search for a way the tree did not find.
        const double share =
            std::min({config_.fewest_handoff_share * time_limit_s,
                      std::max(config_.fewest_handoff_floor_s,
                               config_.fewest_handoff_search_multiple * searched_s),
                      time_left()});
        const auto until = deadlineIn(share);
        // Every thread tries poses, each on its own checkers (the answers are common); the
        // first to find a way ends the others.
        std::atomic<bool> fewer_done{false};
        // The threads share one sequence of poses and one budget: together they try what one
        // thread would (one thread alone, exactly that), sooner.
        DirectPoses poses(std::mt19937(seed * 2246822519u + 7), config_.fewest_handoff_attempts);
        std::vector<std::vector<HybridState>> ways(threads.size(), r.path);
        std::vector<char> replaced(threads.size(), 0);
        auto fewest = [&](size_t i) {
          SearchThread& t = threads[i];
          // The first thread's try is not the plan either until it wins: cut short like the
          // helpers' once another thread has found a way.
          if (i == 0 && threads.size() > 1) t.counters->cancels = queries[0];
          t.counters->abandonWith(&fewer_done);
          HybridPathSimplifier direct(ctx_, *t.checker, *t.validator, until, t.counters.get());
          // A leg the straight transfer cannot make is searched like a problem of its own, on
          // this thread's query, briefly: a pose whose leg is hard is one of many.
          unsigned legs = 0;
          auto connect = [&](const HybridState& a, const HybridState& b,
                             std::vector<HybridState>* out) {
            const double left =
                std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count();
            if (left <= 0) return false;
            const PlanningResult way = search(
                {queries[i]}, a, b, std::min(left, config_.leg_limit_s),
                (seed + static_cast<unsigned>(i)) * 2654435761u + ++legs, stop, true, &fewer_done);
            t.counters->state_checks += way.state_checks;
            t.counters->motion_checks += way.motion_checks;
            if (!way.solved || way.handoffs() != 0) return false;
            out->insert(out->end(), way.path.begin() + 1, way.path.end() - 1);
            return true;
          };
          if (direct.fewestHandoffs(ways[i], poses, connect)) {
            bool none = false;
            replaced[i] = fewer_done.compare_exchange_strong(none, true);
          }
          t.counters->abandonWith(i == 0 ? nullptr : &trees_done);
          if (i == 0) t.counters->cancels = nullptr;
        };
        // What a thread throws ends the others, and is thrown here once all are joined.
        std::exception_ptr error;
        std::mutex error_mutex;
        auto guarded = [&](size_t i) {
          try {
            fewest(i);
          } catch (...) {
            std::lock_guard<std::mutex> lock(error_mutex);
            if (!error) error = std::current_exception();
            fewer_done = true;
          }
        };
        for (size_t i = 1; i < threads.size(); ++i)
          helpers_->start(static_cast<int>(i) - 1, [&guarded, i] { guarded(i); });
        guarded(0);
        for (size_t i = 1; i < threads.size(); ++i) helpers_->wait(static_cast<int>(i) - 1);
        if (error) std::rethrow_exception(error);
        for (size_t i = 0; i < threads.size(); ++i)
          if (replaced[i]) {
            r.path = ways[i];
            r.fewer_found = true;
          }
      }
      // The helpers are idle by now, and a merge is a few long transfer checks, often one: with
      // helpers, each long transfer is checked on two threads at once (its halves).
      const RegraspMotionValidator::Halves halves{helpers_.get(), 0,
                                                  parallel ? queries[1] : nullptr};
      struct Whole {  // the kept validator forgets this frame's halves however the merge ends
        RegraspMotionValidator& v;
        ~Whole() { v.setHalves(nullptr); }
      } whole{*validator};
      if (parallel) validator->setHalves(&halves);
      // The merge has what reduceHandoffs left of the polish's budget, within the time limit.
      // (Counted from the polish's start, the direct search's time, itself budgeted, was taken
      // from the merge's: on a machine ten times slower than ours the merge was cut short.)
      const auto merge_deadline = deadlineIn(std::min(time_left(), std::max(0.0, polish_left_s)));
      HybridPathSimplifier merger(ctx_, *checker, *validator, merge_deadline, &counters);
      merger.mergeTransfers(r.path);
    }
  }
  // The route each handoff of the path takes, as checked.
  for (size_t i = 1; i < r.path.size(); ++i)
    r.routes.push_back(
        r.path[i - 1].held == r.path[i].held
            ? HandoffRoute{}
            : validator->route(r.path[i - 1].needle, r.path[i - 1].held, r.path[i].held));
  // A solve ends with its threads (when the trees did not connect, the helpers are joined here).
  if (parallel) parallel->joinHelpers();
  for (const SearchThread& t : threads) r.routes_planned += t.validator->routesPlanned();
  r.time_s = ompl::time::seconds(ompl::time::now() - t0);
  ob::PlannerData data(si);
  planner->getPlannerData(data);
  r.tree_nodes = static_cast<int>(data.numVertices());
  // What every thread asked.
  for (size_t i = 0; i < threads.size(); ++i) {
    r.state_checks += threads[i].counters->state_checks;
    r.motion_checks += threads[i].counters->motion_checks;
    r.scene_queries += queries[i]->queries() - queries0[i];
    r.distance_queries += queries[i]->distanceQueries() - distance0[i];
  }
  return r;
}

}  // namespace nr
