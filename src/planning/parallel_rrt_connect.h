// Owns RRT-Connect with several threads growing the same two trees: each thread draws its own
// samples (its own seed; the second first aims at the other end, once), extends one tree (even
// threads the start's, odd ones the goal's; one thread alternates, as RRT-Connect does) and
// connects the other to what it added, as RRT-Connect does, through its own
// SpaceInformation (its own space, interpolation and checkers on its own scene query), so that
// every thread's checks are new work for one search. The first thread to connect the trees
// ends the solve. Racing whole searches instead leaves the work of problems that are hard for
// every seed on one core; sharing the trees halves it.
//
// With one thread this is RRT-Connect; it is not bit-identical to OMPL's, whose solve is used
// when one thread runs (deterministic given the seed). With more, which thread adds which node
// first depends on timing: the plan is valid, not reproducible.
#pragma once

#include <ompl/base/Planner.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>

#include <array>
#include <atomic>
#include <functional>
#include <mutex>
#include <vector>

#include "core/worker_pool.h"

namespace nr {

class ParallelRRTConnect : public ompl::base::Planner {
 public:
  // `threads`: one SpaceInformation per thread, the first the planner's own (solve() runs it on
  // the calling thread); all on one state space type (states move between them). Thread i > 0
  // runs on worker i - 1 of `pool`, which outlives the planner.
  ParallelRRTConnect(std::vector<ompl::base::SpaceInformationPtr> threads, double range,
                     WorkerPool& pool);
  ~ParallelRRTConnect() override;

  using ompl::base::Planner::solve;
  // Returns once every thread has stopped: the first to connect the trees calls `onDone` (so
  // that the others' checks under way end within a query), as does the first thread when it
  // stops for its own reasons (the termination condition, which only it asks).
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;
  void setOnDone(std::function<void()> on_done) { on_done_ = std::move(on_done); }
  // OMPL progress properties (Planner::getPlannerProgressProperties), one pair per thread:
  // "thread I start tree extensions INTEGER" and "... goal tree ...", the last solve's.

 private:
  struct Motion {
    ompl::base::State* state = nullptr;
    Motion* parent = nullptr;
    const ompl::base::State* root = nullptr;
  };
  // One tree and the lock its threads take to search it or add to it (a scan of tens to hundreds
  // of nodes, short against the motion check between).
  struct Tree {
    ompl::NearestNeighborsLinear<Motion*> nodes;
    mutable std::mutex mutex;
  };
  enum class Grow { kTrapped, kAdvanced, kReached };
  // Extends `tree` from its node nearest `target` by at most the range; on success `*added` is
  // the new node. `from_start`: the tree is rooted at the start (motions are checked from the
  // tree outward, as RRT-Connect does).
  Grow grow(const ompl::base::SpaceInformation& si, Tree& tree, bool from_start,
            const ompl::base::State* target, ompl::base::State* scratch, Motion** added) const;
  void run(size_t thread, const ompl::base::PlannerTerminationCondition& ptc);
  // Joins the trees where thread's `added` (in the tree it extended) and `last` (the same state
  // in the other) meet, unless another thread did first; tells on_done_.
  bool connect(bool from_start, Motion* added, Motion* last);
  void addRoots();
  void freeMotions();

  std::vector<ompl::base::SpaceInformationPtr> threads_;
  double range_;
  Tree start_, goal_;
  std::mutex solution_mutex_;
  std::atomic<bool> solved_{false};
  std::atomic<bool> finished_{false};  // the first thread has stopped, or one threw
  std::function<void()> on_done_;
  std::vector<std::array<long, 2>> extensions_;
  std::vector<Motion*> path_;                      // start to goal, once solved
  const ompl::base::State* start_root_ = nullptr;  // the first start and the goal, in the trees
  const ompl::base::State* goal_root_ = nullptr;
  WorkerPool& pool_;
};

}  // namespace nr
