// Owns the stitch task (docs/INTERFACES.md, "Stitches"): a goal given as where the needle must
// enter and leave the tissue. Its run chooses the arm and grasp whose whole drive is feasible with
// the most joint-limit margin, plans the regrasp into that holder's pre-drive state and appends
// the drive; its plan must end with exactly that drive; its execution is judged at the entry, the
// exit and off the drive's circle (DriveMonitor); it reports the choice and those errors. Under a
// grasp-error model the drive is made for the grasp its driver got.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "motion/drive_check.h"
#include "tasks/stitch/drive_run.h"
#include "tasks/stitch/stitch_goal.h"
#include "tasks/task.h"

namespace nr {

// A stitch goal, chosen: its drive, every allowed holder ranked, and what choosing and making the
// drive cost.
struct StitchChoice {
  std::shared_ptr<const NeedleDrive> drive;
  std::vector<DriveCandidate> ranking;  // feasible first, best first
  double choice_time_s = 0, drive_time_s = 0;
  const DriveCandidate& chosen() const { return ranking.front(); }
  int feasible() const;  // the feasible come first
};

// The stitch's drive, or an InputError naming `file` and the field (drive_check.h's rules).
NeedleDrive stitchDrive(const World& world, const StitchGoal& goal, const std::string& file);

class StitchRun : public DriveRun {
 public:
  // A problem's: with `choose`, its holder chosen (InputError when none can drive it); else the
  // plan's own driver is judged (a plan given whole).
  StitchRun(const TaskContext& c, const Problem& p, bool choose);
  // A plan's own stitch (its last motion's), from its first waypoint to its last.
  explicit StitchRun(const Plan& plan);
  // A plan given whole drives with its own driver: the pre-drive state is that holder's.
  void ownDriver(const Plan& plan);
  TaskPlanning plan(RegraspPlanner& planner, const PlanRequest& request) override;
  HybridState end(const Plan& plan) const override;
  void checkPlan(const World& world, const Plan& plan, PlanFaults& fail) const override;
  // The believed grasp can drive the stitch: its whole drive feasible.
  bool accepts(const World& world, const HybridState& b, const LoopPoint& p) const override;
  // The regrasp into the pre-drive pose (by the chosen holder, or keeping the believed grasp),
  // then the drive made for that holder.
  RestResult rest(const RestRequest& q, Plan& rest) const override;
  void report(const RunOutcome& outcome, Report& r) const override;
  void describe(const RunOutcome& outcome, std::ostream& out) const override;
  // The choice (none for a plan given whole).
  const std::optional<StitchChoice>& choice() const { return choice_; }

 private:
  StitchSpec spec_;
  std::shared_ptr<const NeedleDrive> drive_;  // none when the spec is not a drive (a plan's own)
  int arm_limit_ = 0, grasp_limit_ = -1;      // the problem's limits on the driver
  std::optional<StitchChoice> choice_;
  std::optional<HybridState> own_end_;  // a plan given alone ends at its last waypoint
  MotionResolution resolution_;         // what its drives are made and checked at
};

const Task& stitchTask();

}  // namespace nr
