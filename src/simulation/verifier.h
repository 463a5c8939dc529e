// Owns the judgement of a simulated run: the standard monitors (simulation/monitors.h) watch
// the run, and the verdict lists every failed check as one sentence; verified when none
// failed. The tolerances: the needle within 1 mm and 2 deg of its planned pose throughout, the
// final needle-in-gripper transform within 0.5 mm and 1 deg of the goal grasp.
#pragma once

#include <atomic>
#include <vector>

#include "simulation/executor.h"
#include "simulation/monitors.h"

namespace nr {

class Verifier {
 public:
  explicit Verifier(const VerifyTolerances& tol = {}) : needle_(tol), final_(tol) {}
  // The monitors to hand to Executor::run, plus any extra ones (they judge too).
  std::vector<Monitor*> monitors(const std::vector<Monitor*>& extra = {});
  // The verdict of the run the monitors watched, against a goal.
  Verdict verdict(const VerifyGoal& goal, const GraspSet& grasps, double sim_time_s);

 private:
  NeedleMonitor needle_;
  HoldMonitor hold_;
  ContactMonitor contact_;
  SaturationMonitor saturation_;
  TrackingMonitor tracking_;
  FinalGraspMonitor final_;
  std::vector<Monitor*> extra_;
};

// Executes the plan and judges it: the common case of the above. Under a supervisor (a grasp
// error model), judged with the supervisor's tolerances and grasps.
Verdict executeAndVerify(Executor& executor, const Plan& plan, const VerifyGoal& goal,
                         const GraspSet& grasps, const FrameHook& frames = {},
                         FaultHook* faults = nullptr, const std::vector<Monitor*>& extra = {},
                         const std::atomic<bool>* stop = nullptr,
                         RunSupervisor* supervisor = nullptr);

}  // namespace nr
