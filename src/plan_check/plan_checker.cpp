#include "plan_check/plan_checker.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "motion/motion_check.h"

namespace nr {

namespace {

// A motion's first sample repeats the last one's before it: the planner writes the same joints.
constexpr double kSameSample = 1e-9;

using Fail = std::function<void(const std::string& kind, const std::string& sentence)>;

std::string distance(const Pose& a, const Pose& b) {
  std::ostringstream s;
  s.precision(3);
  s << translationDistance(a, b) * 1000 << " mm / " << rotationDistance(a, b) * kRadToDeg << " deg";
  return s.str();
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
  if (m.type == Motion::Type::kRegrip)
    return m.giver == a && m.receiver == b && a.arm == b.arm && m.held == b;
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

WorldSample worldSampleOf(const World& world, const TrajectorySample& s) {
  WorldSample w;
  static_cast<ArmsState&>(w) = s;
  const int h = s.holder();
  if (h != 0 && world.grasps.contains(s.graspOf(h)))
    w.needle = world.needleFromJoints(h, s.joints(h), s.graspOf(h));
  else if (h == 0 && s.needle)
    w.needle = *s.needle;
  return w;
}

namespace {

// The re-check of one plan's samples, one after another, keeping what the one before found.
class SampleRecheck {
 public:
  SampleRecheck(const World& world, SceneQuery& query, const PlanCheckTolerances& tol,
                const Fail& fail)
      : world_(world), query_(query), tol_(tol), fail_(fail) {}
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
  // Whether the tissue held the needle at the sample before, and the check of a sample in or
  // just after such a stretch (the needle does not move).
  bool tissue_held_ = false;
  Pose tissue_from_ = Pose::Identity();  // where the stretch's holder left the needle
  void checkTissueHold(size_t mi, size_t si, const TrajectorySample& s);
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
        drives_.push_back(std::make_unique<NeedleDrive>(trackOf(m)));
        drive = drives_.back().get();
      } catch (const std::invalid_argument& e) {
        fail_("drive",
              "motion " + std::to_string(mi) + " is not a drive the needle can make: " + e.what());
      }
    }
    for (size_t si = 0; si < m.trajectory.size(); ++si) {
      const TrajectorySample& s = m.trajectory[si];
      all_.push_back(worldSampleOf(world_, s));
      all_.back().drive = drive;
      all_.back().lifting = drive && m.type == Motion::Type::kPull;
      if (s.holder() == 0 || (all_.size() > 1 && tissue_held_)) checkTissueHold(mi, si, s);
      tissue_held_ = s.holder() == 0;
    }
  }
}

void SampleRecheck::checkTissueHold(size_t mi, size_t si, const TrajectorySample& s) {
  const std::string at = "motion " + std::to_string(mi) + " sample " + std::to_string(si);
  if (s.holder() == 0 && !s.needle) {
    fail_("tissue", at + ": no arm holds the needle and the sample does not say where it is");
    return;
  }
  if (all_.size() < 2) return;
  // The tissue holds the needle still: where its holder left it, where the next takes it.
  if (!tissue_held_) tissue_from_ = all_[all_.size() - 2].needle;
  const Pose& before = tissue_from_;
  const Pose& now = all_.back().needle;
  if (translationDistance(before, now) > World::kAgreeM ||
      rotationDistance(before, now) > World::kAgreeRad)
    fail_("tissue",
          at + ": the needle moves " + distance(before, now) + " while the tissue holds it");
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

PlanCheck checkPlan(const World& world, SceneQuery& query, const Plan& plan,
                    const PlanCheckTolerances& tol) {
  PlanCheck r;
  PlanFaults faults(r);
  const Fail fail = [&](const std::string& kind, const std::string& sentence) {
    faults(kind, sentence);
  };
  const long queries0 = query.queries();
  SampleRecheck recheck(world, query, tol, fail);
  recheck.gather(plan);
  recheck.endStretches();
  recheck.check(plan, &r.samples);
  if (plan.motions.empty() && plan.waypoints.size() > 1) fail("empty", "the plan has no motions");
  checkChain(world, plan, fail);
  r.queries = query.queries() - queries0;
  return r;
}

void PlanFaults::operator()(const std::string& kind, const std::string& sentence) {
  check_.ok = false;
  if (kinds_.insert(kind).second) check_.failures.push_back(sentence);
}

PlanCheck checkPlanTarget(const World& world, const Plan& plan, const PlanTarget& target,
                          const PlanTargetTolerances& tol,
                          const std::function<void(PlanFaults&)>& more) {
  PlanCheck r;
  PlanFaults fail(r);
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
  if (more) more(fail);
  return r;
}

}  // namespace nr
