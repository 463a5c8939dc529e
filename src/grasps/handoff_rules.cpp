#include "grasps/handoff_rules.h"

namespace nr {

int handoffCount(const GraspSet& grasps, const HeldBy& from, const HeldBy& to) {
  if (from.arm == to.arm) return from.grasp == to.grasp ? 0 : 2;
  return grasps.sector(from.grasp) == grasps.sector(to.grasp) ? 3 : 1;
}

bool isLegalHandoff(const GraspSet& grasps, const HeldBy& giver, const HeldBy& receiver) {
  return giver.arm != receiver.arm && grasps.sector(giver.grasp) != grasps.sector(receiver.grasp);
}

std::vector<HeldBy> nextHandoffCandidates(const GraspSet& grasps, const HeldBy& from,
                                          const HeldBy& to) {
  const int n = handoffCount(grasps, from, to);
  if (n == 0) return {};
  if (n == 1) return {to};
  const int arm = n == 2 ? otherArm(from.arm) : to.arm;
  const int s_from = grasps.sector(from.grasp), s_to = grasps.sector(to.grasp);
  std::vector<HeldBy> out;
  for (int g = 0; g < grasps.plannable(); ++g) {
    const int s = grasps.sector(g);
    if (s != s_from && s != s_to) out.push_back(HeldBy{arm, g});
  }
  return out;
}

}  // namespace nr
