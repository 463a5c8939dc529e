#include "rendering/execution_video.h"

#include <cstdio>

namespace nr {

ExecutionVideo::ExecutionVideo(const Plan& plan, OffscreenRenderer& renderer, VideoEncoder& encoder,
                               std::string camera, double speed, double fps)
    : plan_(plan),
      renderer_(renderer),
      encoder_(encoder),
      camera_(std::move(camera)),
      sim_per_frame_(speed / fps) {}

void ExecutionVideo::step(const mjData* d, const TrajectorySample& planned) {
  // Frame k shows simulated time k * speed / fps; a step may pass more than one when the
  // speed is high.
  while (d->time + 1e-9 >= frames_ * sim_per_frame_) {
    encoder_.add(renderer_.render(d, camera_, caption(plan_, d->time, planned)));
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
  char text[160];
  if (n == 0)
    std::snprintf(text, sizeof(text), "t %.2f s   %s", t, holds);
  else if (after)
    std::snprintf(text, sizeof(text), "t %.2f s   done (%zu motions), settling   %s", t, n, holds);
  else
    std::snprintf(text, sizeof(text), "t %.2f s   motion %zu/%zu %s   %s", t, k + 1, n,
                  plan.motions[k].typeName(), holds);
  return text;
}

}  // namespace nr
