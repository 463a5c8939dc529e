#include "tasks/stitch/stitch_task.h"

#include <algorithm>
#include <chrono>
#include <ostream>
#include <stdexcept>

#include "core/run_errors.h"
#include "io/paths.h"
#include "planning/plan_builder.h"
#include "tasks/stitch/stitch_bench.h"
#include "tasks/stitch/stitch_report.h"
#include "world/problem_states.h"

namespace nr {

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The holder a plan drives with (its last motion's, when that is a drive), else whoever holds
// at its end.
HeldBy driverOf(const Plan& plan) {
  if (!plan.motions.empty() && plan.motions.back().type == Motion::Type::kDrive)
    return plan.motions.back().held;
  return plan.waypoints.empty() ? HeldBy{} : plan.waypoints.back().held;
}

}  // namespace

int StitchChoice::feasible() const {
  int n = 0;
  while (n < static_cast<int>(ranking.size()) && ranking[static_cast<size_t>(n)].feasible) ++n;
  return n;
}

NeedleDrive stitchDrive(const World& world, const StitchGoal& goal, const std::string& file) {
  std::string field;
  const std::string why = stitchProblem(world, goal.spec, &field);
  if (!why.empty())
    throw InputError(file, field.empty() ? "goal.stitch" : "goal.stitch." + field, why);
  return NeedleDrive(goal.spec, kNeedleRadius);
}

StitchRun::StitchRun(const TaskContext& c, const Problem& p, bool choose)
    : resolution_(c.resolution) {
  start_ = resolveState(c.world, c.query, p.start, p.file, "start");
  const StitchGoal& g = p.goalAs<StitchGoal>();
  spec_ = g.spec;
  arm_limit_ = g.arm;
  grasp_limit_ = g.grasp;
  const auto t0 = std::chrono::steady_clock::now();
  drive_ = std::make_shared<const NeedleDrive>(stitchDrive(c.world, g, p.file));
  if (!choose) return;
  StitchChoice ch;
  ch.drive = drive_;
  ch.ranking = DriveChecker(c.world, c.resolution).rank(*drive_, g.arm, g.grasp);
  if (ch.ranking.empty() || !ch.ranking.front().feasible) {
    const std::string field = g.grasp >= 0 ? "goal.grasp" : g.arm != 0 ? "goal.arm" : "goal.stitch";
    throw InputError(p.file, field,
                     "no arm and grasp can drive this stitch; the best candidate, " +
                         (ch.ranking.empty() ? std::string("none") : ch.ranking.front().failure));
  }
  ch.choice_time_s = secondsSince(t0);
  goal_ = HybridState{drive_->needleAt(drive_->psiStart()), ch.chosen().held};
  choice_ = std::move(ch);
}

StitchRun::StitchRun(const Plan& plan) {
  start_ = plan.waypoints.front();
  own_end_ = plan.waypoints.back();
  goal_ = plan.waypoints.back();
  spec_ = plan.motions.back().stitch;
  try {
    drive_ = std::make_shared<const NeedleDrive>(spec_, kNeedleRadius);
  } catch (const std::invalid_argument&) {
    return;  // the plan check says why
  }
  ownDriver(plan);
}

bool StitchRun::accepts(const World& world, const HybridState& b, const LoopPoint&) const {
  return drive_ && DriveChecker(world, resolution_).check(*drive_, b.held).feasible;
}

RestResult StitchRun::rest(const RestRequest& q, Plan& rest) const {
  if (!drive_ || (q.keep && !accepts(q.world, q.from, q.point))) return RestResult{};
  const HybridState to = q.keep ? HybridState{goal_.needle, q.from.held} : goal_;
  RestResult r = appendRegraspLeg(q, q.from, to, rest);
  if (r.status == RestStatus::kMade) appendDrive(rest, q.planner.primitives(), *drive_, to.held);
  return r;
}

void StitchRun::ownDriver(const Plan& plan) {
  goal_ = HybridState{drive_->needleAt(drive_->psiStart()), driverOf(plan)};
}

TaskPlanning StitchRun::plan(RegraspPlanner& planner, const PlanRequest& q) {
  TaskPlanning out;
  out.planning = planner.solve(start_, goal_, q.time_limit_s, q.seed, q.stop);
  if (q.stop && q.stop->load()) throw Interrupted();
  if (!out.planning.solved) return out;
  Plan plan = buildPlan(planner.primitives(), out.planning, q.scene);
  // The stitch's planning time: choosing the holder, the regrasp, making the drive.
  const auto t0 = std::chrono::steady_clock::now();
  appendDrive(plan, planner.primitives(), *drive_, goal_.held);
  choice_->drive_time_s = secondsSince(t0);
  plan.planning_time_s += choice_->choice_time_s + choice_->drive_time_s;
  out.plan = std::move(plan);
  return out;
}

HybridState StitchRun::end(const Plan& plan) const {
  if (own_end_) return *own_end_;
  // Whoever the plan drives with (the checks say whether the problem allows it): the goal's
  // pose is the drive's end either way.
  return HybridState{drive_->needleAt(drive_->psiEnd()), driverOf(plan)};
}

void StitchRun::checkPlan(const World& world, const Plan& plan, PlanFaults& fail) const {
  const PlanTargetTolerances tol;
  const long in_tissue = std::count_if(plan.motions.begin(), plan.motions.end(),
                                       [](const Motion& x) { return x.inTissue(); });
  if (in_tissue > 1)
    fail("stitch", "the plan has " + std::to_string(in_tissue) +
                       " motions in the tissue; a stitch has one, its drive");
  const Motion& m = plan.motions.back();
  if (m.type != Motion::Type::kDrive) {
    fail("stitch",
         std::string("the plan does not drive the problem's stitch: its last motion is a ") +
             m.typeName() + ", not a drive");
    return;
  }
  if (!sameStitch(m.stitch, spec_, tol.stitch_m)) {
    fail("stitch",
         "the plan's drive is not the problem's stitch (its entry, exit or normal differ)");
    return;
  }
  if ((arm_limit_ != 0 && m.held.arm != arm_limit_) ||
      (grasp_limit_ >= 0 && m.held.grasp != grasp_limit_))
    fail("stitch", "the drive's holder, " + holderName(m.held) + ", is not one the problem allows");
  std::unique_ptr<NeedleDrive> d;
  try {
    d = std::make_unique<NeedleDrive>(spec_, kNeedleRadius);
  } catch (const std::invalid_argument& e) {
    fail("stitch", std::string("the stitch is not one the needle can make: ") + e.what());
    return;
  }
  if (world.grasps.contains(m.held.grasp) && !d->usable(world.grasps[m.held.grasp].params.arc))
    fail("stitch", "the drive's grasp would put its jaws in the tissue");
  const std::string from =
                        offState(world, m.trajectory.front(),
                                 HybridState{d->needleAt(d->psiStart()), m.held}, tol.m, tol.rad),
                    to = offState(world, m.trajectory.back(),
                                  HybridState{d->needleAt(d->psiEnd()), m.held}, tol.m, tol.rad);
  if (!from.empty())
    fail("stitch", "the drive does not start at the stitch's pre-drive pose: " + from);
  if (!to.empty())
    fail("stitch", "the drive does not reach its end (the tip 0.5 rad past the exit): " + to);
}

void StitchRun::report(const RunOutcome& outcome, Report& r) const {
  if (!choice_) return;
  StitchReport s;
  s.chosen = HolderRank::of(choice_->chosen());
  s.candidates_feasible = choice_->feasible();
  for (int i = 0; i < std::min(5, s.candidates_feasible); ++i)
    s.ranking.push_back(HolderRank::of(choice_->ranking[static_cast<size_t>(i)]));
  s.choice_time_s = choice_->choice_time_s;
  s.drive_time_s = choice_->drive_time_s;
  const std::vector<DriveMeasure> m = measured();
  if (outcome.verdict && !m.empty()) {
    s.entry_error_mm = m.front().entry_error_mm;
    s.exit_error_mm = m.front().exit_error_mm;
    s.max_off_circle_mm = m.front().max_off_circle_mm;
  }
  r.sections.emplace_back("stitch", StitchReport::fields().write(s));
}

void StitchRun::describe(const RunOutcome& outcome, std::ostream& out) const {
  if (!choice_) return;
  const DriveCandidate& c = choice_->chosen();
  out << "stitch: " << holderName(c.held) << " drives it (drive margin " << c.margin << "; "
      << choice_->feasible() << " of the holders allowed can)\n";
  const std::vector<DriveMeasure> m = measured();
  if (!outcome.verdict || m.empty()) return;
  out << "stitch as executed: tip " << m.front().entry_error_mm << " mm from the entry, "
      << m.front().exit_error_mm << " mm from the exit; needle at most "
      << m.front().max_off_circle_mm << " mm off its circle in the tissue\n";
}

namespace {

class StitchTask : public Task {
 public:
  StitchTask() : Task("stitch", sutureScenePath, stitchTrials, stitchBench) {}
  std::unique_ptr<TaskRun> prepare(const TaskContext& c, const Problem& p) const override {
    return std::make_unique<StitchRun>(c, p, true);
  }
  std::unique_ptr<TaskRun> forPlan(const TaskContext& c, const Problem& p,
                                   const Plan& plan) const override {
    auto run = std::make_unique<StitchRun>(c, p, false);
    run->ownDriver(plan);
    return run;
  }
  // A plan of one drive at its end and no throws.
  std::unique_ptr<TaskRun> ownPlan(const TaskContext&, const Plan& plan) const override {
    if (plan.waypoints.empty() || plan.motions.empty()) return nullptr;
    for (const Motion& m : plan.motions)
      if (m.throw_number > 0) return nullptr;
    if (plan.motions.back().type != Motion::Type::kDrive) return nullptr;
    return std::make_unique<StitchRun>(plan);
  }
};

}  // namespace

const Task& stitchTask() {
  static const StitchTask task;
  return task;
}

}  // namespace nr
