// Owns the judgement of a simulated run: the standard monitors (simulation/monitors.h) watch
// the run, and the verdict lists every failed check as one sentence; verified when none
// failed. The tolerances: the needle within 1 mm and 2 deg of its planned pose throughout, the
// final needle-in-gripper transform within 0.5 mm and 1 deg of the goal grasp (a grasp-error
// model's are wider: VerifyTolerances::underNoise).
#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include "simulation/executor.h"
#include "simulation/monitors.h"

namespace nr {

class Verifier {
 public:
  // `plan`: the run's (the tissue monitor follows its stretches in the pad).
  Verifier(const Plan& plan, const VerifyTolerances& tol = {})
      : needle_(tol), final_(tol), tissue_(plan) {}
  // The monitors to hand to Executor::run, plus any extra ones (they judge too, after the
  // standard ones). `scene`: the tissue monitor watches only where there is a pad.
  std::vector<Monitor*> monitors(const SceneModel& scene, const std::vector<Monitor*>& extra = {});
  // The verdict of the run the monitors watched, against a goal.
  Verdict verdict(const VerifyGoal& goal, const GraspSet& grasps, double sim_time_s);

 private:
  NeedleMonitor needle_;
  HoldMonitor hold_;
  ContactMonitor contact_;
  SaturationMonitor saturation_;
  TrackingMonitor tracking_;
  FinalGraspMonitor final_;
  TissueMonitor tissue_;
  std::vector<Monitor*> all_;
};

// What executeAndVerify runs with besides the plan: the executor's hooks, extra monitors (a
// task's, watchers), and the tolerances of the verdict.
struct ExecutionOptions : ExecutionHooks {
  std::vector<Monitor*> monitors;
  VerifyTolerances tolerances;
};

// Executes the plan and judges it: the common case of the above. Under a supervisor, judged
// with its grasps.
Verdict executeAndVerify(Executor& executor, const Plan& plan, const VerifyGoal& goal,
                         const GraspSet& grasps, const ExecutionOptions& options = {});

}  // namespace nr
