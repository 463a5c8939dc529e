// Owns the independent re-check of a finished plan, from the plan's own numbers only: every
// trajectory sample within joint limits and collision-free but for allowed contacts, adjacent
// samples close enough that nothing can hide between them, the needle pose implied by each
// holding arm agreeing, someone always holding, never both in one sector.
#pragma once

#include <string>
#include <vector>

#include "io/plan.h"
#include "planning/regrasp_context.h"

namespace nr {

struct PlanCheck {
  bool ok = true;
  long samples = 0;
  std::vector<std::string> failures;  // sentences; only the first of each kind is kept
};

struct PlanCheckTolerances {
  // The largest joint change MotionPrimitives lets through between adjacent samples (its
  // branch-jump guard); a larger step is a jump nothing checked.
  double max_joint_step_rad = 0.1, max_insertion_step_m = 0.0025, max_jaw_step = 0.11;
  // Two holders' implied needle poses are the same pose up to IK rounding.
  double agree_m = 1e-6, agree_rad = 1e-5;
};

PlanCheck checkPlan(const RegraspContext& ctx, const Plan& plan,
                    const PlanCheckTolerances& tol = {});

}  // namespace nr
