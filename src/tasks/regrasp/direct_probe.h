// Owns the regrasp benchmark's question about a plan with more handoffs than Table I's N: could
// it have had N?
#pragma once

#include "core/plan.h"
#include "world/world.h"

namespace nr {

// Whether a plan with more handoffs than Table I's N could have had N, by sampling: for each
// level of a shortest route (the k-th handoff from the start holder, between holders that are
// k-1 and k handoffs from it and N-k from the goal's), poses drawn from the giving arm's joints
// where some step of that level has both holders holding at once (collision-free, in view), and
// of those the first few tried as a handoff motion (free paths routed as the planner would).
struct DirectProbe {
  int states = 0;   // both-holding states found, at the scarcest level
  int motions = 0;  // handoff motions that checked, at the scarcest level
  bool infeasible() const { return states == 0; }
};
DirectProbe probeDirect(const World& world, const HybridState& start, const HybridState& goal,
                        int draws_per_level, unsigned seed);

}  // namespace nr
