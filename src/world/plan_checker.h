// Owns the independent re-check of a finished plan, from the plan's own numbers only: its
// motions form one chain (each starts where the one before ended, at the waypoint it names, and
// is the kind of motion its waypoints' holders call for); every
// trajectory sample is rebuilt as an instant of the world (the needle where the first holding
// arm's joints and grasp put it) and judged by the world's one rule (World::check: limits,
// someone holding, holders agreeing, never one sector twice, the needle in view, clearance);
// adjacent samples must not jump (an IK branch change); and the straight joint-space step the
// executor takes between two samples is checked inside too (world/motion_check.h), so that no
// point of either instrument or the needle travels more than half the clearance between two
// checked configurations: every pair that may not touch stays at least half the clearance
// apart along the whole executed path.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/plan.h"
#include "core/problem.h"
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

// What a plan must do for the problem it is run for: start at the problem's start, end at its
// goal, and, for a stitch, end with the drive of exactly that stitch.
struct PlanTarget {
  std::optional<HybridState> start;       // the first sample's holder and needle pose
  std::optional<HybridState> goal;        // the last sample's: where the run must end
  std::optional<StitchSpec> stitch;       // the plan's last motion drives this stitch
  int stitch_arm = 0, stitch_grasp = -1;  // the problem's limits on the driver (0, -1: any)
  // A running suture's throws, in order: the plan makes each one's drive, tip handoff and pull,
  // with a driver and a puller the throw allows.
  std::vector<ThrowGoal> suture;
};

// How closely a plan's ends must meet its target. The planner makes its first and last samples
// from these very states (inverse kinematics to 1e-12, doubles written in full), so a plan of
// its own meets them by orders of magnitude; an edited or foreign plan does not.
struct PlanTargetTolerances {
  double m = 1e-5;         // 0.01 mm
  double rad = 1.745e-4;   // 0.01 deg
  double stitch_m = 1e-9;  // entry, exit and normal as the problem gives them
};

PlanCheck checkPlanTarget(const World& world, const Plan& plan, const PlanTarget& target,
                          const PlanTargetTolerances& tol = {});

}  // namespace nr
