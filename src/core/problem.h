// Owns a regrasp problem as plain data: the start and goal states as a problem file gives them
// (a needle pose or the holder's joints), the scene, the time limit and the seed.
#pragma once

#include <optional>
#include <string>

#include "kinematics/needle_drive.h"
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

// A goal given as a stitch: where the needle must enter and leave the tissue; the arm and grasp
// are chosen (docs/INTERFACES.md, "Stitches") unless the problem fixes them.
struct StitchGoal {
  StitchSpec spec;
  int arm = 0;     // 0: either
  int grasp = -1;  // -1: any
};

struct Problem {
  std::string file;       // where it was read from ("" when made in memory)
  std::string scene;      // resolved path
  StateSpec start, goal;  // goal: unused when `stitch` is given
  std::optional<StitchGoal> stitch;
  double time_limit_s = 60;
  unsigned seed = 1;
};

}  // namespace nr
