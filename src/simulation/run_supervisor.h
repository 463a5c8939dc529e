// Owns the interface of what decides, while a run executes under a grasp-error model, what is
// played next: a closed loop that keeps a belief from the observations it is handed and replans
// the rest (uncertainty/belief_loop.h). It is told of the start, of every closure (caught, with
// the observation that followed; or missed) and of every motion's end, and never sees the
// simulation: a RunView is all it may ask of the run (a fresh look at a holder). Without one,
// the plan is played as it is.
#pragma once

#include "core/plan.h"
#include "grasps/grasp_set.h"
#include "simulation/observation.h"

namespace nr {

// How a closure of a gripper on the needle came out.
enum class Closure { kCaught, kMissed };

// What a supervisor may ask of the run while it decides.
class RunView {
 public:
  virtual ~RunView() = default;
  // A fresh look at what `arm` holds (it must hold the needle); `afresh`: the looks before it no
  // longer count (the report fuses the looks from the last afresh one on, as the loop does).
  virtual Observation look(int arm, bool afresh) = 0;
};

class RunSupervisor {
 public:
  virtual ~RunSupervisor() = default;
  // Each answer is what to play from now on: a plan whose first sample is the state commanded
  // now (times from 0), owned by the supervisor until the run ends; null to go on as planned.
  // `at` is the planned sample of that instant; `t` the run's time.
  //
  // At the start, once the start holder's grasp was observed.
  virtual const Plan* started(const Observation& o, const TrajectorySample& at, double t,
                              RunView& view) = 0;
  // After gripper `arm` closed: caught (`o` the observation that followed) or missed (`o` null).
  virtual const Plan* closed(int arm, Closure c, const Observation* o, const TrajectorySample& at,
                             double t, RunView& view) = 0;
  // At a motion's end (`at` its last sample).
  virtual const Plan* motionEnded(const TrajectorySample& at, double t, RunView& view) = 0;
  // The grasps the plans played refer to: the problem's set and any extras added on the way.
  virtual const GraspSet& grasps() const = 0;
};

}  // namespace nr
