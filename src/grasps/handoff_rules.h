// Owns the rules of passing the needle between the two grippers: how many handoffs separate two
// (arm, grasp) pairs (the paper's Table I) and which (arm, grasp) lies one handoff closer to a
// target, never letting both grippers hold the same arc sector at once.
#pragma once

#include <string>
#include <vector>

#include "grasps/grasp_set.h"

namespace nr {

struct HeldBy {
  int arm = 1;  // 1 = PSM1, 2 = PSM2
  int grasp = 0;
  bool operator==(const HeldBy& o) const { return arm == o.arm && grasp == o.grasp; }
};

inline int otherArm(int arm) { return arm == 1 ? 2 : 1; }

// "PSM2 grasp 17": how messages name a holder.
inline std::string holderName(const HeldBy& h) {
  return "PSM" + std::to_string(h.arm) + " grasp " + std::to_string(h.grasp);
}

// One number naming a holder, for keys of caches: arm * 1000 + grasp (a grasp set has fewer
// than 1000 grasps).
inline int holderKey(const HeldBy& h) { return h.arm * 1000 + h.grasp; }

// 0 same arm and grasp; 1 other arm, other sector; 2 same arm, other grasp; 3 other arm, same
// sector.
int handoffCount(const GraspSet& grasps, const HeldBy& from, const HeldBy& to);

// The (arm, grasp) candidates one handoff from `from` on a shortest way to `to`, in grasp order:
// N = 1 -> {to}; N = 2 -> the other arm, grasps in a sector neither end holds; N = 3 -> the
// target arm, grasps in a sector neither end holds. Empty when from == to.
std::vector<HeldBy> nextHandoffCandidates(const GraspSet& grasps, const HeldBy& from,
                                          const HeldBy& to);

// A handoff between two holders is legal when they are different arms in different sectors.
bool isLegalHandoff(const GraspSet& grasps, const HeldBy& giver, const HeldBy& receiver);

}  // namespace nr
