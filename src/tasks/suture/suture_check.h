// Owns what a running suture demands of its plan beyond the one rule (docs/INTERFACES.md,
// "Running suture", "Regrasps in the tissue"): the plan makes every throw of the suture, in order,
// and nothing else in the tissue. A throw's motions in the tissue are its drive, then a tip
// handoff (or a re-grip by the driver's arm) and a pull, then for each further change of hands a
// re-grip or a handoff and another pull; each for its throw's stitch, with a driver and a puller
// the throw allows, its pulls turning the needle on without a gap from psi_end to psi_pull, from
// the pre-drive pose to the needle pulled out; and the throw numbers its motions carry never go
// down.
#pragma once

#include <vector>

#include "plan_check/plan_checker.h"
#include "tasks/suture/suture_goal.h"

namespace nr {

void checkSuture(const World& world, const Plan& plan, const std::vector<ThrowGoal>& throws,
                 PlanFaults& fail);

}  // namespace nr
