// Owns how far a running suture's tighten draws the needle (docs/INTERFACES.md, "The suture
// thread"): the thread followed along the plan so far, as the executed run will lay it, and then
// drawn with the needle straight away from the pad from where the plan ends, until the loop into
// the last throw's entry lies snug or the thread pulls 1 N. What the plan cannot know (how the
// executed needle strays) the tighten's margin below the check's 1.2 covers.
#pragma once

#include <optional>

#include "core/plan.h"
#include "thread/suture_thread.h"
#include "world/world.h"

namespace nr {

struct ThreadDraw {
  double draw_m = 0;      // 0: the loop lies snug already (or there is none)
  double loop_ratio = 0;  // the last loop's after the draw (NaN with fewer than two passages)
};

// The thread as the executed run will lay it along `plan` (none without a pad or motions).
std::optional<SutureThread> threadAlong(const World& world, const Plan& plan,
                                        const ThreadSettings& s);

class TightenPlanner {
 public:
  static constexpr double kSnugAim = 1.1;       // below the check's 1.2
  static constexpr double kTensionAimN = 1;     // a thread drawn tight: stop, whatever the loop
  static constexpr double kMaxDrawM = 0.04;     // what the instruments can reach above the pad
  static constexpr double kDrawStepM = 0.0005;  // the draw's resolution
  // The draw after the plan's last motion, by whoever holds the needle there.
  static ThreadDraw draw(const World& world, const Plan& plan, const ThreadSettings& s);
};

}  // namespace nr
