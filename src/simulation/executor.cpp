#include "simulation/executor.h"

#include <algorithm>
#include <cstdio>

#include "core/run_errors.h"
#include "world/scene_query.h"

namespace nr {
namespace {

// One run as it plays: the timeline in force (the plan's, or the rest a supervisor gave), the
// controller that tracks it, the welds, and which grasp each weld was told to hold.
class Playback {
 public:
  Playback(const SceneModel& sc, mjModel* m, mjData* d, const GraspSet& grasps,
           const std::vector<Monitor*>& monitors, FaultHook* faults, RunSupervisor* sup)
      : sc_(sc),
        m_(m),
        d_(d),
        grasps_(grasps),
        monitors_(monitors),
        faults_(faults),
        sup_(sup),
        welds_(sc, m) {}
  void start(const Plan& plan);
  // Steps to t_end (growing when a supervisor gives a longer rest), showing every step.
  void play(const FrameHook& frames, const std::atomic<bool>* stop);
  void finish(const FrameHook& frames);

 private:
  StepView view() const {
    return StepView{m_, d_, sc_, grasps_, controller_->current(), cmd_, welds_};
  }
  void follow(const Plan& plan, double t0);
  void applyGraspFlags(const TrajectorySample& s);
  void close(int arm, int grasp);
  void ask(RunMoment moment, int arm);
  const SceneModel& sc_;
  mjModel* m_;
  mjData* d_;
  const GraspSet& grasps_;
  const std::vector<Monitor*>& monitors_;
  FaultHook* faults_;
  RunSupervisor* sup_;
  GraspWelds welds_;
  Timeline tl_;
  std::unique_ptr<TrajectoryController> controller_;
  ArmCommand cmd_[2];
  ArmsState welded_;  // the grasp each arm's weld was told to hold (-1: none)
  size_t next_frame_ = 0, next_end_ = 0, motions_before_ = 0;
  const Plan* pending_ = nullptr;  // a rest to follow, given mid-step
};

void Playback::follow(const Plan& plan, double t0) {
  motions_before_ += tl_.motion_ends.size() > next_end_ ? next_end_ : tl_.motion_ends.size();
  tl_ = Timeline::of(plan, t0, motions_before_);
  controller_ = std::make_unique<TrajectoryController>(sc_, tl_);
  next_frame_ = next_end_ = 0;
  // The rest starts where the run is: its first sample's grasps are the welds' already.
  for (int arm : kArmNumbers) welded_.graspOf(arm) = tl_.samples.front().graspOf(arm);
  for (Monitor* mon : monitors_) mon->replanned(plan, t0);
}

void Playback::start(const Plan& plan) {
  tl_ = Timeline::of(plan);
  controller_ = std::make_unique<TrajectoryController>(sc_, tl_);
  // Start exactly on the plan: arms at the first sample, the needle where its holder puts it
  // (the grasp it really holds, under a supervisor).
  const TrajectorySample& first = tl_.samples.front();
  WorldSample s;
  static_cast<ArmsState&>(s) = first;
  const int h = first.holder();
  std::optional<Pose> held;
  if (h != 0 && sup_) held = sup_->close(h, first.graspOf(h), true, d_);
  if (h != 0)
    s.needle = sc_.arm(h).base * PsmKinematics::forward(first.joints(h)) *
               (held ? *held : grasps_[first.graspOf(h)].needle_in_tip);
  writeSample(sc_, s, d_->qpos);
  mju_zero(d_->qvel, m_->nv);
  welds_.releaseAll();
  mj_forward(m_, d_);
  controller_->command(0, cmd_);
  if (held) {
    welded_.graspOf(h) = first.graspOf(h);
    welds_.hold(h, d_, *held);
  }
  applyGraspFlags(first);
  for (Monitor* mon : monitors_) mon->start(view());
  if (sup_) ask(RunMoment::kStart, 0);
}

void Playback::ask(RunMoment moment, int arm) {
  const TrajectorySample* at = &controller_->current();
  if (moment == RunMoment::kMotionEnd) {
    // The motion's last sample, which the rest starts from.
    const double end = tl_.motion_ends[next_end_ - 1].first;
    const auto it = std::lower_bound(tl_.samples.begin(), tl_.samples.end(), end,
                                     [](const TrajectorySample& s, double t) { return s.t < t; });
    if (it != tl_.samples.end()) at = &*it;
  }
  if (const Plan* rest = sup_->next(moment, arm, *at, d_)) pending_ = rest;
}

void Playback::close(int arm, int grasp) {
  if (sup_) {
    const std::optional<Pose> got = sup_->close(arm, grasp, false, d_);
    if (got) welds_.hold(arm, d_, *got);
    ask(RunMoment::kClosure, arm);
    return;
  }
  const bool allowed = !faults_ || faults_->weldEngages(arm, d_->time);
  if (!allowed || !welds_.engage(arm, d_, grasps_[grasp].needle_in_tip)) {
    welds_.release(arm);
    for (Monitor* mon : monitors_) mon->weldFailed(arm, d_->time);
  }
}

void Playback::applyGraspFlags(const TrajectorySample& s) {
  for (int arm : kArmNumbers) {
    if (s.graspOf(arm) == welded_.graspOf(arm)) continue;
    welded_.graspOf(arm) = s.graspOf(arm);
    if (s.graspOf(arm) < 0)
      welds_.release(arm);
    else
      close(arm, s.graspOf(arm));
  }
}

void Playback::play(const FrameHook& frames, const std::atomic<bool>* stop) {
  while (d_->time < tl_.samples.back().t + Executor::kSettleTime) {
    if (stop && stop->load(std::memory_order_relaxed)) throw Interrupted();
    const double t = d_->time;
    while (!pending_ && controller_->advance(t)) applyGraspFlags(controller_->current());
    if (pending_) {
      follow(*pending_, t);
      pending_ = nullptr;
    }
    controller_->command(t, cmd_);
    if (faults_) faults_->command(d_, sc_, controller_->current(), cmd_);
    controller_->apply(cmd_, m_, d_);
    mj_step(m_, d_);
    const StepView v = view();
    for (Monitor* mon : monitors_) mon->step(v);
    while (frames && next_frame_ < tl_.key_frames.size() &&
           d_->time >= tl_.key_frames[next_frame_].first) {
      frames(tl_.key_frames[next_frame_].second, d_);
      ++next_frame_;
    }
    while (sup_ && !pending_ && next_end_ < tl_.motion_ends.size() &&
           d_->time >= tl_.motion_ends[next_end_].first) {
      ++next_end_;
      welds_.settle(d_);
      ask(RunMoment::kMotionEnd, 0);
    }
  }
}

void Playback::finish(const FrameHook& frames) {
  const StepView end = view();
  for (Monitor* mon : monitors_) mon->finish(end);
  if (frames) {
    char label[32];
    std::snprintf(label, sizeof(label), "%03zu_end", motions_before_ + tl_.motion_ends.size() + 1);
    frames(label, d_);
  }
}

}  // namespace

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
                     FaultHook* faults, const std::atomic<bool>* stop, RunSupervisor* supervisor) {
  bool any = false;
  for (const Motion& m : plan.motions) any = any || !m.trajectory.empty();
  if (!any) return 0;
  // A run before may have switched welds or let a fault hook change the copy.
  mj_copyModel(model_, scene_->model());
  if (faults) faults->prepare(model_, *scene_);
  mj_resetData(model_, data_);
  Playback p(*scene_, model_, data_, supervisor ? supervisor->grasps() : grasps, monitors, faults,
             supervisor);
  p.start(plan);
  if (frames) frames("000_start", data_);
  p.play(frames, stop);
  p.finish(frames);
  return data_->time;
}

}  // namespace nr
