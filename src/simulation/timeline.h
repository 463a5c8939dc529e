// Owns the plan as the executor plays it: one time-ordered list of samples (motions share their
// joining sample; one is kept), the instants where each motion ends, with a label for its key
// frame ("001_transfer", ...), and all key frames in time order: the motion ends and the
// motions' own events ("005_tip_at_exit", ...), and in every handoff the middle of the stretch
// where both arms hold the needle ("002_both_hold").
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/plan.h"

namespace nr {

struct Timeline {
  std::vector<TrajectorySample> samples;
  std::vector<std::pair<double, std::string>> motion_ends;  // time, label
  std::vector<std::pair<double, std::string>> key_frames;   // time, label; sorted by time
  std::vector<const Motion*> motion_of;                     // per sample: its motion
  // `t0` shifts every time (a plan played from the middle of a run); the key frames are
  // numbered from `first_number` + 1.
  static Timeline of(const Plan& plan, double t0 = 0, size_t first_number = 0);
};

}  // namespace nr
