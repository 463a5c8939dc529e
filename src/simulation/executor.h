// Owns running a plan in MuJoCo dynamics: the needle a free body under gravity, the arms on PD
// position servos that track the plan (TrajectoryController), grasps as the psmN_grasp welds
// switched when the plan says an arm starts or stops holding (GraspWelds). It plays the
// timeline step by step and shows every step to the monitors; it judges nothing itself. Under a
// grasp-error model each closure takes the grasp the model says (or misses), an observer looks
// at it, and a RunSupervisor told of it may give the rest of the run (at the start, after a
// closure or at a motion's end).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/plan.h"
#include "simulation/grasp_errors.h"
#include "simulation/monitor.h"
#include "simulation/observer.h"
#include "simulation/run_supervisor.h"

namespace nr {

// Called at the start, at the end of every motion and at the very end, with a label.
using FrameHook = std::function<void(const std::string& label, const mjData* d)>;

// What a run is executed with besides its plan and monitors, all optional: key frames, a test's
// fault hook, a stop flag (Ctrl-C); and under a grasp-error model, the model that decides what
// each closure really takes, the observer that looks after each, and a supervisor (a closed
// loop) that is told of each and may give the rest of the run.
struct ExecutionHooks {
  FrameHook frames;
  FaultHook* faults = nullptr;
  const std::atomic<bool>* stop = nullptr;
  GraspErrorModel* errors = nullptr;
  Observer* observer = nullptr;
  RunSupervisor* supervisor = nullptr;
};

// MuJoCo found a NaN, an infinity or a huge value in the state (its warnings BADQPOS, BADQVEL,
// BADQACC) and reset it: the physics blew up (a grasp far outside the jaws, a huge force). The
// run ends there; its verdict names it.
class SimulationDiverged : public std::runtime_error {
 public:
  SimulationDiverged(double t, const std::string& what);
  double time() const { return t_; }

 private:
  double t_;
};

class Executor {
 public:
  explicit Executor(std::shared_ptr<const SceneModel> scene);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  // Runs the plan and kSettleTime beyond its end (of the last rest a supervisor gave); returns
  // the simulated time. Throws Interrupted at the first step after `*hooks.stop` is set, and
  // SimulationDiverged at the first step MuJoCo finds the state bad. Under a supervisor, its
  // grasps() stand for `grasps`.
  double run(const Plan& plan, const GraspSet& grasps, const std::vector<Monitor*>& monitors,
             const ExecutionHooks& hooks = {});
  // Simulated past the plan's end, so that the arms and the needle settle before the verdict.
  static constexpr double kSettleTime = 0.3;
  const SceneModel& scene() const { return *scene_; }

 private:
  std::shared_ptr<const SceneModel> scene_;
  mjModel* model_ = nullptr;  // own copy: eq_active and eq_data live in mjModel in 2.2.2
  mjData* data_ = nullptr;
};

}  // namespace nr
