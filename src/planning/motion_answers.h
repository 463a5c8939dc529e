// Owns what one solve's motion checks found, kept because RRT-Connect and the polish ask some
// motions again, and shared by all threads of the solve so that the route one thread planned for
// a handoff is the route the plan takes, whichever thread asks for it. A motion's key is its two
// ends in canonical order, so that a -> b and b -> a are one motion.
#pragma once

#include <array>

#include "grasps/handoff_rules.h"
#include "kinematics/se3.h"
#include "motion/motion_primitives.h"
#include "planning/shared_answers.h"

namespace nr {

// What a motion check found.
struct MotionAnswer {
  bool ok = false;
  HandoffRoute route;
  bool unrouted = false;  // failed in a free path that routing could still try
};

// A valid answer is kept over a later invalid one (an invalid one is replaced): two threads may
// check one motion at once, one of them routing it and one not yet.
struct InvalidAnswerReplaced {
  bool operator()(const MotionAnswer& kept, const MotionAnswer&) const { return !kept.ok; }
};

using MotionKey = std::array<double, 16>;
using MotionAnswers = SharedAnswers<MotionKey, MotionAnswer, InvalidAnswerReplaced>;

// The key of the motion between (a, ha) and (b, hb): both ends' poses (position, wxyz) and
// holders, the lexicographically smaller transfer end (or the lower-numbered handoff arm) first.
MotionKey motionKey(const Pose& a, const HeldBy& ha, const Pose& b, const HeldBy& hb);

}  // namespace nr
