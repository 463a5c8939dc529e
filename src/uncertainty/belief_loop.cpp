#include "uncertainty/belief_loop.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "grasps/grasp_capture.h"
#include "planning/plan_builder.h"
#include "world/plan_checker.h"
#include "world/stitch.h"

namespace nr {
namespace {

constexpr double kRadToDeg = 57.295779513082320876;

// The rest a loop gives must start where the run is: the same joints to IK's rounding.
constexpr double kJoinRad = 1e-6;

bool within(const GraspDifference& d, double mm, double deg) {
  return d.slide_m * 1000 <= mm && d.roll_rad * kRadToDeg <= deg;
}

}  // namespace

BeliefLoop::BeliefLoop(const World& world, const PlannerConfig& config, const LoopTask& task,
                       LoopSetup setup)
    : world_(world),
      config_(config),
      task_(task),
      setup_(std::move(setup)),
      grasps_(world.grasps),
      draws_(setup_.noise, setup_.seed) {
  r_.grasp_noise[0] = setup_.noise.grasp_mm;
  r_.grasp_noise[1] = setup_.noise.grasp_deg;
  r_.observe_noise[0] = setup_.noise.observe_mm;
  r_.observe_noise[1] = setup_.noise.observe_deg;
  r_.perturbation_rad = setup_.noise.perturbation_rad;
  r_.closed_loop = setup_.noise.closed_loop;
}

VerifyTolerances BeliefLoop::tolerances() const {
  VerifyTolerances t = VerifyTolerances::underNoise();
  if (task_.drive) t.judge_final_grasp = false;
  return t;
}

std::optional<Pose> BeliefLoop::close(int arm, int aimed, bool start, const mjData* d) {
  const int index = r_.closures++;
  Pose taken = grasps_[aimed].needle_in_tip;
  if (!start) {
    const SceneModel& sc = *world_.scene;
    const Pose in_tip = sitePose(d, sc.arm(arm).tip_site).inverse() * bodyPose(d, sc.needleBody());
    const std::optional<Pose> caught = capturedGrasp(grasps_[aimed], in_tip);
    if (!caught) {
      ++r_.misses;
      truth_(arm).reset();
      return std::nullopt;
    }
    taken = *caught;
  }
  const auto [slide, roll] = draws_.closure(index, !start && lastClosure(d->time, false));
  truth_(arm) = offsetGrasp(taken, slide, roll);
  const auto [o_slide, o_roll] = draws_.observation();
  belief_(arm) = offsetGrasp(*truth_(arm), o_slide, o_roll);
  const GraspDifference e = graspDifference(*truth_(arm), *belief_(arm));
  r_.max_belief_error_mm = std::max(r_.max_belief_error_mm, e.slide_m * 1000);
  r_.max_belief_error_deg = std::max(r_.max_belief_error_deg, e.roll_rad * kRadToDeg);
  fresh_ = true;
  tries_ = 0;
  return truth_(arm);
}

const Plan* BeliefLoop::next(RunMoment moment, int arm, const TrajectorySample& at,
                             const mjData* d) {
  if (!setup_.noise.closed_loop || !r_.gave_up.empty()) return nullptr;
  if (setup_.may_replan && !setup_.may_replan()) return nullptr;
  if (moment == RunMoment::kClosure) return truth_(arm) ? nullptr : afterMiss(arm, at, d);
  return afterMotion(at, d, moment == RunMoment::kStart);
}

bool BeliefLoop::beliefMoved(int arm, int assumed) const {
  const GraspDifference e = graspDifference(grasps_[assumed].needle_in_tip, *belief_(arm));
  return !within(e, NoiseSettings::kReplanMm, NoiseSettings::kReplanDeg);
}

const Plan* BeliefLoop::afterMotion(const TrajectorySample& at, const mjData* d, bool start) {
  if (!fresh_) return nullptr;
  fresh_ = false;
  const int h = at.holder();
  if (h == 0 || at.graspOf(otherArm(h)) >= 0 || !belief_(h)) return nullptr;
  // Whether the closure observed was the plan's last: at the start, none of the plan has run.
  if (!lastClosure(at.t, start)) {
    if (!beliefMoved(h, at.graspOf(h))) return nullptr;
    return replan(believed(h, at.joints(h)), std::nullopt, {}, d, false);
  }
  const bool moved = beliefMoved(h, at.graspOf(h));
  const HybridState b = believed(h, at.joints(h));
  const HybridState end_here{task_.goal.needle, b.held};  // the believed grasp ends the task
  if (task_.drive) {
    World w(world_.scene, grasps_);
    if (DriveChecker(w, config_.resolution).check(*task_.drive, b.held).feasible)
      return moved ? replan(b, end_here, {}, d, false) : nullptr;
  } else {
    const HeldBy& want = task_.goal.held;
    const GraspDifference e = graspDifference(grasps_[want.grasp].needle_in_tip, *belief_(h));
    const VerifyTolerances tol = VerifyTolerances::underNoise();
    const bool ends_it = h == want.arm && e.sector == grasps_.sector(want.grasp) &&
                         within(e, tol.final_slide_m * 1000, tol.final_roll_deg);
    // The believed grasp ends the task where its holder can take the goal pose with it (its
    // joints there may pass a limit the planned grasp's do not: then the plan goes on as is).
    if (ends_it || r_.corrections >= NoiseSettings::kCorrectiveCycles)
      return moved && h == want.arm && standsAt(end_here) ? replan(b, end_here, {}, d, false)
                                                          : nullptr;
  }
  if (r_.corrections >= NoiseSettings::kCorrectiveCycles) return nullptr;
  ++r_.corrections;
  return replan(b, std::nullopt, {}, d, false);
}

bool BeliefLoop::standsAt(const HybridState& s) const {
  World w(world_.scene, grasps_);
  return w.checkState(s.needle, s.held, false, nullptr, 0.0).ok();
}

HybridState BeliefLoop::believed(int arm, const Joints& q) {
  const int extra = grasps_.addExtra(*belief_(arm));
  return HybridState{heldNeedle(world_.base(arm), q, grasps_[extra]), HeldBy{arm, extra}};
}

const Plan* BeliefLoop::afterMiss(int receiver, const TrajectorySample& at, const mjData* d) {
  const Motion* m = motionAt(at.t);
  const int giver = otherArm(receiver);
  if (!m || at.graspOf(giver) < 0 || !truth_(giver)) return nullptr;
  // The receiver opens and backs off along its approach; the giver holds on, observed afresh.
  const auto [o_slide, o_roll] = draws_.observation();
  belief_(giver) = offsetGrasp(*truth_(giver), o_slide, o_roll);
  const HybridState b = believed(giver, m->trajectory.front().joints(giver));
  Plan retreat;
  retreat.scene = setup_.scene_name;
  retreat.solved = true;
  retreat.waypoints = {b, b};
  Motion back = *m;
  back.type = Motion::Type::kTransfer;  // the giver holds throughout; the receiver comes and goes
  back.from = 0;
  back.to = 1;
  back.held = back.giver = b.held;
  back.events.clear();
  back.trajectory.clear();
  const double t_close = at.t - t0_;
  for (auto s = m->trajectory.rbegin(); s != m->trajectory.rend(); ++s) {
    if (s->t > t_close + 1e-12) continue;
    TrajectorySample r = *s;
    r.t = t_close - s->t;
    // Its jaws were at the needle (closing, or about to): they may touch it as they open.
    r.atNeedle(receiver) = s->atNeedle(receiver) || s->graspOf(receiver) >= 0;
    r.graspOf(receiver) = -1;
    r.graspOf(giver) = b.held.grasp;
    back.trajectory.push_back(r);
  }
  if (back.trajectory.empty()) return nullptr;
  retreat.motions.push_back(std::move(back));
  if (++tries_ >= NoiseSettings::kTriesPerHandoff) {
    r_.gave_up = "PSM" + std::to_string(receiver) + " missed the needle " + std::to_string(tries_) +
                 " times at one handoff";
    return follow(std::move(retreat), d);
  }
  // Without a rest the giver would let go of a needle nobody holds: this replan is required.
  return replan(b, std::nullopt, std::move(retreat), d, true);
}

const Plan* BeliefLoop::replan(const HybridState& from, const std::optional<HybridState>& goal,
                               Plan prefix, const mjData* d, bool required) {
  const auto t0 = std::chrono::steady_clock::now();
  const Plan* rest = plan(from, goal ? *goal : task_.goal, std::move(prefix), required, d);
  r_.replan_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rest;
}

const Plan* BeliefLoop::plan(const HybridState& from, const HybridState& to, Plan rest,
                             bool required, const mjData* d) {
  World w(world_.scene, grasps_);
  // Ends the planner could not stand on (as a problem's, they may touch, nothing more) would
  // only run out its time: say why instead.
  for (const auto& [end, name] : {std::make_pair(&from, "from"), std::make_pair(&to, "to")}) {
    const SampleCheck c = w.checkState(end->needle, end->held, false, nullptr, 0.0);
    if (!c.ok())
      return failed(std::string("no plan ") + name + " the believed state of " +
                        holderName(end->held) + ": " + c.describe(),
                    required, std::move(rest), d);
  }
  RegraspPlanner planner(w, config_);
  const PlanningResult result =
      planner.solve(from, to, setup_.time_limit_s,
                    setup_.plan_seed + static_cast<unsigned>(r_.replans + 1), setup_.stop);
  ++r_.replans;
  if (!result.solved)
    return failed("no plan from the believed grasp " + holderName(from.held), required,
                  std::move(rest), d);
  const size_t prefix = rest.motions.size();
  if (prefix == 0) {
    rest.scene = setup_.scene_name;
    rest.solved = true;
  }
  appendRegrasp(rest, planner.primitives(), result);
  if (task_.drive) appendDrive(rest, planner.primitives(), *task_.drive, to.held);
  // A rest is re-checked as every plan is before it runs.
  const PlanCheck check = checkPlan(w, rest);
  if (check.ok) return follow(std::move(rest), d);
  rest.motions.resize(prefix);
  return failed("a replanned rest failed its check: " + check.failures.front(), required,
                std::move(rest), d);
}

const Plan* BeliefLoop::failed(const std::string& why, bool required, Plan prefix,
                               const mjData* d) {
  ++r_.replans_failed;
  if (!required) return nullptr;  // the plan in force goes on
  r_.gave_up = why;
  return prefix.motions.empty() ? nullptr : follow(std::move(prefix), d);
}

const Plan* BeliefLoop::follow(Plan rest, const mjData* d) {
  rests_.push_back(std::move(rest));
  current_ = &rests_.back();
  t0_ = d->time;
  return current_;
}

const Motion* BeliefLoop::motionAt(double t) const {
  if (!current_) return nullptr;
  const double local = t - t0_;
  for (const Motion& m : current_->motions)
    if (!m.trajectory.empty() && local <= m.trajectory.back().t + 1e-12) return &m;
  return nullptr;
}

bool BeliefLoop::lastClosure(double t, bool counting_now) const {
  if (!current_) return true;
  const Motion* now = motionAt(t);
  bool after = false;
  for (const Motion& m : current_->motions) {
    if (counting_now) after = after || &m == now;
    if (after && m.isHandoff()) return false;
    after = after || &m == now;
  }
  return true;
}

UncertaintyReport BeliefLoop::report(const Verdict& v) const {
  UncertaintyReport r = r_;
  r.final_grasp_error_mm = v.final_grasp_error_mm;
  r.final_grasp_error_deg = v.final_grasp_error_deg;
  r.dropped = v.needle_dropped;
  for (const std::string& f : v.failures)
    r.dropped = r.dropped || f.rfind("no gripper held", 0) == 0;
  return r;
}

}  // namespace nr
