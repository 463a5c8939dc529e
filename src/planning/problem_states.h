// Owns turning a problem's start and goal into hybrid states in a scene, refusing (InputError,
// exit 2) states no joint vector within limits reaches and states in collision, by body name.
#pragma once

#include "io/problem_file.h"
#include "planning/regrasp_planner.h"

namespace nr {

HybridWaypoint resolveState(const RegraspContext& ctx, const StateSpec& spec,
                            const std::string& file, const std::string& field);

}  // namespace nr
