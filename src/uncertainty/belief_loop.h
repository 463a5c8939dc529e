// Owns the decisions of the closed loop under a grasp-error model (docs/DESIGN.md, "Uncertainty"):
// told of every closure and observation (simulation/run_supervisor.h), it keeps the belief
// (uncertainty/belief.h) and decides. After a closure whose observed grasp has moved from the one
// the plan assumed, it replans the rest from the believed state; when the closure is the last
// before the task uses the grasp (its goal, its drive, its pull), it makes the task's next step
// with the believed grasp if the task accepts it (a regrasp's goal within tolerance, a feasible
// drive), else regrasps again, at most twice for each use of a grasp. A closure that ends its
// motion (a re-grip's) is decided at once. After a miss it backs the receiver off and replans
// from a fresh look at the giver, at most 3 tries; a re-grip that misses while the tissue holds
// the needle backs out along its approach and closes again, at most 3 tries. A grasp about to be
// used in the tissue (a drive, a pull) is looked at again until the belief pins the needle down
// to half the tissue tolerance. A grasp not seen at a motion's end (the needle off the picture,
// or hidden) is looked at again; if it is still not seen, the holder is taken to where the
// observer expects to see the needle and back (view_detour.h), with a look at the far end; at
// most twice per closure. What a rest is, the task says (loop_task.h). Every rest is re-checked
// by the plan checker before it is followed. It never sees the simulation, nor the truth.
#pragma once

#include <atomic>
#include <deque>
#include <functional>
#include <string>

#include "simulation/grasp_noise.h"
#include "simulation/run_supervisor.h"
#include "uncertainty/belief.h"
#include "uncertainty/loop_task.h"
#include "uncertainty/uncertainty_report.h"

namespace nr {

struct LoopSetup {
  NoiseSettings noise;
  unsigned plan_seed = 1;    // the replans' planner seed
  double time_limit_s = 60;  // each replan's
  std::string scene_name;
  std::function<bool()> may_replan;         // tests only: false keeps the plan as it is
  const std::atomic<bool>* stop = nullptr;  // Ctrl-C: a replan under way ends early
  // What the observer expects to see where; none: a grasp not seen is never looked for elsewhere.
  ViewPredictor* views = nullptr;
};

// How a decision came out.
enum class LoopOutcome {
  kGoOn,    // the plan in force goes on
  kFollow,  // a rest was made and is followed
  kGaveUp,  // the loop stops short (the run goes on with the retreat, if any)
};

class BeliefLoop : public RunSupervisor {
 public:
  BeliefLoop(const World& world, const PlannerConfig& config, const LoopTask& task,
             LoopSetup setup);
  // The plan the run starts with (the run's own plan: the loop's rests follow it).
  void follows(const Plan& plan) { current_ = &plan; }
  const Plan* started(const Observation& o, const TrajectorySample& at, double t,
                      RunView& view) override;
  const Plan* closed(int arm, Closure c, const Observation* o, const TrajectorySample& at, double t,
                     RunView& view) override;
  const Plan* motionEnded(const TrajectorySample& at, double t, RunView& view) override;
  const GraspSet& grasps() const override { return belief_.grasps(); }
  // What it did: replans, corrective cycles, what they cost, why it gave up (the report's
  // section has the rest from the simulation's side).
  int replans() const { return replans_; }
  int replansFailed() const { return replans_failed_; }
  int corrections() const { return corrections_; }
  double replanTimeS() const { return replan_time_s_; }
  // Detours taken to see a grasp not seen (view_detour.h).
  int detours() const { return detours_; }
  const std::string& gaveUp() const { return gave_up_; }

 private:
  bool active() const;
  const Plan* afterMotion(const TrajectorySample& at, double t, bool start, RunView& view);
  const Plan* afterMiss(int receiver, const TrajectorySample& at, double t, RunView& view);
  // Replans from holder `arm`'s believed state at joints `q`, after `prefix` (a plan ending
  // there, or none); `required`: the run cannot go on as planned (a miss), so a rest that cannot
  // be made ends the loop.
  LoopOutcome replan(int arm, const Joints& q, const LoopPoint& p, bool keep, Plan prefix,
                     bool required, double t);
  // A rest could not be made: a required one ends the loop, after `prefix` (its grasps the
  // decision's `grasps`).
  LoopOutcome fail(const std::string& why, bool required, Plan prefix, const GraspSet& grasps,
                   double t);
  void follow(Plan rest, double t);
  // The rest this decision followed (none when it followed none), handed to the executor once.
  const Plan* take();
  bool accepted(int arm, const Joints& q, const LoopPoint& p) const;
  const Motion* motionAt(double t) const;
  // What comes first after `now` (with `counting_now`, from it on): a handoff, a motion in the
  // tissue (the grasp is used there), or the plan's end.
  enum class NextUse { kHandoff, kTissue, kEnd };
  NextUse nextUse(const Motion* now, bool counting_now) const;
  // A grasp about to be used in the tissue is looked at again until the belief puts every point
  // of the needle within NoiseSettings::kTissueSigmaMm at one standard deviation.
  void lookUntilPrecise(int arm, RunView& view);
  // A grasp still not seen: a detour to a view and back, followed by the task's rest from where it
  // ends (the grasp meant, as the belief has it); false when none is made.
  bool lookFromElsewhere(int arm, const TrajectorySample& at, const LoopPoint& p, double t);
  Plan retreatFrom(const Motion& m, int receiver, const HybridState& giver, double t_close) const;
  // A re-grip in the tissue whose jaws closed on nothing: they open and back out along the
  // approach and come in again to close where they aimed (no arm holds the needle, so no look
  // can say better where it is), then the task's rest from the grasp taken.
  const Plan* retakeInTissue(int arm, const Motion& m, double t);
  // Re-grip m's approach from its closure (its last sample), out and in again: a plan of one
  // motion from `held`, the grasp m takes, back to it (none when m has no approach to back out
  // along).
  Plan againInTissue(const Motion& m, const HybridState& held, int arm) const;
  const World& world_;
  PlannerConfig config_;
  const LoopTask& task_;
  LoopSetup setup_;
  Belief belief_;
  std::deque<Plan> rests_;
  const Plan* current_ = nullptr;
  const Plan* next_ = nullptr;  // the rest a decision made, for the executor to follow
  double t0_ = 0;               // when the plan in force began, in run time
  bool fresh_ = false;          // an observation not yet acted on
  int tries_ = 0;
  Motion retake_;            // the re-grip whose closure missed, while it is being tried again
  HybridState retake_held_;  // and the grasp it takes
  static constexpr int kDetoursPerClosure = 2;
  int detoured_ = 0;                    // detours since the last closure
  const Motion* look_after_ = nullptr;  // a detour's way out, at whose end the loop looks
  int detours_ = 0;
  int replans_ = 0, replans_failed_ = 0, corrections_ = 0;
  int corrected_ = 0;  // corrective cycles spent on the grasp that is next used
  double replan_time_s_ = 0;
  std::string gave_up_;
};

}  // namespace nr
