#include "simulation/executor.h"

#include <cstdio>

#include "core/run_errors.h"
#include "world/scene_query.h"

namespace nr {

Executor::Executor(std::shared_ptr<const SceneModel> scene) : scene_(std::move(scene)) {
  model_ = mj_copyModel(nullptr, scene_->model());
  data_ = mj_makeData(model_);
}

Executor::~Executor() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

double Executor::run(const Plan& plan, const GraspSet& grasps,
                     const std::vector<Monitor*>& monitors, const FrameHook& frames,
                     FaultHook* faults, const std::atomic<bool>* stop) {
  const Timeline tl = Timeline::of(plan);
  if (tl.samples.empty()) return 0;
  // A run before may have switched welds or let a fault hook change the copy.
  mj_copyModel(model_, scene_->model());
  mjModel* m = model_;
  mjData* d = data_;
  const SceneModel& sc = *scene_;
  if (faults) faults->prepare(m, sc);
  mj_resetData(m, d);

  // Start exactly on the plan: arms at the first sample, the needle where its holder puts it.
  const TrajectorySample& first = tl.samples.front();
  WorldSample start;
  static_cast<ArmsState&>(start) = first;
  const int h = first.holder();
  if (h != 0) start.needle = heldNeedle(sc.arm(h).base, first.joints(h), grasps[first.graspOf(h)]);
  writeSample(sc, start, d->qpos);
  mju_zero(d->qvel, m->nv);
  GraspWelds welds(sc, m);
  welds.releaseAll();
  mj_forward(m, d);

  TrajectoryController controller(sc, tl);
  ArmCommand cmd[2];
  controller.command(0, cmd);
  auto viewNow = [&]() { return StepView{m, d, sc, grasps, controller.current(), cmd, welds}; };
  ArmsState welded;  // the grasp each arm's weld holds (-1: none)
  auto applyGraspFlags = [&](const TrajectorySample& s) {
    for (int arm : kArmNumbers) {
      if (s.graspOf(arm) == welded.graspOf(arm)) continue;
      welded.graspOf(arm) = s.graspOf(arm);
      if (s.graspOf(arm) < 0) {
        welds.release(arm);
        continue;
      }
      const bool allowed = !faults || faults->weldEngages(arm, d->time);
      if (!allowed || !welds.engage(arm, d, grasps[s.graspOf(arm)].needle_in_tip)) {
        welds.release(arm);
        for (Monitor* mon : monitors) mon->weldFailed(arm, d->time);
      }
    }
  };
  applyGraspFlags(first);
  for (Monitor* mon : monitors) mon->start(viewNow());
  if (frames) frames("000_start", d);

  const double t_end = tl.samples.back().t + kSettleTime;
  size_t next_frame = 0;
  while (d->time < t_end) {
    if (stop && stop->load(std::memory_order_relaxed)) throw Interrupted();
    const double t = d->time;
    while (controller.advance(t)) applyGraspFlags(controller.current());
    controller.command(t, cmd);
    if (faults) faults->command(d, sc, controller.current(), cmd);
    controller.apply(cmd, m, d);
    mj_step(m, d);
    const StepView v = viewNow();
    for (Monitor* mon : monitors) mon->step(v);
    while (frames && next_frame < tl.key_frames.size() &&
           d->time >= tl.key_frames[next_frame].first) {
      frames(tl.key_frames[next_frame].second, d);
      ++next_frame;
    }
  }
  const StepView end = viewNow();
  for (Monitor* mon : monitors) mon->finish(end);
  if (frames) {
    char label[32];
    std::snprintf(label, sizeof(label), "%03zu_end", tl.motion_ends.size() + 1);
    frames(label, d);
  }
  return d->time;
}

}  // namespace nr
