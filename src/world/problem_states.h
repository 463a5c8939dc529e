// Owns turning a problem's start and goal into hybrid states of a world, refusing (InputError,
// exit 2) states the world's one rule refuses: no joint vector within limits reaches them, they
// collide (naming the bodies), the needle is out of the endoscope's view.
#pragma once

#include <string>

#include "core/plan.h"
#include "core/problem.h"
#include "world/world.h"

namespace nr {

// A problem's start or goal as a hybrid state, checked by the one rule except that it may lie
// inside the planning clearance as long as it touches nothing (world/motion_check.h: ends).
HybridState resolveState(const World& world, SceneQuery& query, const StateSpec& spec,
                         const std::string& file, const std::string& field);

}  // namespace nr
