// Owns the independent re-check of a finished plan, from the plan's own numbers only: every
// trajectory sample is rebuilt as an instant of the world (the needle where the first holding
// arm's joints and grasp put it) and judged by the world's one rule (World::check: limits,
// someone holding, holders agreeing, never one sector twice, the needle in view, clearance);
// adjacent samples must not jump (an IK branch change); and the straight joint-space step the
// executor takes between two samples is checked inside too (world/motion_check.h), so that no
// point of either instrument or the needle travels more than half the clearance between two
// checked configurations: every pair that may not touch stays at least half the clearance
// apart along the whole executed path.
#pragma once

#include <string>
#include <vector>

#include "core/plan.h"
#include "world/world.h"

namespace nr {

struct PlanCheck {
  bool ok = true;
  long samples = 0;                   // trajectory samples checked
  long queries = 0;                   // scene queries spent, inside steps included
  std::vector<std::string> failures;  // sentences; only the first of each kind is kept
};

struct PlanCheckTolerances {
  // The largest joint change MotionPrimitives lets through between adjacent samples (its
  // branch-jump guard); a larger step is a jump.
  double max_joint_step_rad = 0.1, max_insertion_step_m = 0.0025, max_jaw_step = 0.11;
};

// The instant a plan sample stands for (the needle from its first holder; identity if none).
WorldSample worldSampleOf(const World& world, const TrajectorySample& s);

PlanCheck checkPlan(const World& world, const Plan& plan, const PlanCheckTolerances& tol = {});

}  // namespace nr
