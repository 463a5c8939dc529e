// Owns the plan as plain data, as plan.json holds it: the hybrid waypoints and the motions
// between them, each with a dense, time-stamped trajectory of both arms.
#pragma once

#include <string>
#include <vector>

#include "grasps/handoff_rules.h"
#include "kinematics/psm_kinematics.h"
#include "kinematics/se3.h"

namespace nr {

struct TrajectorySample {
  double t = 0;  // seconds from the start of the plan
  Joints q[2] = {PsmKinematics::home(), PsmKinematics::home()};
  double jaw[2] = {0, 0};
  int grasp[2] = {-1, -1};  // -1: that arm does not hold the needle
  // That arm is grasping or releasing (final approach, closing, opening, retreat): its jaws
  // may touch the needle.
  bool at_needle[2] = {false, false};
};

struct Motion {
  enum class Type { kTransfer, kHandoff };
  Type type = Type::kTransfer;
  int from = 0, to = 1;    // waypoint indices
  HeldBy held;             // transfer: the holder
  HeldBy giver, receiver;  // handoff
  std::vector<TrajectorySample> trajectory;
};

struct PlanWaypoint {
  HeldBy held;
  Pose needle = Pose::Identity();
};

struct Plan {
  std::string scene;
  bool solved = false;
  double planning_time_s = 0;
  int tree_nodes = 0;
  int handoffs = 0;
  std::vector<PlanWaypoint> waypoints;
  std::vector<Motion> motions;
};

}  // namespace nr
