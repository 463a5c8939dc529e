#include "tasks/suture/suture_check.h"

#include <algorithm>
#include <cmath>

#include "core/number_text.h"

namespace nr {

namespace {

constexpr double kRounding = 1e-9;  // rad: a pull's angles as the plan file writes them

bool allows(int arm, int grasp, const HeldBy& h) {
  return (arm == 0 || h.arm == arm) && (grasp < 0 || h.grasp == grasp);
}

// A pull's part, as a turn of the needle from psi_from to psi_to.
std::pair<double, double> turnOf(const Motion& pull, const NeedleDrive& d) {
  if (pull.wholePull()) return {d.psiEnd(), d.psiPull()};
  return {pull.psi_from, pull.psi_to};
}

// What is wrong with the way a throw's pull changes hands: the tip handoff or re-grip after its
// drive, then pulls with a re-grip between each two, the grasps each one takes ("" when
// nothing).
std::string handsFault(const std::vector<const Motion*>& ms) {
  const Motion& drive = *ms[0];
  for (size_t i = 1; i < ms.size(); ++i) {
    const Motion& m = *ms[i];
    const bool transition = i % 2 == 1;
    if (!transition) {
      if (m.type != Motion::Type::kPull)
        return "its motion " + std::to_string(i + 1) + " is not a pull";
      if (!(m.held == ms[i - 1]->receiver)) return "a pull of it is not by who took the needle";
      continue;
    }
    const HeldBy& before = i == 1 ? drive.held : ms[i - 1]->held;
    const bool next_pull = i + 1 < ms.size() && ms[i + 1]->type == Motion::Type::kPull;
    const bool to_next = next_pull && ms[i + 1]->held == m.receiver;
    if (m.type == Motion::Type::kTipHandoff) {
      if (!(m.giver == before) || !to_next)
        return i == 1 ? "its tip handoff is not from the driver to the puller"
                      : "a handoff of it is not from the arm that held the needle to the next "
                        "puller";
    } else if (m.type == Motion::Type::kRegrip) {
      if (!(m.giver == before) || m.receiver.arm != before.arm)
        return "a re-grip of it is not by the arm that held the needle";
    } else {
      return "after its drive it is not a tip handoff or a re-grip, then pulls with a re-grip "
             "between each two";
    }
  }
  if (ms.size() % 2 != 1 || ms.size() < 3) return "it does not end with a pull";
  return "";
}

// What is wrong with the turn its pulls make: from psi_end to psi_pull, each part where the one
// before ended, each grasp clear of the tissue from its part's start ("" when nothing).
std::string turnFault(const World& world, const std::vector<const Motion*>& ms,
                      const NeedleDrive& d) {
  double psi = d.psiEnd();
  for (size_t i = 2; i < ms.size(); i += 2) {
    const auto [from, to] = turnOf(*ms[i], d);
    if (std::abs(from - psi) > kRounding)
      return "its pull skips the needle's turn from " + significant(psi) + " to " +
             significant(from) + " rad";
    const double arc = world.grasps[ms[i]->held.grasp].params.arc;
    if (!d.clearOfExit(arc, from)) return "a grasp of it would put its jaws in the tissue";
    psi = to;
  }
  if (std::abs(psi - d.psiPull()) > kRounding) return "its pull stops short of psi_pull";
  if (!d.usable(world.grasps[ms[0]->held.grasp].params.arc))
    return "a grasp of it would put its jaws in the tissue";
  return "";
}

// Where each motion must start or end: the drive at the pre-drive pose and its end, each change
// of hands where the pull is, each pull part at its end's pose ("" when each does).
std::string posesFault(const World& world, const std::vector<const Motion*>& ms,
                       const NeedleDrive& d, const PlanTargetTolerances& tol) {
  const Motion& drive = *ms[0];
  std::vector<std::pair<const TrajectorySample*, HybridState>> ends{
      {&drive.trajectory.front(), {d.needleAt(d.psiStart()), drive.held}},
      {&drive.trajectory.back(), {d.needleAt(d.psiEnd()), drive.held}}};
  for (size_t i = 1; i < ms.size(); ++i) {
    const bool pull = i % 2 == 0;
    const double to = pull     ? turnOf(*ms[i], d).second
                      : i == 1 ? d.psiEnd()
                               : turnOf(*ms[i - 1], d).second;
    const bool out = pull && std::abs(to - d.psiPull()) <= kRounding;
    const Pose at = out ? d.pulledPose() : d.needleAt(to);
    ends.push_back({&ms[i]->trajectory.back(), {at, ms[i]->held}});
  }
  for (size_t i = 0; i < ends.size(); ++i) {
    const std::string off = offState(world, *ends[i].first, ends[i].second, tol.m, tol.rad);
    if (off.empty()) continue;
    const std::string what = i == 0   ? "its drive does not start at the pre-drive pose"
                             : i == 1 ? "its drive does not reach its end"
                             : i + 1 == ends.size()
                                 ? "its pull does not take the needle out of the tissue"
                                 : std::string("its ") + ms[i - 1]->typeName() +
                                       " does not end where the needle should be";
    return what + ": " + off;
  }
  return "";
}

// What is wrong with a throw's motions in the tissue against its goal ("" when nothing).
std::string throwFault(const World& world, const std::vector<const Motion*>& ms,
                       const ThrowGoal& goal, const PlanTargetTolerances& tol) {
  const Motion& drive = *ms[0];
  if (drive.type != Motion::Type::kDrive) return "it does not start with a drive";
  for (const Motion* m : ms)
    if (!sameStitch(m->stitch, goal.spec, tol.stitch_m) || m->psi_out != drive.psi_out)
      return std::string("its ") + m->typeName() + " is not for the throw's stitch";
  std::string why = handsFault(ms);
  if (!why.empty()) return why;
  if (!allows(goal.driver_arm, goal.driver_grasp, drive.held))
    return "its driver, " + holderName(drive.held) + ", is not one the throw allows";
  if (!allows(goal.puller_arm, goal.puller_grasp, ms[2]->held))
    return "its puller, " + holderName(ms[2]->held) + ", is not one the throw allows";
  const NeedleDrive d(goal.spec, kNeedleRadius, drive.psi_out);
  why = turnFault(world, ms, d);
  if (!why.empty()) return why;
  return posesFault(world, ms, d, tol);
}

}  // namespace

void checkSuture(const World& world, const Plan& plan, const std::vector<ThrowGoal>& throws,
                 PlanFaults& fail) {
  const PlanTargetTolerances tol;
  std::vector<std::vector<const Motion*>> tissue(throws.size());
  int number = 0;
  bool stray = false;
  for (const Motion& m : plan.motions) {
    if (m.throw_number < number)
      fail("suture", "the plan's throws are out of order (a motion of throw " +
                         std::to_string(m.throw_number) + " after throw " + std::to_string(number) +
                         "'s)");
    number = std::max(number, m.throw_number);
    if (!m.inTissue()) continue;
    if (m.throw_number < 1 || m.throw_number > static_cast<int>(throws.size()))
      stray = true;
    else
      tissue[static_cast<size_t>(m.throw_number) - 1].push_back(&m);
  }
  if (stray)
    fail("suture", "the plan has motions in the tissue that belong to none of the suture's " +
                       std::to_string(throws.size()) + " throws");
  for (size_t i = 0; i < throws.size(); ++i) {
    const std::string name = "the plan's throw " + std::to_string(i + 1);
    if (tissue[i].size() < 3) {
      fail("suture",
           "the plan's motions in the tissue are not one drive, tip handoff (or re-grip) and pull "
           "for each of the suture's " +
               std::to_string(throws.size()) + " throws: " + name + " has " +
               std::to_string(tissue[i].size()));
      continue;
    }
    const std::string why = throwFault(world, tissue[i], throws[i], tol);
    if (!why.empty()) fail("suture", name + ": " + why);
  }
}

}  // namespace nr
