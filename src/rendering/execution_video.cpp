#include "rendering/execution_video.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace nr {

ExecutionVideo::ExecutionVideo(const Plan& plan, OffscreenRenderer& renderer, VideoEncoder& encoder,
                               std::string camera, double speed, double fps)
    : renderer_(renderer),
      encoder_(encoder),
      camera_(std::move(camera)),
      sim_per_frame_(speed / fps) {
  // The plan need not outlive the video: a caption needs each motion's type and end time.
  for (const Motion& m : plan.motions) {
    Motion brief;
    brief.type = m.type;
    brief.throw_number = m.throw_number;
    if (!m.trajectory.empty()) brief.trajectory = {m.trajectory.front(), m.trajectory.back()};
    motions_.motions.push_back(std::move(brief));
  }
}

void ExecutionVideo::step(const mjData* d, const TrajectorySample& planned) {
  // Frame k shows simulated time k * speed / fps; a step may pass more than one when the
  // speed is high.
  constexpr double kRounding = 1e-9;  // s: a frame due at this step up to its float rounding
  while (!failure_ && d->time + kRounding >= frames_ * sim_per_frame_) {
    try {
      encoder_.add(renderer_.render(d, camera_, caption(motions_, d->time, planned)));
    } catch (const std::runtime_error&) {
      failure_ = std::current_exception();
      return;
    }
    ++frames_;
  }
}

std::string ExecutionVideo::caption(const Plan& plan, double t, const TrajectorySample& planned) {
  const size_t n = plan.motions.size();
  size_t k = 0;
  while (k + 1 < n && !plan.motions[k].trajectory.empty() &&
         t > plan.motions[k].trajectory.back().t)
    ++k;
  const bool after = n > 0 && !plan.motions[n - 1].trajectory.empty() &&
                     t > plan.motions[n - 1].trajectory.back().t;
  const bool h1 = planned.grasp[0] >= 0, h2 = planned.grasp[1] >= 0;
  const char* holds = h1 && h2 ? "PSM1 and PSM2 hold"
                      : h1     ? "PSM1 holds"
                      : h2     ? "PSM2 holds"
                               : "no arm holds";
  // A running suture's captions say which throw runs: "throw K/k".
  int throws = 0;
  for (const Motion& m : plan.motions) throws = std::max(throws, m.throw_number);
  char throw_text[32] = "";
  if (n > 0 && !after && plan.motions[k].throw_number > 0)
    std::snprintf(throw_text, sizeof(throw_text), "throw %d/%d   ", plan.motions[k].throw_number,
                  throws);
  char text[192];
  if (n == 0)
    std::snprintf(text, sizeof(text), "t %.2f s   %s", t, holds);
  else if (after)
    std::snprintf(text, sizeof(text), "t %.2f s   done (%zu motions), settling   %s", t, n, holds);
  else
    std::snprintf(text, sizeof(text), "t %.2f s   %smotion %zu/%zu %s   %s", t, throw_text, k + 1,
                  n, plan.motions[k].typeName(), holds);
  return text;
}

}  // namespace nr
