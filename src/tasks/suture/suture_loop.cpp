// The running suture under a grasp-error model: what the closed loop may do with a belief at each
// stage of a throw (tasks/suture/suture_task.h, SutureRun::accepts and SutureRun::rest).
#include <memory>
#include <optional>
#include <stdexcept>

#include "core/seeds.h"
#include "motion/drive_check.h"
#include "motion/motion_check.h"
#include "planning/plan_builder.h"
#include "tasks/suture/suture_task.h"

namespace nr {

namespace {

// The throw's track turned rigidly through where the needle is believed to be now, at the end of
// its drive: the needle in the tissue turns with it as it is.
NeedleDrive throughNeedle(const NeedleDrive& track, const Pose& needle) {
  return NeedleDrive(track.stitch(), track.radius(), track.psiOut(),
                     track.needleAt(track.psiEnd()).inverse() * needle);
}

// The tip handoff from `driver` (a believed grasp: its joints are not the planned driver's) to
// the throw's puller where `track` ends: along the throw's route when that still makes one,
// else along a route planned for it; none when no way is found.
std::optional<HandoffRoute> tipRoute(const World& world, const MotionResolution& res,
                                     const NeedleDrive& track, const ThrowPlan& t,
                                     const HeldBy& driver) {
  std::vector<WorldSample> samples;
  const MotionPrimitives mp(world, res);
  if (mp.handoff(track.needleAt(track.psiEnd()), driver, t.puller, &samples, t.route, nullptr,
                 &track) == MotionFailure::kNone &&
      [&] {
        SceneQuery query(world.scene);
        return checkMotion(world, query, samples).ok;
      }())
    return t.route;
  ThrowChooser chooser(world, res);
  HandoffRoute route;
  std::string why;
  if (chooser.tipHandoff(track, driver, t.puller, 1, &route, &why)) return route;
  return std::nullopt;
}

// Whether `driver` (a believed grasp) can hand the tip on as throw `t` does: a tip handoff to its
// puller, or a re-grip of its own arm where the throw takes the tip so; `t`'s route for it is
// set when it can.
bool tipTaken(const World& world, const MotionResolution& res, const NeedleDrive& track,
              ThrowPlan* t, const HeldBy& driver) {
  if (driver.arm != t->puller.arm) {
    const std::optional<HandoffRoute> route = tipRoute(world, res, track, *t, driver);
    if (route) t->route = *route;
    return route.has_value();
  }
  ThrowChooser chooser(world, res);
  return chooser.regripClear(track, track.needleAt(track.psiEnd()), driver.arm, driver.grasp,
                             t->puller.grasp, 1, &t->tip_route);
}

RestResult failed(const std::string& why, int solves) {
  RestResult r;
  r.status = RestStatus::kFailed;
  r.why = why;
  r.solves = solves;
  return r;
}

}  // namespace

SutureRun::Stage SutureRun::stageOf(const LoopPoint& p, const HybridState& b) const {
  Stage s;
  if (!p.motion) return s;
  s.throw_index = static_cast<size_t>(std::max(1, p.motion->throw_number) - 1);
  const bool hands =
      p.motion->type == Motion::Type::kTipHandoff || p.motion->type == Motion::Type::kRegrip;
  if (!hands || s.throw_index >= throw_plans_.size()) return s;
  const ThrowPlan& t = throw_plans_[s.throw_index];
  if (!t.regrips.empty() || t.driver.arm == t.puller.arm) {
    s.kind = Stage::kInTissue;
    return s;
  }
  s.kind = b.held.arm == t.puller.arm ? Stage::kPull : Stage::kTipAgain;
  return s;
}

bool SutureRun::accepts(const World& world, const HybridState& b, const LoopPoint& p) const {
  const Stage s = stageOf(p, b);
  if (s.throw_index >= throw_plans_.size() || !throw_plans_[s.throw_index].drive) return false;
  const NeedleDrive& track = *throw_plans_[s.throw_index].drive;
  const DriveChecker checker(world, resolution_);
  switch (s.kind) {
    case Stage::kRegrasp: {
      ThrowPlan t = throw_plans_[s.throw_index];
      return checker.check(track, b.held).feasible &&
             tipTaken(world, resolution_, track, &t, b.held);
    }
    case Stage::kPull:
      return checker.checkPull(throughNeedle(track, b.needle), b.held).feasible;
    case Stage::kInTissue:
      return true;  // nothing is corrected there: the plan goes on, no correction spent
    case Stage::kTipAgain:
      return false;
  }
  return false;
}

RestResult SutureRun::rest(const RestRequest& q, Plan& rest) const {
  const Stage s = stageOf(q.point, q.from);
  if (s.throw_index >= throw_plans_.size() || !throw_plans_[s.throw_index].drive)
    return RestResult{};
  // In the tissue nothing is corrected: the needle cannot be regrasped there.
  if ((s.kind == Stage::kPull && !q.keep) || s.kind == Stage::kInTissue) return RestResult{};
  if (q.keep && !accepts(q.world, q.from, q.point)) return RestResult{};
  try {
    return restOfThrow(q, s, rest);
  } catch (const std::runtime_error& e) {
    return failed(std::string("a motion of the rest cannot be made: ") + e.what(), 0);
  }
}

RestResult SutureRun::restOfThrow(const RestRequest& q, const Stage& s, Plan& rest) const {
  const MotionPrimitives& mp = q.planner.primitives();
  ThrowPlan t = throw_plans_[s.throw_index];
  const int number = static_cast<int>(s.throw_index) + 1;
  const size_t first = rest.motions.size();
  RestResult r;
  HybridState pulled;
  if (s.kind == Stage::kRegrasp) {
    // Into the pre-drive state, by the throw's driver or with the believed grasp, whose drive is
    // then made for it.
    if (q.keep) {
      if (!tipTaken(q.world, resolution_, *t.drive, &t, q.from.held))
        return failed("no tip handoff from the believed driver " + holderName(q.from.held), 0);
      t.driver = q.from.held;
    }
    r = appendRegraspLeg(q, q.from, t.preDrive(), rest);
    if (r.status != RestStatus::kMade) return r;
    ThrowPlanning times;
    SuturePlanner(q.planner).appendThrowMotions(rest, t, &times);
    pulled = t.pulled();
  } else {
    // From where the needle is believed to be in the tissue: the pull from the believed tip
    // grasp, or the tip taken again at the driver's needle as it is seen now.
    const NeedleDrive here = throughNeedle(*t.drive, q.from.needle);
    if (rest.waypoints.empty()) rest.waypoints.push_back(q.from);
    const HeldBy puller = s.kind == Stage::kPull ? q.from.held : t.puller;
    if (s.kind == Stage::kTipAgain) {
      const std::optional<HandoffRoute> route =
          tipRoute(q.world, resolution_, here, t, q.from.held);
      if (!route) return failed("no tip handoff again from " + holderName(q.from.held), 0);
      appendTipHandoff(rest, mp, here, q.from.held, puller, *route);
    }
    appendPull(rest, mp, here, puller);
    pulled = HybridState{here.pulledPose(), puller};
  }
  SuturePlanner::numberThrow(rest, first, number);
  int solves = r.solves;
  const bool all = SuturePlanner(q.planner).appendThrows(
      rest, pulled, throw_plans_, s.throw_index + 1, q.time_limit_s,
      derivedSeed(q.seed, static_cast<unsigned>(number)), q.stop, nullptr, &solves);
  if (!all) return failed("no plan for the throws after throw " + std::to_string(number), solves);
  r.status = RestStatus::kMade;
  r.solves = solves;
  return r;
}

}  // namespace nr
