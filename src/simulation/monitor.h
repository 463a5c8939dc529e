// Owns what the executor shows the parts that watch a run: at every physics step, the model
// and data, the plan sample in force, the arms' commands and which grasp welds are on; and the
// interfaces of a monitor (one verifier check, measuring as the run goes and judging at the
// end) and of a fault hook (what tests install to make a run go wrong on purpose).
#pragma once

#include "grasps/grasp_set.h"
#include "simulation/controller.h"
#include "simulation/grasp_welds.h"

namespace nr {

struct Verdict;

struct StepView {
  const mjModel* m;
  const mjData* d;
  const SceneModel& scene;
  const GraspSet& grasps;
  const TrajectorySample& planned;  // the sample in force (its grasp and grasp-zone flags)
  const ArmCommand* command;        // both arms' commands this step, PSM1's first
  const ArmCommand& commandOf(int arm) const { return command[arm - 1]; }
  const GraspWelds& welds;
};

class Monitor {
 public:
  virtual ~Monitor() = default;
  virtual void start(const StepView&) {}
  virtual void step(const StepView& v) = 0;  // after every physics step
  virtual void weldFailed(int /*arm*/, double /*t*/) {}
  // A supervisor replaced the rest of the run at time t0 by `rest` (its times from 0).
  virtual void replanned(const Plan& /*rest*/, double /*t0*/) {}
  virtual void finish(const StepView&) {}
  // Adds its measurements to the verdict and one sentence per failed check.
  virtual void judge(Verdict& v) const = 0;
};

class FaultHook {
 public:
  virtual ~FaultHook() = default;
  // Before the run, on the executor's own copy of the model (restored before every run).
  virtual void prepare(mjModel* /*m*/, const SceneModel& /*scene*/) {}
  // Whether arm's weld may engage now (under a grasp-error model, a refused one is a miss).
  virtual bool weldEngages(int /*arm*/, double /*t*/) { return true; }
  // May change the commands of this step.
  virtual void command(const mjData* /*d*/, const SceneModel& /*scene*/,
                       const TrajectorySample& /*planned*/, ArmCommand* /*cmd*/) {}
};

}  // namespace nr
