#include "simulation/timeline.h"

#include <cstdio>

namespace nr {

Timeline Timeline::of(const Plan& plan) {
  Timeline tl;
  for (size_t i = 0; i < plan.motions.size(); ++i) {
    const Motion& m = plan.motions[i];
    for (const TrajectorySample& s : m.trajectory) {
      if (!tl.samples.empty() && s.t <= tl.samples.back().t) {
        tl.samples.back() = s;
        tl.motion_of.back() = &m;
        continue;
      }
      tl.samples.push_back(s);
      tl.motion_of.push_back(&m);
    }
    char label[64];
    std::snprintf(label, sizeof(label), "%03zu_%s", i + 1, m.typeName());
    tl.motion_ends.emplace_back(m.trajectory.back().t, label);
  }
  return tl;
}

}  // namespace nr
