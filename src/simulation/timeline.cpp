#include "simulation/timeline.h"

#include <algorithm>
#include <cstdio>

namespace nr {

Timeline Timeline::of(const Plan& plan, double t0, size_t first_number) {
  Timeline tl;
  for (size_t i = 0; i < plan.motions.size(); ++i) {
    const Motion& m = plan.motions[i];
    for (TrajectorySample s : m.trajectory) {
      s.t += t0;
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
      std::snprintf(label, sizeof(label), "%03zu_%s", first_number + i + 1, name.c_str());
      tl.key_frames.emplace_back(t + t0, label);
    }
    // A handoff's key moment: both arms hold the needle. Its frame is at the middle of the
    // both-holding stretch (the plan's samples say who holds; the welds switch on them).
    const std::optional<double> both = bothHoldingMidpoint(m);
    if (m.type == Motion::Type::kHandoff && both) {
      std::snprintf(label, sizeof(label), "%03zu_both_hold", first_number + i + 1);
      tl.key_frames.emplace_back(t0 + *both, label);
    }
    std::snprintf(label, sizeof(label), "%03zu_%s", first_number + i + 1, m.typeName());
    tl.motion_ends.emplace_back(t0 + m.trajectory.back().t, label);
    // An event at the motion's end (a pull's "pulled") is already that instant's frame.
    const bool end_has_event = !m.events.empty() && m.events.back().first == m.trajectory.back().t;
    if (!end_has_event) tl.key_frames.emplace_back(t0 + m.trajectory.back().t, label);
  }
  // Events before their motion's end, in time order (stable: a motion's own order kept).
  std::stable_sort(tl.key_frames.begin(), tl.key_frames.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  return tl;
}

}  // namespace nr
