// Owns a stitch goal as a problem gives it (docs/INTERFACES.md, "Stitches"): where the needle must
// enter and leave the tissue, the surface normal, and the problem's limits on the holder that
// drives it; and how the problem file reads and writes it ("goal": {"stitch": {...}, "arm",
// "grasp"}).
#pragma once

#include "core/problem.h"
#include "io/goal_codec.h"
#include "kinematics/needle_drive.h"

namespace nr {

struct StitchGoal : TaskGoal {
  static constexpr const char* kTask = "stitch";
  StitchGoal() = default;
  explicit StitchGoal(const StitchSpec& s) : spec(s) {}
  StitchSpec spec;
  int arm = 0;     // 0: either
  int grasp = -1;  // -1: any
  const char* task() const override { return kTask; }
  bool threadedByDefault() const override { return true; }
};

GoalCodec stitchGoalCodec();

}  // namespace nr
