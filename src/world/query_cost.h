// Owns the cost model the benchmark measures a run against: the cost of one scene query, measured
// now on states like the planner's (one arm holding the needle somewhere in reach, the other at
// home), each with its own allowed contacts; and of a plain query on the full physics model.
#pragma once

#include <vector>

#include "world/world.h"

namespace nr {

// The cost of one scene query, measured now on states like the planner's (one arm holding the
// needle somewhere in reach, the other at home), each with its own allowed contacts.
struct QueryCost {
  // The planner's own two kinds: validity only (clearance models) and with distances (the
  // motion checks' anchors, planning models to the query margins).
  double clearance_query_us = 0, distance_query_us = 0;
  double full_query_us = 0;  // plain mj_kinematics + mj_collision on the physics model
  // One of the planner's queries on average, in the mix of kinds a run asked.
  double planner_query_us(double distance_share) const {
    return (1 - distance_share) * clearance_query_us + distance_share * distance_query_us;
  }
};
std::vector<WorldSample> costModelSamples(const World& world, int count, unsigned seed);
QueryCost measureQueryCost(const World& world, const std::vector<WorldSample>& samples);

}  // namespace nr
