#include "tasks/suture/suture_check.h"

#include <algorithm>

namespace nr {

namespace {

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

}  // namespace

void checkSuture(const World& world, const Plan& plan, const std::vector<ThrowGoal>& throws,
                 PlanFaults& fail) {
  const PlanTargetTolerances tol;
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
  const size_t k = throws.size();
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
    const std::string why =
        throwFault(world, *tissue[3 * i], *tissue[3 * i + 1], *tissue[3 * i + 2], throws[i], tol);
    if (!why.empty()) fail("suture", name + ": " + why);
  }
}

}  // namespace nr
