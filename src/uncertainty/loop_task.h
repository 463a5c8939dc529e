// Owns what the closed loop asks of the task it runs (tasks/*/): whether a believed holder can be
// used as it is by what the task does next, and the rest of the run from a believed state. The
// loop observes, keeps the belief and decides when to replan (uncertainty/belief_loop.h); the
// task says what its rest is. Outcomes are named, as OMPL names a planner's.
#pragma once

#include <atomic>
#include <string>

#include "planning/regrasp_planner.h"

namespace nr {

// Where the run is when the loop decides: the plan in force and the motion of the instant (the
// one that just ended, or in which a closure happened; at the start, its first).
struct LoopPoint {
  const Plan* plan = nullptr;
  const Motion* motion = nullptr;
  bool start = false;
};

enum class RestStatus {
  kMade,         // a rest was appended
  kNotPossible,  // the task has none to offer here (nothing was tried)
  kFailed,       // one was tried and none could be made (`why`)
};

struct RestResult {
  RestStatus status = RestStatus::kNotPossible;
  int solves = 0;   // regrasp planner solves it ran
  std::string why;  // kFailed: why, in words
};

// What a rest is made with: the decision's world (its grasps hold the belief) and a planner on
// it, the believed state, and whether to keep the believed grasp to the end of what the task
// does next (its goal reached with it, its drive made for it) or to go by the task's own holders.
struct RestRequest {
  const World& world;
  RegraspPlanner& planner;
  HybridState from;
  LoopPoint point;
  bool keep = false;
  double time_limit_s = 60;  // each regrasp's
  unsigned seed = 1;         // the first regrasp's
  const std::atomic<bool>* stop = nullptr;
};

class LoopTask {
 public:
  virtual ~LoopTask() = default;
  // Whether the believed holder state `b` (holding alone, its grasp one of the world's) can be
  // used as it is by what comes next at `p`: a regrasp's goal within the final tolerance, a
  // feasible drive, a feasible pull.
  virtual bool accepts(const World& world, const HybridState& b, const LoopPoint& p) const = 0;
  // Appends to `rest` (which ends at `q.from`: empty, or a retreat) the rest of the run from there.
  virtual RestResult rest(const RestRequest& q, Plan& rest) const = 0;
};

// A regrasp from `from` to `to` planned on the request's world and appended: kFailed, saying
// why, when an end is not a state the planner can stand on or no path is found in time.
RestResult appendRegraspLeg(const RestRequest& q, const HybridState& from, const HybridState& to,
                            Plan& rest);

}  // namespace nr
