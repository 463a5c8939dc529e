// Owns the running-suture task (docs/INTERFACES.md, "Running suture"): a goal given as throws in
// order. Its run checks the throws against the pad and each other and chooses every throw's
// driver, puller and protrusion before anything is planned (throw_choice.h); it plans throw by
// throw (suture_planner.h); its plan must make every throw in order (suture_check.h); each
// throw's execution is judged at the entry and exit, off the circle in the drive and the pull, and
// pulled out (tasks/stitch/drive_monitor.h); it reports every throw as planned and executed.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "tasks/stitch/drive_run.h"
#include "tasks/suture/suture_planner.h"
#include "tasks/suture/suture_report.h"
#include "tasks/task.h"

namespace nr {

class SutureRun : public DriveRun {
 public:
  // A problem's: every throw chosen (InputError for a throw the pad cannot take,
  // InfeasibleThrow for one no pair can make).
  SutureRun(const TaskContext& c, const Problem& p);
  // A plan given whole for a problem: its throws checked against the problem's, its own drivers
  // and pullers judged.
  SutureRun(const TaskContext& c, const Problem& p, const Plan& plan);
  // A plan given alone: its own throws, from its first waypoint to its last.
  SutureRun(const TaskContext& c, const Plan& plan);
  int handoffsNeeded(const GraspSet& grasps, const Plan* given) const override;
  TaskPlanning plan(RegraspPlanner& planner, const PlanRequest& request) override;
  HybridState end(const Plan&) const override { return goal_; }
  void checkPlan(const World& world, const Plan& plan, PlanFaults& fail) const override;
  // Under a grasp-error model: a driver's believed grasp is accepted when it can drive its throw
  // whole; a grasp taken in the tissue (the tip, or a re-grip in the pull) when it can pull its
  // part from where the needle is seen and hand the needle on after it as planned.
  bool accepts(const World& world, const HybridState& b, const LoopPoint& p) const override;
  // The rest of the suture from a believed state: into the throw's pre-drive state (by its
  // driver, or keeping the believed grasp, the drive then made for it) and its drive, tip
  // handoff and pull. From a grasp taken in the tissue: its part of the pull from where the
  // needle is seen (kept), or a re-grip to the planned grasp first (not kept); after a receiver
  // missed, the change of hands again from the giver, at the needle as it is seen now. Then the
  // rest of the pull as planned, and every throw left, each from where the one before left the
  // needle.
  RestResult rest(const RestRequest& q, Plan& rest) const override;
  void report(const RunOutcome& outcome, Report& r) const override;
  void describe(const RunOutcome& outcome, std::ostream& out) const override;
  // Every throw's choice and what each cost (none chosen for a plan given whole).
  const SuturePlanning& planning() const { return record_; }
  // Throws as reported: as planned, or as the given plan has them, with the executed errors.
  std::vector<ThrowReport> throwReports(const RunOutcome& outcome) const;

 private:
  // Where in the suture a loop point is: a throw's regrasp (from 0); the pull on from `psi`
  // after the needle changed hands there (the tip taken, or a re-grip in the pull); that change
  // of hands again after its receiver missed, the giver holding; or within a part of the pull
  // (the plan goes on: nothing is corrected there).
  struct Stage {
    enum Kind { kRegrasp, kPull, kTipAgain, kInTissue } kind = kRegrasp;
    size_t throw_index = 0;
    double psi = 0;   // kPull, kTipAgain: where along the throw's turn the hands change
    size_t next = 0;  // kPull, kTipAgain: the first of the throw's re-grips after psi
  };
  Stage stageOf(const LoopPoint& p, const HybridState& b) const;
  // The rest's part from the stage: appended to `rest`, then the throws after it.
  RestResult restOfThrow(const RestRequest& q, const Stage& s, Plan& rest) const;
  // The same from a change of hands in the tissue at s.psi: appended to `rest`, or why not.
  std::string pullOn(const RestRequest& q, const Stage& s, Plan& rest) const;
  std::vector<ThrowGoal> throws_;
  std::vector<ThrowPlan> throw_plans_;  // how each throw is made, chosen or as the plan makes it
  MotionResolution resolution_;
  SuturePlanning record_;
  bool chosen_ = false;
  std::optional<ThreadSettings> thread_;  // executed with the thread: its plan tightens it
  std::string file_;                      // the problem's, for a throw refused while planning
  int handoffs_needed_ = 0;               // the planned plan's
  std::optional<Plan> given_;
};

const Task& sutureTask();

}  // namespace nr
