// Owns a problem as plain data: the start as a problem file gives it (a needle pose or the
// holder's joints), the goal as its task reads it (tasks/: a state to regrasp into, a stitch, a
// running suture's throws, ...), the scene, the time limit and the seed. Core knows a goal only
// by the name of the task it belongs to: a new task adds its goal without changing this file.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "kinematics/psm_kinematics.h"
#include "kinematics/se3.h"

namespace nr {

// A planning time limit is a number of seconds in (0, kMaxTimeLimitS]: a day, far past any solve,
// and small enough that no deadline computed from it overflows. NaN and infinities are not.
inline constexpr double kMaxTimeLimitS = 86400;
inline bool validTimeLimit(double seconds) { return seconds > 0 && seconds <= kMaxTimeLimitS; }
inline constexpr const char* kTimeLimitRule = "must be a number of seconds in (0, 86400]";

struct StateSpec {
  int arm = 1;
  int grasp = 0;
  std::optional<PoseData> needle;  // exactly one of needle / joints
  std::optional<Joints> joints;
};

// A problem's goal: plain data that its task defines, reads and checks.
class TaskGoal {
 public:
  virtual ~TaskGoal() = default;
  // The name of the task it belongs to ("regrasp", "stitch", "suture").
  virtual const char* task() const = 0;
  // Whether a run of it has the suture thread unless told otherwise: a needle through tissue
  // (stitch and suture) does.
  virtual bool threadedByDefault() const { return false; }
};

struct Problem {
  std::string file;   // where it was read from ("" when made in memory)
  std::string scene;  // resolved path
  StateSpec start;
  std::shared_ptr<const TaskGoal> goal;
  double time_limit_s = 60;
  unsigned seed = 1;
  // The goal as its task's type; std::logic_error when it is another task's.
  template <class Goal>
  const Goal& goalAs() const {
    const Goal* g = dynamic_cast<const Goal*>(goal.get());
    if (!g)
      throw std::logic_error("the problem's goal is not a " + std::string(Goal::kTask) + " goal");
    return *g;
  }
};

}  // namespace nr
