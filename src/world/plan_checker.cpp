#include "world/plan_checker.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "world/motion_check.h"

namespace nr {

namespace {

constexpr double kRadToDeg = 57.295779513082320876;
// A motion's first sample repeats the last one's before it: the planner writes the same joints.
constexpr double kSameSample = 1e-9;

using Fail = std::function<void(const std::string& kind, const std::string& sentence)>;

std::string distance(const Pose& a, const Pose& b) {
  std::ostringstream s;
  s.precision(3);
  s << translationDistance(a, b) * 1000 << " mm / " << rotationDistance(a, b) * kRadToDeg << " deg";
  return s.str();
}

// How sample s stands against a hybrid state: "" when `want`'s holder holds the needle there
// within (m, rad) of its pose, else what differs.
std::string offState(const World& world, const TrajectorySample& s, const HybridState& want,
                     double m, double rad) {
  const HeldBy& h = want.held;
  if (h.arm < 1 || h.arm > 2 || s.graspOf(h.arm) != h.grasp)
    return holderName(h) + " does not hold the needle there";
  const Pose at = world.needleFromJoints(h.arm, s.joints(h.arm), h.grasp);
  if (translationDistance(at, want.needle) > m || rotationDistance(at, want.needle) > rad)
    return "the needle is " + distance(at, want.needle) + " from it";
  return "";
}

// What differs between two samples that must be one ("" when none does).
std::string sampleDifference(const TrajectorySample& a, const TrajectorySample& b) {
  std::ostringstream s;
  s.precision(3);
  for (int arm = 0; arm < 2; ++arm) {
    for (int j = 0; j < 6; ++j)
      if (std::abs(a.q[arm][j] - b.q[arm][j]) > kSameSample) {
        s << "PSM" << arm + 1 << " " << PsmKinematics::jointName(j) << " jumps by "
          << std::abs(a.q[arm][j] - b.q[arm][j]);
        return s.str();
      }
    if (std::abs(a.jaw[arm] - b.jaw[arm]) > kSameSample || a.grasp[arm] != b.grasp[arm])
      return "PSM" + std::to_string(arm + 1) + "'s jaw or grasp changes";
  }
  return "";
}

bool joinsItsHolders(const Motion& m, const HeldBy& a, const HeldBy& b) {
  if (m.isHandoff()) return m.giver == a && m.receiver == b;
  return m.held == a && m.held == b;
}

// The motions form one chain through the waypoints, each starting where the one before ended.
void checkChain(const World& world, const Plan& plan, const Fail& fail) {
  const std::vector<Motion>& ms = plan.motions;
  const size_t nw = plan.waypoints.size();
  for (size_t i = 0; i < ms.size(); ++i) {
    const Motion& m = ms[i];
    const std::string name = "motion " + std::to_string(i);
    if (m.trajectory.empty()) {
      fail("empty", name + " has no samples");
      return;
    }
    const int from = i == 0 ? 0 : ms[i - 1].to;
    if (m.from != from || m.to != from + 1 || static_cast<size_t>(m.to) >= nw) {
      fail("chain", name + " goes from waypoint " + std::to_string(m.from) + " to " +
                        std::to_string(m.to) + "; it must go from waypoint " +
                        std::to_string(from) + " to " + std::to_string(from + 1));
      return;
    }
    const HybridState& a = plan.waypoints[static_cast<size_t>(m.from)];
    const HybridState& b = plan.waypoints[static_cast<size_t>(m.to)];
    if (!joinsItsHolders(m, a.held, b.held))
      fail("kind", name + " (a " + m.typeName() + ") does not join its waypoints' holders, " +
                       holderName(a.held) + " and " + holderName(b.held));
    const std::string first = offState(world, m.trajectory.front(), a, World::kAgreeM,
                                       World::kAgreeRad),
                      last =
                          offState(world, m.trajectory.back(), b, World::kAgreeM, World::kAgreeRad);
    if (!first.empty())
      fail("waypoint",
           name + " does not start at waypoint " + std::to_string(m.from) + ": " + first);
    if (!last.empty())
      fail("waypoint", name + " does not end at waypoint " + std::to_string(m.to) + ": " + last);
    if (i == 0) continue;
    const std::string jump = sampleDifference(ms[i - 1].trajectory.back(), m.trajectory.front());
    if (!jump.empty())
      fail("continuity",
           name + " does not start where motion " + std::to_string(i - 1) + " ended: " + jump);
  }
  if (!ms.empty() && static_cast<size_t>(ms.back().to) + 1 != nw)
    fail("chain", "the last motion ends at waypoint " + std::to_string(ms.back().to) +
                      ", not at the last waypoint (" + std::to_string(nw - 1) + ")");
}

}  // namespace

WorldSample worldSampleOf(const World& world, const TrajectorySample& s) {
  WorldSample w;
  static_cast<ArmsState&>(w) = s;
  const int h = s.holder();
  if (h != 0 && world.grasps.contains(s.graspOf(h)))
    w.needle = world.needleFromJoints(h, s.joints(h), s.graspOf(h));
  return w;
}

namespace {

// The re-check of one plan's samples, one after another, keeping what the one before found.
class SampleRecheck {
 public:
  SampleRecheck(const World& world, const PlanCheckTolerances& tol, const Fail& fail)
      : world_(world), query_(world.queries.local()), tol_(tol), fail_(fail) {}
  // Every sample of the plan as an instant of the world, a drive's held to its circle (and
  // allowed in the tissue pad along it).
  void gather(const Plan& plan);
  // The stretches next to the plan's ends (a problem's start and goal may lie inside the
  // clearance) by their own rule; afterwards only samples lo_ .. hi_ are checked densely.
  void endStretches();
  void check(const Plan& plan, long* samples);

 private:
  static std::string kindOf(Fault f) { return "fault " + std::to_string(static_cast<int>(f)); }
  bool jumps(const TrajectorySample& prev, const TrajectorySample& s, const std::string& at) const;
  void checkOne(size_t g, const std::string& at, bool step_from_prev);
  const World& world_;
  SceneQuery& query_;
  const PlanCheckTolerances& tol_;
  const Fail& fail_;
  std::vector<WorldSample> all_;
  std::vector<std::unique_ptr<NeedleDrive>> drives_;
  size_t lo_ = 0, hi_ = 0;
  bool prev_ok_ = false;  // the sample before was checked (not in a stretch) and valid
  PartDistances prev_distances_, distances_;
};

void SampleRecheck::gather(const Plan& plan) {
  for (size_t mi = 0; mi < plan.motions.size(); ++mi) {
    const Motion& m = plan.motions[mi];
    const NeedleDrive* drive = nullptr;
    if (m.inTissue()) {
      try {
        drives_.push_back(std::make_unique<NeedleDrive>(m.stitch, kNeedleRadius, m.psi_out));
        drive = drives_.back().get();
      } catch (const std::invalid_argument& e) {
        fail_("drive",
              "motion " + std::to_string(mi) + " is not a drive the needle can make: " + e.what());
      }
    }
    for (const TrajectorySample& s : m.trajectory) {
      all_.push_back(worldSampleOf(world_, s));
      all_.back().drive = drive;
      all_.back().lifting = drive && m.type == Motion::Type::kPull;
    }
  }
}

void SampleRecheck::endStretches() {
  if (all_.empty()) return;
  lo_ = 0;
  hi_ = all_.size() - 1;
  for (const bool from_last : {false, true}) {
    size_t clear = 0;
    const MotionCheck end = checkEndStretch(world_, query_, all_, from_last, &clear, true);
    if (!end.ok) {
      fail_(kindOf(end.why.fault), std::string("next to the ") + (from_last ? "goal" : "start") +
                                       ", sample " + std::to_string(end.step) + ": " +
                                       end.why.describe());
      continue;
    }
    (from_last ? hi_ : lo_) = clear;
  }
}

bool SampleRecheck::jumps(const TrajectorySample& prev, const TrajectorySample& s,
                          const std::string& at) const {
  bool jumped = false;
  for (int a : kArmNumbers) {
    for (int j = 0; j < 6; ++j) {
      const double step = std::abs(s.joints(a)[j] - prev.joints(a)[j]);
      if (step > (j == 2 ? tol_.max_insertion_step_m : tol_.max_joint_step_rad)) {
        jumped = true;
        fail_("jump", at + ": PSM" + std::to_string(a) + " joint " + PsmKinematics::jointName(j) +
                          " jumps by " + std::to_string(step));
      }
    }
    if (std::abs(s.jawOf(a) - prev.jawOf(a)) > tol_.max_jaw_step) {
      jumped = true;
      fail_("jump", at + ": PSM" + std::to_string(a) + " jaw jumps");
    }
  }
  if (s.t < prev.t) fail_("time", at + ": time goes backwards");
  return jumped;
}

void SampleRecheck::checkOne(size_t g, const std::string& at, bool step_from_prev) {
  const WorldSample& w = all_[g];
  if (g < lo_ || g > hi_) {
    // Checked as part of an end's stretch, the steps to its neighbours too.
    prev_ok_ = false;
    return;
  }
  const SampleCheck c =
      world_.check(query_, w, true, SceneModel::kPlanningClearance, /*distances=*/true);
  if (!c.ok()) {
    fail_(kindOf(c.fault), at + ": " + c.describe());
  } else {
    partDistances(query_, &distances_);
    if (step_from_prev && prev_ok_) {
      // The inside of the step from the previous sample (both ends valid).
      const MotionCheck inside =
          checkStep(world_, query_, all_[g - 1], w, prev_distances_, distances_, true);
      if (!inside.ok)
        fail_(kindOf(inside.why.fault),
              at + ", inside the step from the sample before: " + inside.why.describe());
    }
    prev_distances_.swap(distances_);
  }
  prev_ok_ = c.ok();
}

void SampleRecheck::check(const Plan& plan, long* samples) {
  size_t index = 0;
  const TrajectorySample* prev = nullptr;
  for (size_t mi = 0; mi < plan.motions.size(); ++mi)
    for (const TrajectorySample& s : plan.motions[mi].trajectory) {
      ++*samples;
      std::ostringstream at;
      at << "motion " << mi << " at t = " << s.t << " s";
      const bool jumped = prev && jumps(*prev, s, at.str());
      checkOne(index++, at.str(), prev && !jumped);
      prev = &s;
    }
}

}  // namespace

PlanCheck checkPlan(const World& world, const Plan& plan, const PlanCheckTolerances& tol) {
  PlanCheck r;
  std::set<std::string> kinds;
  const Fail fail = [&](const std::string& kind, const std::string& sentence) {
    r.ok = false;
    if (kinds.insert(kind).second) r.failures.push_back(sentence);
  };
  const long queries0 = world.queries.local().queries();
  SampleRecheck recheck(world, tol, fail);
  recheck.gather(plan);
  recheck.endStretches();
  recheck.check(plan, &r.samples);
  if (plan.motions.empty() && plan.waypoints.size() > 1) fail("empty", "the plan has no motions");
  checkChain(world, plan, fail);
  r.queries = world.queries.local().queries() - queries0;
  return r;
}

namespace {

bool sameStitch(const StitchSpec& a, const StitchSpec& b, double tol) {
  return (a.entry - b.entry).norm() <= tol && (a.exit - b.exit).norm() <= tol &&
         (a.normal.normalized() - b.normal.normalized()).norm() <= tol;
}

// The plan's last motion drives the target's stitch, whole, with a holder the problem allows.
void checkStitch(const World& world, const Plan& plan, const PlanTarget& target,
                 const PlanTargetTolerances& tol, const Fail& fail) {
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
  if (!sameStitch(m.stitch, *target.stitch, tol.stitch_m)) {
    fail("stitch",
         "the plan's drive is not the problem's stitch (its entry, exit or normal differ)");
    return;
  }
  if ((target.stitch_arm != 0 && m.held.arm != target.stitch_arm) ||
      (target.stitch_grasp >= 0 && m.held.grasp != target.stitch_grasp))
    fail("stitch", "the drive's holder, " + holderName(m.held) + ", is not one the problem allows");
  std::unique_ptr<NeedleDrive> d;
  try {
    d = std::make_unique<NeedleDrive>(*target.stitch, kNeedleRadius);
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

bool allows(int arm, int grasp, const HeldBy& h) {
  return (arm == 0 || h.arm == arm) && (grasp < 0 || h.grasp == grasp);
}

// What is wrong with a throw's drive, tip handoff and pull against its goal ("" when nothing).
std::string throwFault(const World& world, const Motion& drive, const Motion& tip,
                       const Motion& pull, const ThrowGoal& goal, const PlanTargetTolerances& tol) {
  for (const Motion* m : {&drive, &tip, &pull})
    if (!sameStitch(m->stitch, goal.spec, tol.stitch_m) || m->psi_out != drive.psi_out)
      return std::string("its ") + m->typeName() + " is not for the throw's stitch";
  if (!allows(goal.driver_arm, goal.driver_grasp, drive.held))
    return "its driver, " + holderName(drive.held) + ", is not one the throw allows";
  if (!allows(goal.puller_arm, goal.puller_grasp, pull.held))
    return "its puller, " + holderName(pull.held) + ", is not one the throw allows";
  if (!(tip.giver == drive.held && tip.receiver == pull.held))
    return "its tip handoff is not from the driver to the puller";
  const NeedleDrive d(goal.spec, kNeedleRadius, drive.psi_out);
  if (!d.usable(world.grasps[drive.held.grasp].params.arc) ||
      !d.usableTip(world.grasps[pull.held.grasp].params.arc))
    return "a grasp of it would put its jaws in the tissue";
  const std::pair<const TrajectorySample*, HybridState> ends[] = {
      {&drive.trajectory.front(), {d.needleAt(d.psiStart()), drive.held}},
      {&drive.trajectory.back(), {d.needleAt(d.psiEnd()), drive.held}},
      {&tip.trajectory.back(), {d.needleAt(d.psiEnd()), pull.held}},
      {&pull.trajectory.back(), {d.pulledPose(), pull.held}}};
  const char* what[] = {"its drive does not start at the pre-drive pose",
                        "its drive does not reach its end", "its tip handoff moves the needle",
                        "its pull does not take the needle out of the tissue"};
  for (size_t i = 0; i < 4; ++i) {
    const std::string off = offState(world, *ends[i].first, ends[i].second, tol.m, tol.rad);
    if (!off.empty()) return std::string(what[i]) + ": " + off;
  }
  return "";
}

// The plan makes every throw of the suture, in order, and nothing else in the tissue: its
// motions in the tissue are throw 1's drive, tip handoff and pull, then throw 2's, and so on,
// and the throw numbers its motions carry never go down.
void checkSuture(const World& world, const Plan& plan, const PlanTarget& target,
                 const PlanTargetTolerances& tol, const Fail& fail) {
  std::vector<const Motion*> tissue;
  int number = 0;
  for (const Motion& m : plan.motions) {
    if (m.throw_number < number)
      fail("suture", "the plan's throws are out of order (a motion of throw " +
                         std::to_string(m.throw_number) + " after throw " + std::to_string(number) +
                         "'s)");
    number = std::max(number, m.throw_number);
    if (m.inTissue()) tissue.push_back(&m);
  }
  const size_t k = target.suture.size();
  if (tissue.size() != 3 * k) {
    fail("suture",
         "the plan's motions in the tissue are not one drive, tip handoff and pull for "
         "each of the suture's " +
             std::to_string(k) + " throws");
    return;
  }
  const Motion::Type kinds[3] = {Motion::Type::kDrive, Motion::Type::kTipHandoff,
                                 Motion::Type::kPull};
  for (size_t i = 0; i < k; ++i) {
    const std::string name = "the plan's throw " + std::to_string(i + 1);
    bool whole = true;
    for (size_t j = 0; j < 3; ++j)
      whole = whole && tissue[3 * i + j]->type == kinds[j] &&
              tissue[3 * i + j]->throw_number == static_cast<int>(i) + 1;
    if (!whole) {
      fail("suture", name + " is not a drive, a tip handoff and a pull, in that order");
      continue;
    }
    const std::string why = throwFault(world, *tissue[3 * i], *tissue[3 * i + 1],
                                       *tissue[3 * i + 2], target.suture[i], tol);
    if (!why.empty()) fail("suture", name + ": " + why);
  }
}

}  // namespace

PlanCheck checkPlanTarget(const World& world, const Plan& plan, const PlanTarget& target,
                          const PlanTargetTolerances& tol) {
  PlanCheck r;
  std::set<std::string> kinds;
  const Fail fail = [&](const std::string& kind, const std::string& sentence) {
    r.ok = false;
    if (kinds.insert(kind).second) r.failures.push_back(sentence);
  };
  if (plan.motions.empty() || plan.motions.front().trajectory.empty() ||
      plan.motions.back().trajectory.empty()) {
    fail("empty", "the plan has no motions: it reaches nothing");
    return r;
  }
  const TrajectorySample& first = plan.motions.front().trajectory.front();
  const TrajectorySample& last = plan.motions.back().trajectory.back();
  if (target.start) {
    const std::string off = offState(world, first, *target.start, tol.m, tol.rad);
    if (!off.empty())
      fail("start", "the plan does not start at the problem's start (" +
                        holderName(target.start->held) + "): " + off);
  }
  if (target.goal) {
    const std::string off = offState(world, last, *target.goal, tol.m, tol.rad);
    if (!off.empty())
      fail("goal",
           "the plan does not end at the goal (" + holderName(target.goal->held) + "): " + off);
  }
  bool in_tissue = false;
  for (const Motion& m : plan.motions) in_tissue |= m.inTissue();
  if (target.stitch)
    checkStitch(world, plan, target, tol, fail);
  else if (!target.suture.empty())
    checkSuture(world, plan, target, tol, fail);
  else if (in_tissue)
    fail("stitch", "the plan drives a stitch, but the problem asks for none");
  return r;
}

}  // namespace nr
