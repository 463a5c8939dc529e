#include "simulation/timeline.h"

#include <algorithm>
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
    for (const auto& [t, name] : m.events) {
      std::snprintf(label, sizeof(label), "%03zu_%s", i + 1, name.c_str());
      tl.key_frames.emplace_back(t, label);
    }
    std::snprintf(label, sizeof(label), "%03zu_%s", i + 1, m.typeName());
    tl.motion_ends.emplace_back(m.trajectory.back().t, label);
    tl.key_frames.emplace_back(m.trajectory.back().t, label);
  }
  // Events before their motion's end, in time order (stable: a motion's own order kept).
  std::stable_sort(tl.key_frames.begin(), tl.key_frames.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  return tl;
}

}  // namespace nr
