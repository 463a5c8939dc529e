// Owns the interface of what decides, while a run executes, how each closure of a gripper on
// the needle comes out and what is played next: a closed loop that observes the grasp it got
// and replans the rest (uncertainty/belief_loop.h), or an open loop that only draws the error.
// Without one, every grasp is the planned one and the plan is played as it is.
#pragma once

#include <optional>

#include "core/plan.h"
#include "simulation/monitors.h"
#include "world/scene_model.h"

namespace nr {

// When the executor asks what to play next.
enum class RunMoment { kStart, kClosure, kMotionEnd };

class RunSupervisor {
 public:
  virtual ~RunSupervisor() = default;
  // The grasp gripper `arm` really takes as it closes aimed at grasp `aimed` (at the start: the
  // grasp it holds, `start` true): the needle in its tool tip; none for a miss. `d` is the
  // instant of closing, the needle where it really is.
  virtual std::optional<Pose> close(int arm, int aimed, bool start, const mjData* d) = 0;
  // What to play from now on: a plan whose first sample is the state commanded now (times from
  // 0), owned by the supervisor until the run ends; null to go on as planned. Asked at the
  // start, after every closure (`arm` the closing one) and at every motion's end (`arm` 0);
  // `at` is the planned sample of that instant (the closing one, the motion's last).
  virtual const Plan* next(RunMoment moment, int arm, const TrajectorySample& at,
                           const mjData* d) = 0;
  // The grasps the plans played refer to: the problem's set and any extras added on the way.
  virtual const GraspSet& grasps() const = 0;
  // How the run it supervised is judged.
  virtual VerifyTolerances tolerances() const = 0;
};

}  // namespace nr
