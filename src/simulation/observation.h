// Owns what a look at a holder's grasp gives the closed loop: who was looked at and when,
// whether the grasp was seen, and if it was, the grasp estimated (the needle in the holder's
// tool tip). Plain data, without MuJoCo: the loop that reads it never sees the simulation.
#pragma once

#include "kinematics/se3.h"

namespace nr {

struct Observation {
  int arm = 0;    // the holder looked at (1 or 2)
  double t = 0;   // run time of the look (s)
  bool seen = true;
  Pose grasp = Pose::Identity();  // the needle in the tool tip, as estimated (when seen)
};

}  // namespace nr
