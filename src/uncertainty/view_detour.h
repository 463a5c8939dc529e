// Owns where the closed loop takes a holder whose grasp the observer did not see: out along a
// transfer to a pose nearby where the observer expects to see the needle, and back the same way,
// so that the rest still starts where the detour ends. The candidates are the needle moved 8 and
// 15 mm along each axis of the world and turned 25 deg about each through its middle; where the
// observer expected to see the needle as it is, or a detour before did not show it (something it
// does not know of hides it), the needle moved 15 mm along each axis, turned or not. The one the
// observer expects to see best, if it expects to see at least kMinVisible of the needle in both
// views, whose out-and-back passes the plan checker, is taken.
#pragma once

#include <optional>
#include <string>

#include "motion/motion_primitives.h"
#include "simulation/observation.h"

namespace nr {

struct ViewDetour {
  static constexpr double kMinVisible = 0.45;
  Plan plan;           // two transfers: out to the view, and back to where it started
  double visible = 0;  // the share of the needle the observer expects to see at the view
};

// A detour for the holder of `from` (holding alone, the other arm at home), on `mp`'s world
// (whose grasps hold from's grasp); none when no candidate is reachable, expected to be seen and
// checked free. `scene`: the plan's scene name; `hidden_before`: a detour before did not show it.
std::optional<ViewDetour> viewDetour(const MotionPrimitives& mp, const HybridState& from,
                                     ViewPredictor& views, const std::string& scene,
                                     bool hidden_before);

}  // namespace nr
