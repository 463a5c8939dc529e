// Owns what a running suture demands of its plan beyond the one rule (docs/INTERFACES.md,
// "Running suture"): the plan makes every throw of the suture, in order, and nothing else in the
// tissue: its motions in the tissue are throw 1's drive, tip handoff and pull, then throw 2's, and
// so on, each for its throw's stitch, with a driver and a puller the throw allows, from the
// pre-drive pose to the needle pulled out; and the throw numbers its motions carry never go down.
#pragma once

#include <vector>

#include "plan_check/plan_checker.h"
#include "tasks/suture/suture_goal.h"

namespace nr {

void checkSuture(const World& world, const Plan& plan, const std::vector<ThrowGoal>& throws,
                 PlanFaults& fail);

}  // namespace nr
