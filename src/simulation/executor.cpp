#include "simulation/executor.h"

#include <algorithm>
#include <cstdio>

#include "core/run_errors.h"
#include "scene/scene_query.h"

namespace nr {
namespace {

// One run as it plays: the timeline in force (the plan's, or the rest a supervisor gave), the
// controller that tracks it, the welds, and which grasp each weld was told to hold. Under a
// grasp-error model it also decides each closure's truth (the error model), hands each one to
// the observer, and tells the supervisor; it is the supervisor's view of the run.
class Playback : public RunView {
 public:
  Playback(const SceneModel& sc, mjModel* m, mjData* d, const GraspSet& grasps,
           const std::vector<Monitor*>& monitors, const ExecutionHooks& hooks)
      : sc_(sc), m_(m), d_(d), grasps_(grasps), monitors_(monitors), hooks_(hooks), welds_(sc, m) {}
  void start(const Plan& plan);
  // Steps to t_end (growing when a supervisor gives a longer rest), showing every step.
  void play();
  void finish();
  Observation look(int arm, bool afresh) override;

 private:
  StepView view() const {
    return StepView{m_, d_, sc_, grasps_, controller_->current(), cmd_, welds_};
  }
  void follow(const Plan& plan, double t0);
  void applyGraspFlags(const TrajectorySample& s);
  void close(int arm, int grasp);
  // A closure under the grasp-error model: the grasp really caught (or a miss), observed.
  void closeUnderNoise(int arm, int grasp);
  // Whether no handoff of the plan in force follows the motion now playing.
  bool lastClosure() const;
  Observation observe(int arm, const Pose& true_grasp, bool afresh);
  // The grasp arm's last closure was meant to make: what an observer looks for.
  Pose& meant(int arm) { return meant_[arm - 1]; }
  void endMotions();
  // After the step from `t`: SimulationDiverged when MuJoCo found the state bad (and reset it).
  void checkDivergence(double t) const;
  const SceneModel& sc_;
  mjModel* m_;
  mjData* d_;
  const GraspSet& grasps_;
  const std::vector<Monitor*>& monitors_;
  const ExecutionHooks& hooks_;
  GraspWelds welds_;
  const Plan* plan_ = nullptr;  // in force
  Timeline tl_;
  std::unique_ptr<TrajectoryController> controller_;
  ArmCommand cmd_[2];
  ArmsState welded_;  // the grasp each arm's weld was told to hold (-1: none)
  Pose meant_[2] = {Pose::Identity(), Pose::Identity()};
  size_t next_frame_ = 0, next_end_ = 0, motions_before_ = 0;
  const Plan* pending_ = nullptr;  // a rest to follow, given mid-step
};

void Playback::follow(const Plan& plan, double t0) {
  motions_before_ += tl_.motion_ends.size() > next_end_ ? next_end_ : tl_.motion_ends.size();
  plan_ = &plan;
  tl_ = Timeline::of(plan, t0, motions_before_);
  controller_ = std::make_unique<TrajectoryController>(sc_, tl_);
  next_frame_ = next_end_ = 0;
  // The rest starts where the run is: its first sample's grasps are the welds' already.
  for (int arm : kArmNumbers) welded_.graspOf(arm) = tl_.samples.front().graspOf(arm);
  for (Monitor* mon : monitors_) mon->replanned(plan, t0);
}

void Playback::start(const Plan& plan) {
  plan_ = &plan;
  tl_ = Timeline::of(plan);
  controller_ = std::make_unique<TrajectoryController>(sc_, tl_);
  // Start exactly on the plan: arms at the first sample, the needle where its holder puts it
  // (the grasp it really holds, under a grasp-error model).
  const TrajectorySample& first = tl_.samples.front();
  WorldSample s;
  static_cast<ArmsState&>(s) = first;
  const int h = first.holder();
  std::optional<Pose> held;
  if (h != 0 && hooks_.errors) held = hooks_.errors->start(grasps_[first.graspOf(h)]);
  if (h != 0)
    s.needle = heldNeedle(sc_.arm(h).base, first.joints(h),
                          held ? *held : grasps_[first.graspOf(h)].needle_in_tip);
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
  if (!held) return;
  meant(h) = grasps_[first.graspOf(h)].needle_in_tip;
  const Observation o = observe(h, *held, true);
  if (hooks_.supervisor)
    pending_ = hooks_.supervisor->started(o, controller_->current(), d_->time, *this);
}

Observation Playback::observe(int arm, const Pose& true_grasp, bool afresh) {
  if (!hooks_.observer) return Observation{arm, d_->time, true, true_grasp};
  return hooks_.observer->observe(LookAt{d_, &sc_, arm, true_grasp, meant(arm), afresh});
}

Observation Playback::look(int arm, bool afresh) {
  const std::optional<Pose>& held = welds_.held(arm);
  const Pose in_tip =
      held ? *held : sitePose(d_, sc_.arm(arm).tip_site).inverse() * bodyPose(d_, sc_.needleBody());
  return observe(arm, in_tip, afresh);
}

bool Playback::lastClosure() const {
  const Motion* now = tl_.motion_of[controller_->index()];
  for (const Motion* m = now + 1; m < plan_->motions.data() + plan_->motions.size(); ++m)
    if (m->closesJaws()) return false;
  return true;
}

void Playback::closeUnderNoise(int arm, int grasp) {
  const Pose in_tip =
      sitePose(d_, sc_.arm(arm).tip_site).inverse() * bodyPose(d_, sc_.needleBody());
  const bool in_tissue = tl_.motion_of[controller_->index()]->inTissue();
  // A weld a test's fault hook refuses is a miss, as the model's own are.
  const bool allowed = !hooks_.faults || hooks_.faults->weldEngages(arm, d_->time);
  const std::optional<Pose> got =
      allowed ? hooks_.errors->close(grasps_[grasp], in_tip, lastClosure(), in_tissue)
              : hooks_.errors->missed();
  std::optional<Observation> o;
  if (got) {
    welds_.hold(arm, d_, *got);
    meant(arm) = grasps_[grasp].needle_in_tip;
    o = observe(arm, *got, true);
  }
  if (!hooks_.supervisor) return;
  pending_ = hooks_.supervisor->closed(arm, got ? Closure::kCaught : Closure::kMissed,
                                       o ? &*o : nullptr, controller_->current(), d_->time, *this);
}

void Playback::close(int arm, int grasp) {
  if (hooks_.errors) return closeUnderNoise(arm, grasp);
  const bool allowed = !hooks_.faults || hooks_.faults->weldEngages(arm, d_->time);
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
  // A needle no arm holds in a re-grip is the tissue's: held where the jaws left it, until jaws
  // really take it (a re-grip that misses leaves it in the tissue).
  if (s.holder() == 0 && s.needle)
    welds_.holdInTissue(d_);
  else if (welds_.on(1) || welds_.on(2))
    welds_.releaseTissue();
}

// Under a grasp-error model, each motion's end settles a caught grasp and asks the supervisor.
void Playback::endMotions() {
  while (hooks_.errors && !pending_ && next_end_ < tl_.motion_ends.size() &&
         d_->time >= tl_.motion_ends[next_end_].first) {
    ++next_end_;
    welds_.settle(d_);
    if (!hooks_.supervisor) continue;
    // The motion's last sample, which the rest starts from.
    const double end = tl_.motion_ends[next_end_ - 1].first;
    const auto it = std::lower_bound(tl_.samples.begin(), tl_.samples.end(), end,
                                     [](const TrajectorySample& s, double t) { return s.t < t; });
    const TrajectorySample& at = it != tl_.samples.end() ? *it : controller_->current();
    pending_ = hooks_.supervisor->motionEnded(at, d_->time, *this);
  }
}

void Playback::checkDivergence(double t) const {
  for (const auto& [warning, what] :
       {std::make_pair(mjWARN_BADQPOS, "position"), std::make_pair(mjWARN_BADQVEL, "velocity"),
        std::make_pair(mjWARN_BADQACC, "acceleration")}) {
    const mjWarningStat& w = d_->warning[warning];
    if (w.number == 0) continue;
    char text[160];
    std::snprintf(text, sizeof(text), "a NaN, infinite or huge %s at degree of freedom %d", what,
                  w.lastinfo);
    throw SimulationDiverged(t, text);
  }
}

void Playback::play() {
  const FrameHook& frames = hooks_.frames;
  while (d_->time < tl_.samples.back().t + Executor::kSettleTime) {
    if (hooks_.stop && hooks_.stop->load(std::memory_order_relaxed)) throw Interrupted();
    const double t = d_->time;
    while (!pending_ && controller_->advance(t)) applyGraspFlags(controller_->current());
    if (pending_) {
      follow(*pending_, t);
      pending_ = nullptr;
    }
    controller_->command(t, cmd_);
    if (hooks_.faults) hooks_.faults->command(d_, sc_, controller_->current(), cmd_);
    controller_->apply(cmd_, m_, d_);
    mj_step(m_, d_);
    checkDivergence(t);
    const StepView v = view();
    for (Monitor* mon : monitors_) mon->step(v);
    while (frames && next_frame_ < tl_.key_frames.size() &&
           d_->time >= tl_.key_frames[next_frame_].first) {
      frames(tl_.key_frames[next_frame_].second, d_);
      ++next_frame_;
    }
    endMotions();
  }
}

void Playback::finish() {
  const StepView end = view();
  for (Monitor* mon : monitors_) mon->finish(end);
  if (hooks_.frames) {
    char label[32];
    std::snprintf(label, sizeof(label), "%03zu_end", motions_before_ + tl_.motion_ends.size() + 1);
    hooks_.frames(label, d_);
  }
}

}  // namespace

SimulationDiverged::SimulationDiverged(double t, const std::string& what)
    : std::runtime_error([&] {
        char text[96];
        std::snprintf(text, sizeof(text), "the simulation diverged at t = %.4f s: MuJoCo found ",
                      t);
        return std::string(text) + what +
               " and reset its state; the run ends there (a grasp error or force the physics "
               "cannot hold)";
      }()),
      t_(t) {}

Executor::Executor(std::shared_ptr<const SceneModel> scene) : scene_(std::move(scene)) {
  model_ = mj_copyModel(nullptr, scene_->model());
  data_ = mj_makeData(model_);
}

Executor::~Executor() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

double Executor::run(const Plan& plan, const GraspSet& grasps,
                     const std::vector<Monitor*>& monitors, const ExecutionHooks& hooks) {
  bool any = false;
  for (const Motion& m : plan.motions) any = any || !m.trajectory.empty();
  if (!any) return 0;
  // A run before may have switched welds or let a fault hook change the copy.
  mj_copyModel(model_, scene_->model());
  if (hooks.faults) hooks.faults->prepare(model_, *scene_);
  mj_resetData(model_, data_);
  Playback p(*scene_, model_, data_, hooks.supervisor ? hooks.supervisor->grasps() : grasps,
             monitors, hooks);
  p.start(plan);
  if (hooks.frames) hooks.frames("000_start", data_);
  p.play();
  p.finish();
  return data_->time;
}

}  // namespace nr
