// Owns the threads of a solve as the search sees them: for each, its scene query and its
// CancelToken (the query watches the token, bound once), its own hybrid space (interpolation and
// samplers seeded for it) and SpaceInformation, its checkers and counters. A planner keeps its
// set from one solve to the next (building one, an OMPL space's setup most of it, takes about
// 0.12 ms a thread) and prepares it for each. With two or more threads, the first also has a
// second motion validator that checks long transfers in halves with the second thread, for the
// polish's merge, when the others are idle. A leg of the direct search is a set of one thread
// on the query and token of the thread that searches it.
#pragma once

#include <memory>
#include <vector>

#include "core/cancel_token.h"
#include "core/worker_pool.h"
#include "planning/planner_config.h"
#include "planning/regrasp_checkers.h"

namespace nr {

struct SolveThread {
  SolveThread(const World& world, const PlannerConfig& config, const MotionPrimitives& mp,
              SceneQuery& query, CancelToken& cancel,
              const TransferChecker::Partner* partner = nullptr);
  SceneQuery& query;
  CancelToken& cancel;
  CheckCounters counters;
  std::shared_ptr<HybridStateSpace> space;
  ompl::base::SpaceInformationPtr si;
  std::shared_ptr<RegraspStateValidityChecker> checker;
  std::shared_ptr<RegraspMotionValidator> validator;
  // The merge's validator (the first of two or more threads): long transfers in halves.
  std::shared_ptr<RegraspMotionValidator> paired;
};

class SolveThreads {
 public:
  // `count` threads, each with a scene query and a token of its own; thread i > 0 runs on
  // worker i - 1 of `pool` (which must have count - 1 workers when count > 1).
  SolveThreads(const World& world, const PlannerConfig& config, const MotionPrimitives& mp,
               int count, WorkerPool* pool);
  // One thread on the query and token of `on`.
  SolveThreads(const World& world, const PlannerConfig& config, const MotionPrimitives& mp,
               SolveThread& on);

  // Ready for a solve from `start` to `goal`: each thread's seed (the first the solve's own),
  // the route, fresh hold and motion answers shared by all, counts at zero, tokens re-armed.
  void prepare(const HybridState& start, const HybridState& goal, unsigned seed,
               const std::optional<NeedleTether>& tether);
  size_t size() const { return threads_.size(); }
  SolveThread& operator[](size_t i) { return *threads_[i]; }
  const SolveThread& operator[](size_t i) const { return *threads_[i]; }
  WorkerPool* pool() const { return pool_; }
  // Every thread's work is moot: their checks answer at once.
  void cancelAll() {
    for (auto& t : threads_) t->cancel.cancel();
  }
  void resetAll() {
    for (auto& t : threads_) t->cancel.reset();
  }

 private:
  std::vector<std::unique_ptr<SceneQuery>> queries_;
  std::vector<std::unique_ptr<CancelToken>> tokens_;
  std::unique_ptr<TransferChecker::Partner> partner_;
  std::vector<std::unique_ptr<SolveThread>> threads_;
  WorkerPool* pool_ = nullptr;
};

}  // namespace nr
