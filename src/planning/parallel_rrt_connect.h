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
#include <exception>
#include <mutex>
#include <vector>

#include "planning/helper_threads.h"

namespace nr {

class ParallelRRTConnect : public ompl::base::Planner {
 public:
  // `threads`: one SpaceInformation per thread, the first the planner's own (solve() runs it on
  // the calling thread); all on one state space type (states move between them). Thread i > 0
  // runs on helper i - 1 of `helpers`, which outlive the planner.
  ParallelRRTConnect(std::vector<ompl::base::SpaceInformationPtr> threads, double range,
                     HelperThreads& helpers);
  ~ParallelRRTConnect() override;

  using ompl::base::Planner::solve;
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;
  // Waits for the helper threads' tree jobs; call it before giving the helpers other work.
  // solve() returns as soon as the trees are connected, leaving a helper to notice (its query
  // is cancelled by the done flag, below). Called by getPlannerData, clear and the destructor.
  void joinHelpers();
  // Set once the trees are connected (or the solve ends): the helper threads' checkers and
  // queries watch it, so that they answer at once, a check under way within one query.
  void setDoneFlag(std::atomic<bool>* flag) { on_solved_ = flag; }
  // The last solve's extensions by thread: [0] of the start's tree, [1] of the goal's (each
  // thread counts its own; read once the helpers are joined).
  const std::vector<std::array<long, 2>>& extensions() const { return extensions_; }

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
  void freeMotions();

  std::vector<ompl::base::SpaceInformationPtr> threads_;
  double range_;
  Tree start_, goal_;
  std::mutex solution_mutex_;
  std::atomic<bool> solved_{false};
  std::atomic<bool> finished_{false};  // the first thread has stopped
  std::atomic<bool>* on_solved_ = nullptr;
  std::vector<std::array<long, 2>> extensions_;
  std::vector<Motion*> path_;                      // start to goal, once solved
  const ompl::base::State* start_root_ = nullptr;  // the first start and the goal, in the trees
  const ompl::base::State* goal_root_ = nullptr;
  HelperThreads& helpers_;
  bool helpers_running_ = false;
  std::exception_ptr helper_error_;  // what a helper threw, rethrown by solve()
};

}  // namespace nr
