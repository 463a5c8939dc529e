// The running suture under a grasp-error model: what the closed loop may do with a belief at each
// stage of a throw (tasks/suture/suture_task.h, SutureRun::accepts and SutureRun::rest).
#include <cmath>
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

// The throw's track turned rigidly through where the needle is believed to be now, at angle `psi`
// of its turn: the needle in the tissue turns with it as it is.
NeedleDrive throughNeedle(const NeedleDrive& track, const Pose& needle, double psi) {
  return NeedleDrive(track.stitch(), track.radius(), track.psiOut(),
                     track.offset() * track.needleAt(psi).inverse() * needle);
}

// The first of t's re-grips after `psi` (a part's start: the one there is made).
size_t regripAfter(const ThrowPlan& t, double psi) {
  size_t next = 0;
  while (next < t.regrips.size() && t.regrips[next].psi <= psi) ++next;
  return next;
}

// Who t has pulling the part before re-grip `next`, and where that part ends.
HeldBy plannedHolder(const ThrowPlan& t, size_t next) {
  return next == 0 ? t.puller : t.regrips[next - 1].to;
}
double partEnd(const ThrowPlan& t, size_t next) {
  return next < t.regrips.size() ? t.regrips[next].psi : t.drive->psiPull();
}

// Where along its turn the needle changes hands at `p`, a change of hands in the tissue: where
// the plan in force starts the pull's part after it (psi_end for a whole pull).
double psiAtChange(const LoopPoint& p, const NeedleDrive& track) {
  if (p.plan)
    for (const Motion& n : p.plan->motions)
      if (&n > p.motion && n.type == Motion::Type::kPull &&
          n.throw_number == p.motion->throw_number)
        return std::isnan(n.psi_from) ? track.psiEnd() : n.psi_from;
  return track.psiEnd();
}

// The seed of a change of hands' free paths when they must be planned: one for the check and
// the rest made after it, so that what is accepted is what is made.
constexpr unsigned kRouteSeed = 1;

// Whether `holder` can pull the needle on `here` from psi_from to psi_to in `world`: the whole
// pull judged as the choice judges it, a part made and checked.
bool pullPartMade(const World& world, const MotionResolution& res, const NeedleDrive& here,
                  const HeldBy& holder, double psi_from, double psi_to) {
  const DriveChecker checker(world, res);
  if (psi_from == here.psiEnd() && psi_to == here.psiPull())
    return checker.checkPull(here, holder).feasible;
  std::vector<WorldSample> samples;
  if (checker.primitives().pullPart(here, holder, psi_from, psi_to, &samples) !=
      MotionFailure::kNone)
    return false;
  SceneQuery query(world.scene);
  return checkMotion(world, query, samples).ok;
}

// Whether `holder` can hand the needle on at t's re-grip `r` as t does (a re-grip of its own arm,
// or a handoff in the tissue to the other), the needle on `here`; `*r`'s free paths replanned for
// `holder` when it can.
bool changeMade(const World& world, const MotionResolution& res, const NeedleDrive& here,
                const HeldBy& holder, unsigned seed, PullRegrip* r) {
  ThrowChooser chooser(world, res);
  const Pose at = here.needleAt(r->psi);
  if (r->to.arm == holder.arm)
    return chooser.regripClear(here, at, holder.arm, holder.grasp, r->to.grasp, seed, &r->route);
  return chooser.handoffInTissue(here, at, holder, r->to, seed, &r->handoff);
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
  const Motion::Type type = p.motion->type;
  if (s.throw_index >= throw_plans_.size() ||
      (type != Motion::Type::kTipHandoff && type != Motion::Type::kRegrip &&
       type != Motion::Type::kPull))
    return s;
  const ThrowPlan& t = throw_plans_[s.throw_index];
  if (type == Motion::Type::kPull || !t.drive) {
    s.kind = Stage::kInTissue;
    return s;
  }
  s.psi = psiAtChange(p, *t.drive);
  s.next = regripAfter(t, s.psi);
  s.kind = b.held.arm == plannedHolder(t, s.next).arm ? Stage::kPull : Stage::kTipAgain;
  return s;
}

bool SutureRun::accepts(const World& world, const HybridState& b, const LoopPoint& p) const {
  const Stage s = stageOf(p, b);
  if (s.throw_index >= throw_plans_.size() || !throw_plans_[s.throw_index].drive) return false;
  const ThrowPlan& t = throw_plans_[s.throw_index];
  const NeedleDrive& track = *t.drive;
  switch (s.kind) {
    case Stage::kRegrasp: {
      ThrowPlan made = t;
      return DriveChecker(world, resolution_).check(track, b.held).feasible &&
             tipTaken(world, resolution_, track, &made, b.held);
    }
    case Stage::kPull: {
      // Its part of the pull from where the needle is seen, and the change of hands after it.
      const NeedleDrive here = throughNeedle(track, b.needle, s.psi);
      if (!pullPartMade(world, resolution_, here, b.held, s.psi, partEnd(t, s.next))) return false;
      if (s.next == t.regrips.size()) return true;
      PullRegrip change = t.regrips[s.next];
      return changeMade(world, resolution_, here, b.held, kRouteSeed, &change);
    }
    case Stage::kInTissue:
      return true;  // nothing is corrected within a pull's part: the plan goes on
    case Stage::kTipAgain:
      return false;
  }
  return false;
}

RestResult SutureRun::rest(const RestRequest& q, Plan& rest) const {
  const Stage s = stageOf(q.point, q.from);
  if (s.throw_index >= throw_plans_.size() || !throw_plans_[s.throw_index].drive ||
      s.kind == Stage::kInTissue)
    return RestResult{};
  if (q.keep && !accepts(q.world, q.from, q.point)) return RestResult{};
  try {
    return restOfThrow(q, s, rest);
  } catch (const std::runtime_error& e) {
    return failed(std::string("a motion of the rest cannot be made: ") + e.what(), 0);
  }
}

std::string SutureRun::pullOn(const RestRequest& q, const Stage& s, Plan& rest) const {
  ThrowPlan t = throw_plans_[s.throw_index];
  const NeedleDrive here = throughNeedle(*t.drive, q.from.needle, s.psi);
  const MotionPrimitives& mp = q.planner.primitives();
  const HeldBy planned = plannedHolder(t, s.next);
  HeldBy holder = q.from.held;
  if (s.kind == Stage::kTipAgain) {
    // The giver holds on: the change of hands at psi again, at the needle as it is seen now.
    if (s.next == 0) {
      const std::optional<HandoffRoute> route = tipRoute(q.world, resolution_, here, t, holder);
      if (!route) return "no tip handoff again from " + holderName(holder);
      appendTipHandoff(rest, mp, here, holder, planned, *route);
    } else {
      HandoffRoute route;
      if (!ThrowChooser(q.world, resolution_)
               .handoffInTissue(here, q.from.needle, holder, planned, q.seed, &route))
        return "no handoff in the tissue again from " + holderName(holder);
      appendTipHandoffAt(rest, mp, here, q.from.needle, holder, planned, route);
    }
    holder = planned;
  } else if (!q.keep) {
    // The believed grasp cannot make its part: the arm lets go, the tissue holding, and takes the
    // needle again as planned, where it is seen.
    std::vector<Joints> route;
    if (!ThrowChooser(q.world, resolution_)
             .regripClear(here, q.from.needle, holder.arm, holder.grasp, planned.grasp, q.seed,
                          &route))
      return "no re-grip from the believed " + holderName(holder) + " to " + holderName(planned);
    appendRegrip(rest, mp, here, q.from.needle, holder, planned, route);
    holder = planned;
  } else if (s.next < t.regrips.size() &&
             !changeMade(q.world, resolution_, here, holder, kRouteSeed, &t.regrips[s.next])) {
    return "the believed " + holderName(holder) + " cannot hand the needle on as planned";
  }
  SuturePlanner::appendPullFrom(rest, mp, here, t, holder, s.psi, s.next);
  return "";
}

RestResult SutureRun::restOfThrow(const RestRequest& q, const Stage& s, Plan& rest) const {
  ThrowPlan t = throw_plans_[s.throw_index];
  const int number = static_cast<int>(s.throw_index) + 1;
  const size_t first = rest.motions.size();
  RestResult r;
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
  } else {
    // From where the needle is believed to be in the tissue.
    if (rest.waypoints.empty()) rest.waypoints.push_back(q.from);
    const std::string why = pullOn(q, s, rest);
    if (!why.empty()) return failed(why, 0);
  }
  SuturePlanner::numberThrow(rest, first, number);
  int solves = r.solves;
  const bool all = SuturePlanner(q.planner).appendThrows(
      rest, rest.waypoints.back(), throw_plans_, s.throw_index + 1, q.time_limit_s,
      derivedSeed(q.seed, static_cast<unsigned>(number)), q.stop, nullptr, &solves);
  if (!all) return failed("no plan for the throws after throw " + std::to_string(number), solves);
  r.status = RestStatus::kMade;
  r.solves = solves;
  return r;
}

}  // namespace nr
