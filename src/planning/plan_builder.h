// Owns turning a hybrid path into an executable plan: each step becomes a transfer or a handoff
// whose world samples (from MotionPrimitives) are timed under per-joint velocity limits; and
// appending the motions that follow the needle's circle (a drive, a tip handoff, a pull).
#pragma once

#include "core/plan.h"
#include "motion/motion_primitives.h"
#include "planning/planner_config.h"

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
// The same, appended to a plan that ends where the path starts (its first waypoint is the
// plan's last); the plan's counts and planning time grow by the result's.
void appendRegrasp(Plan& plan, const MotionPrimitives& mp, const PlanningResult& result,
                   const VelocityLimits& limits = {});

// Motions with the needle on a drive's circle, appended to a plan that ends where they start,
// timed from its end, each ending at a new waypoint, with samples where part of the needle is
// below the surface marked `needle_in_tissue`. Each throws std::runtime_error when the motion
// cannot be made (it was not checked with these primitives).
//
// A stitch's drive by `holder` from its pre-drive pose, with key-frame events at the pre-drive
// pose ("pre_drive") and where the tip comes out at the exit ("tip_at_exit").
void appendDrive(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                 const HeldBy& holder, const VelocityLimits& limits = {});
// A throw's tip handoff where the drive ends (MotionPrimitives::handoff with the needle in the
// tissue), along `route`, with an event where both hold ("tip_handoff").
void appendTipHandoff(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                      const HeldBy& driver, const HeldBy& puller, const HandoffRoute& route,
                      const VelocityLimits& limits = {});
// A handoff in the tissue at `needle` on the drive's circle, elsewhere in the pull (a re-grip by
// the other arm); the same motion type and event.
void appendTipHandoffAt(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                        const Pose& needle, const HeldBy& giver, const HeldBy& receiver,
                        const HandoffRoute& route, const VelocityLimits& limits = {});
// A throw's pull by `puller` (MotionPrimitives::pull), with an event at its end ("pulled").
void appendPull(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                const HeldBy& puller, const VelocityLimits& limits = {});

// A part of a throw's pull by `holder`, from psi_from to psi_to (MotionPrimitives::pullPart),
// with an event at its end when it ends the pull ("pulled").
void appendPullPart(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                    const HeldBy& holder, double psi_from, double psi_to,
                    const VelocityLimits& limits = {});
// A re-grip in the tissue at `needle` on the drive's circle (MotionPrimitives::regrip): `from`'s
// arm lets go, the tissue holds, the arm takes it as `to`; an event where the tissue alone holds
// ("regrip").
void appendRegrip(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                  const Pose& needle, const HeldBy& from, const HeldBy& to,
                  const std::vector<Joints>& route = {}, const VelocityLimits& limits = {});

// A tighten (docs/INTERFACES.md, "The suture thread"): `held`, holding the needle at `at`, draws
// it `draw_m` straight away from the pad along its normal and brings it back, the thread left
// snug by the tissue's grip. Its samples, or the failure of the holder's IK on the way.
MotionFailure tightenSamples(const MotionPrimitives& mp, const Pose& at, const HeldBy& held,
                             double draw_m, std::vector<WorldSample>* samples);
// Appends a tighten made of `samples` (tightenSamples', from where the plan ends).
void appendTighten(Plan& plan, const HeldBy& held, const std::vector<WorldSample>& samples,
                   const VelocityLimits& limits = {});

// When the plan's last motion ends (0 for none).
double endTime(const Plan& plan);

// Adds time stamps to world samples, starting at t0; returns the samples as trajectory samples.
std::vector<TrajectorySample> timeSamples(const std::vector<WorldSample>& samples, double t0,
                                          const VelocityLimits& limits = {});

}  // namespace nr
