// Owns the regrasp task: the paper's problem, a goal holder and needle pose to pass the needle
// into. Its run plans with the HySS planner from the start to the goal and appends nothing; its
// plan may not go into the tissue; it reports no section of its own. Under a grasp-error model
// its goal is judged along the wire, with corrective cycles when the last closure lands outside.
#pragma once

#include <memory>

#include "tasks/task.h"
#include "world/problem_generator.h"

namespace nr {

const Task& regraspTask();

// A problem like the paper's: the start drawn from the start arm's joint space, the goal from the
// goal arm's, chosen so that exactly `handoffs` (1, 2 or 3) are needed by Table I (other arm and
// other sector; same arm and other sector; other arm and same sector), both valid and
// collision-free, both needle positions in the shared workspace.
Problem drawRegrasp(ProblemGenerator& gen, int handoffs);
inline Problem drawRegrasp(const World& world, unsigned seed, int handoffs) {
  ProblemGenerator gen(world, seed);
  return drawRegrasp(gen, handoffs);
}

}  // namespace nr
