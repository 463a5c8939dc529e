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

#include <functional>
#include <optional>
#include <set>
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

// `query`: the scratch the re-check runs on (the caller's, one per thread).
PlanCheck checkPlan(const World& world, SceneQuery& query, const Plan& plan,
                    const PlanCheckTolerances& tol = {});

// What a plan must start and end at, as the problem it is run for (or its own waypoints) says:
// what its task demands beyond that is the task's (tasks/task.h).
struct PlanTarget {
  std::optional<HybridState> start;  // the first sample's holder and needle pose
  std::optional<HybridState> goal;   // the last sample's: where the run must end
};

// Adds failures to a check, the first sentence of each kind only.
class PlanFaults {
 public:
  explicit PlanFaults(PlanCheck& check) : check_(check) {}
  void operator()(const std::string& kind, const std::string& sentence);

 private:
  PlanCheck& check_;
  std::set<std::string> kinds_;
};

// How sample `s` stands against a hybrid state: "" when `want`'s holder holds the needle there
// within (m, rad) of its pose, else what differs.
std::string offState(const World& world, const TrajectorySample& s, const HybridState& want,
                     double m, double rad);

// How closely a plan's ends must meet its target. The planner makes its first and last samples
// from these very states (inverse kinematics to 1e-12, doubles written in full), so a plan of
// its own meets them by orders of magnitude; an edited or foreign plan does not.
struct PlanTargetTolerances {
  double m = 1e-5;         // 0.01 mm
  double rad = 1.745e-4;   // 0.01 deg
  double stitch_m = 1e-9;  // entry, exit and normal as the problem gives them
};

// The plan has motions and starts and ends at the target; `more`, given, adds the task's own
// checks of it (only when it has motions).
PlanCheck checkPlanTarget(const World& world, const Plan& plan, const PlanTarget& target,
                          const PlanTargetTolerances& tol = {},
                          const std::function<void(PlanFaults&)>& more = {});

}  // namespace nr
