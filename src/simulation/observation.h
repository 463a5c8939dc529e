// Owns what a look at a holder's grasp gives the closed loop: who was looked at and when,
// whether the grasp was seen, and if it was, the grasp estimated (the needle in the holder's
// tool tip). Plain data, without MuJoCo: the loop that reads it never sees the simulation. And
// what an observer can say before it looks: how much of a held needle it would see where.
#pragma once

#include "core/plan.h"
#include "kinematics/se3.h"

namespace nr {

struct Observation {
  int arm = 0;   // the holder looked at (1 or 2)
  double t = 0;  // run time of the look (s)
  bool seen = true;
  Pose grasp = Pose::Identity();  // the needle in the tool tip, as estimated (when seen)
  // The observer's own standard deviations of the estimate: along the wire (m) and about it
  // (rad). What the loop weighs looks by; zero: exact.
  double slide_sigma_m = 0, roll_sigma_rad = 0;
};

// How much of a needle an observer expects to see, from what the loop knows: the arms' joints
// and the grasp it believes. The loop asks it where to move a holder whose grasp was not seen.
class ViewPredictor {
 public:
  virtual ~ViewPredictor() = default;
  // The least, over the observer's views, of the share of the needle in the picture and not
  // hidden by an instrument (0 to 1), held by `arm` with `grasp` (the needle in its tool tip).
  virtual double visibleFraction(const ArmsState& arms, int arm, const Pose& grasp) = 0;
};

}  // namespace nr
