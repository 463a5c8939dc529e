// Owns the run under a grasp-error model (docs/DESIGN.md, "Uncertainty"): each closure's true
// grasp (captured or missed, then offset by a drawn error), the observation after it, and, in
// closed loop, what the run does next. It replans the rest from the believed grasp when that
// has moved (the HySS planner, the belief one extra grasp of its holder); backs a receiver that
// missed off and replans the handoff from a fresh observation of the giver, at most 3 tries; and
// when the last closure lands outside the final tolerance, regrasps again, at most twice. A
// stitch's drive is made anew for the believed grasp instead. In open loop it only draws.
#pragma once

#include <atomic>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/report.h"
#include "planning/regrasp_planner.h"
#include "simulation/monitors.h"
#include "simulation/run_supervisor.h"
#include "uncertainty/grasp_noise.h"
#include "world/world.h"

namespace nr {

// What the loop drives toward: a regrasp's goal, or a stitch's pre-drive state (its chosen
// holder) and the drive that follows.
struct LoopTask {
  HybridState goal;
  std::shared_ptr<const NeedleDrive> drive;
};

struct LoopSetup {
  NoiseSettings noise;
  unsigned seed = 1;         // the noise draws' (the problem's, unless --noise-seed)
  unsigned plan_seed = 1;    // the replans' planner seed
  double time_limit_s = 60;  // each replan's
  std::string scene_name;
  std::function<bool()> may_replan;         // tests only: false keeps the plan as it is
  const std::atomic<bool>* stop = nullptr;  // Ctrl-C: a replan under way ends early
};

class BeliefLoop : public RunSupervisor {
 public:
  BeliefLoop(const World& world, const PlannerConfig& config, const LoopTask& task,
             LoopSetup setup);
  std::optional<Pose> close(int arm, int aimed, bool start, const mjData* d) override;
  const Plan* next(RunMoment moment, int arm, const TrajectorySample& at, const mjData* d) override;
  const GraspSet& grasps() const override { return grasps_; }
  // Under noise, judged along the wire; a stitch's final grasp is what its drive was made for.
  VerifyTolerances tolerances() const override;
  // The report's section, with the verdict's final errors and whether the needle fell.
  UncertaintyReport report(const Verdict& v) const;
  // The plan the run started with (the run's own plan: the loop's rests follow it).
  void follows(const Plan& plan) { current_ = &plan; }

 private:
  // The needle's belief state of holder `arm` at planned joints `q`: a new extra grasp.
  HybridState believed(int arm, const Joints& q);
  const Plan* afterMiss(int receiver, const TrajectorySample& at, const mjData* d);
  const Plan* afterMotion(const TrajectorySample& at, const mjData* d, bool start);
  // Plans from `from` toward the task (to `goal` when given, the task's otherwise), after
  // `prefix` (a plan ending at `from`, or none), timed into replan_time_s; the rest to follow.
  // When none can be made: a `required` replan (the run cannot go on as planned) ends the loop
  // (gave_up) after the prefix; any other leaves the plan in force (null).
  const Plan* replan(const HybridState& from, const std::optional<HybridState>& goal, Plan prefix,
                     const mjData* d, bool required);
  const Plan* plan(const HybridState& from, const HybridState& to, Plan rest, bool required,
                   const mjData* d);
  const Plan* failed(const std::string& why, bool required, Plan prefix, const mjData* d);
  // `rest` is played from now on.
  const Plan* follow(Plan rest, const mjData* d);
  bool beliefMoved(int arm, int assumed) const;
  // Whether the state is one a plan may end at (touching, at most).
  bool standsAt(const HybridState& s) const;
  // No handoff of the plan in force follows the motion at time t (`counting_now`: nor is it
  // one itself).
  bool lastClosure(double t, bool counting_now) const;
  const Motion* motionAt(double t) const;
  const World& world_;
  PlannerConfig config_;
  LoopTask task_;
  LoopSetup setup_;
  GraspSet grasps_;
  NoiseDraws draws_;
  PerArm<std::optional<Pose>> truth_, belief_;
  std::deque<Plan> rests_;
  const Plan* current_ = nullptr;
  double t0_ = 0;  // when the plan in force began, in run time
  bool fresh_ = false;
  int tries_ = 0;
  UncertaintyReport r_;
};

}  // namespace nr
