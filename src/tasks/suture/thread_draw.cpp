#include "tasks/suture/thread_draw.h"

#include <cmath>

namespace nr {

namespace {

Pose needleOf(const World& world, const TrajectorySample& s) {
  if (s.needle) return *s.needle;
  const int arm = s.holder();
  return world.needleFromJoints(arm, s.joints(arm), s.graspOf(arm));
}

}  // namespace

std::optional<SutureThread> threadAlong(const World& world, const Plan& plan,
                                        const ThreadSettings& s) {
  const std::optional<TissuePad>& pad = world.scene->tissuePad();
  if (!pad || plan.motions.empty()) return std::nullopt;
  const Pose start = needleOf(world, plan.motions.front().trajectory.front());
  SutureThread thread(s, *pad, SutureThread::tailOf(start));
  double t = plan.motions.front().trajectory.front().t;
  for (const Motion& m : plan.motions)
    for (const TrajectorySample& x : m.trajectory) {
      thread.follow(std::max(x.t - t, 1e-4), needleOf(world, x));
      t = x.t;
    }
  return thread;
}

ThreadDraw TightenPlanner::draw(const World& world, const Plan& plan, const ThreadSettings& s) {
  ThreadDraw out;
  std::optional<SutureThread> along = threadAlong(world, plan, s);
  if (!along) return out;
  SutureThread& thread = *along;
  const TissuePad& pad = *world.scene->tissuePad();
  const Pose end = needleOf(world, plan.motions.back().trajectory.back());
  out.loop_ratio = thread.loopRatio();
  while (!(out.loop_ratio <= kSnugAim) && thread.tension() < kTensionAimN &&
         out.draw_m < kMaxDrawM && !std::isnan(out.loop_ratio)) {
    out.draw_m += kDrawStepM;
    const Eigen::Vector3d up = out.draw_m * pad.normal;
    thread.step(0.01, SutureThread::tailOf(end) + up);
    out.loop_ratio = thread.loopRatio();
  }
  return out;
}

}  // namespace nr
