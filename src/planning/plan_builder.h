// Owns turning a hybrid path into an executable plan: each step becomes a transfer or a handoff
// whose world samples (from MotionPrimitives) are timed under per-joint velocity limits.
#pragma once

#include "core/plan.h"
#include "planning/planner_config.h"
#include "world/motion_primitives.h"

namespace nr {

// Velocity limits the trajectories respect (rad/s, m/s). The dVRK's own are higher; these
// keep the executed motion well inside what the servos track closely.
struct VelocityLimits {
  double outer = 0.5, insertion = 0.05, wrist = 1.5, jaw = 2.0;
  double of(int joint) const { return joint <= 1 ? outer : joint == 2 ? insertion : wrist; }
};

// Throws std::runtime_error when a step of the path cannot be made into a motion (the path did
// not come from a successful check with the same primitives).
Plan buildPlan(const MotionPrimitives& mp, const PlanningResult& result, const std::string& scene,
               const VelocityLimits& limits = {});

// Appends a stitch's drive to a plan that ends at its pre-drive pose, held by `holder`: the
// drive's samples (MotionPrimitives::drive), timed from the plan's end, a waypoint where the
// drive ends, samples with part of the needle below the surface marked `needle_in_tissue`, and
// key-frame events at the pre-drive pose and where the tip comes out at the exit. Throws
// std::runtime_error when the drive cannot be made (it was not checked with these primitives).
void appendDrive(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                 const HeldBy& holder, const VelocityLimits& limits = {});

// Adds time stamps to world samples, starting at t0; returns the samples as trajectory samples.
std::vector<TrajectorySample> timeSamples(const std::vector<WorldSample>& samples, double t0,
                                          const VelocityLimits& limits = {});

}  // namespace nr
