// Owns a regrasp's goal as a problem gives it: the state the needle must end in (a needle pose or
// the holder's joints, with the holder's arm and grasp), and how the problem file reads and writes
// it (the goal no key marks: {"arm", "grasp", "needle" | "joints"}).
#pragma once

#include "core/problem.h"
#include "io/goal_codec.h"

namespace nr {

struct RegraspGoal : TaskGoal {
  static constexpr const char* kTask = "regrasp";
  RegraspGoal() = default;
  explicit RegraspGoal(StateSpec s) : state(std::move(s)) {}
  StateSpec state;
  const char* task() const override { return kTask; }
};

GoalCodec regraspGoalCodec();

// A problem's regrasp goal state (std::logic_error when its goal is another task's).
inline const StateSpec& regraspGoalOf(const Problem& p) { return p.goalAs<RegraspGoal>().state; }

}  // namespace nr
