// Owns a regrasp problem as plain data: the start and goal states as a problem file gives them
// (a needle pose or the holder's joints), the scene, the time limit and the seed.
#pragma once

#include <optional>
#include <string>

#include "kinematics/psm_kinematics.h"
#include "kinematics/se3.h"

namespace nr {

struct StateSpec {
  int arm = 1;
  int grasp = 0;
  std::optional<PoseData> needle;  // exactly one of needle / joints
  std::optional<Joints> joints;
};

struct Problem {
  std::string file;   // where it was read from ("" when made in memory)
  std::string scene;  // resolved path
  StateSpec start, goal;
  double time_limit_s = 60;
  unsigned seed = 1;
};

}  // namespace nr
