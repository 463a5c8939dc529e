// Owns the judgement of a simulated run against its plan and goal: the needle never dropped
// (within 1 mm and 2 deg of its planned pose throughout), no contact but the jaws of an arm that
// holds, grasps or releases the needle with the needle, a weld on at every instant, no servo
// saturated, every grasp taken, and the final needle-in-gripper transform equal to the goal grasp
// within 0.5 mm and 1 deg. Every failed check is one sentence.
#pragma once

#include <string>
#include <vector>

#include "grasps/handoff_rules.h"
#include "simulation/executor.h"

namespace nr {

struct VerifyTolerances {
  double needle_m = 0.001, needle_deg = 2.0;
  double final_m = 0.0005, final_deg = 1.0;
};

struct Verdict {
  bool verified = false;
  bool needle_dropped = false;
  double max_tracking_error_mm = 0, max_needle_error_mm = 0, max_needle_error_deg = 0;
  double final_grasp_error_mm = 0, final_grasp_error_deg = 0;
  int unexpected_contacts = 0;
  double sim_time_s = 0;
  std::vector<std::string> failures;
};

Verdict verify(const ExecutionTrace& trace, const HeldBy& goal, const GraspSet& grasps,
               const VerifyTolerances& tol = {});

}  // namespace nr
