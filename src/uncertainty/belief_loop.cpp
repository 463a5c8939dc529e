#include "uncertainty/belief_loop.h"

#include <chrono>

#include "plan_check/plan_checker.h"
#include "uncertainty/view_detour.h"

namespace nr {

namespace {

// One decision's world: the loop's grasps with the belief added, the world over them, and the
// believed state. Made once per decision; what a rest refers to, it holds.
struct Decision {
  Decision(const Belief& belief, const World& world, int arm, const Joints& q)
      : b(belief.believed(arm, q, world.base(arm))), world(world.scene, b.grasps) {}
  Decision(const Decision&) = delete;
  Decision& operator=(const Decision&) = delete;
  Belief::Believed b;
  World world;
};

}  // namespace

BeliefLoop::BeliefLoop(const World& world, const PlannerConfig& config, const LoopTask& task,
                       LoopSetup setup)
    : world_(world),
      config_(config),
      task_(task),
      setup_(std::move(setup)),
      belief_(world.grasps) {}

bool BeliefLoop::active() const {
  return gave_up_.empty() && (!setup_.may_replan || setup_.may_replan());
}

const Plan* BeliefLoop::started(const Observation& o, const TrajectorySample& at, double t,
                                RunView& view) {
  belief_.observed(o);
  fresh_ = true;
  tries_ = 0;
  detoured_ = 0;
  return active() ? afterMotion(at, t, true, view) : nullptr;
}

const Plan* BeliefLoop::closed(int arm, Closure c, const Observation* o, const TrajectorySample& at,
                               double t, RunView& view) {
  if (c == Closure::kCaught) {
    belief_.observed(*o);
    fresh_ = true;
    tries_ = 0;
    detoured_ = 0;
    // A closure that ends its motion (a re-grip's) is decided now: that motion's end may have
    // been passed already, and the next one is a pull that uses the grasp.
    const Motion* m = motionAt(at.t);
    const bool ends = m && at.t - t0_ >= m->trajectory.back().t - 1e-12;
    return ends && active() ? afterMotion(at, t, false, view) : nullptr;
  }
  belief_.missed(arm);
  return active() ? afterMiss(arm, at, t, view) : nullptr;
}

const Plan* BeliefLoop::motionEnded(const TrajectorySample& at, double t, RunView& view) {
  if (!active()) return nullptr;
  if (look_after_ && motionAt(at.t) == look_after_) {
    // At a detour's far end: look, and decide when it is back.
    look_after_ = nullptr;
    belief_.lookedAgain(view.look(at.holder(), false));
    fresh_ = true;
    return nullptr;
  }
  return afterMotion(at, t, false, view);
}

bool BeliefLoop::lookFromElsewhere(int arm, const TrajectorySample& at, const LoopPoint& p,
                                   double t) {
  if (!setup_.views || detoured_ >= kDetoursPerClosure || at.needle_in_tissue) return false;
  const Decision d(belief_, world_, arm, at.joints(arm));
  const MotionPrimitives mp(d.world, config_.resolution);
  std::optional<ViewDetour> detour =
      viewDetour(mp, d.b.state, *setup_.views, setup_.scene_name, detoured_ > 0);
  ++detoured_;
  if (!detour) return false;
  for (Motion& m : detour->plan.motions) m.throw_number = p.motion ? p.motion->throw_number : 0;
  // Not required: without a rest from its end, the plan in force goes on unseen.
  if (replan(arm, at.joints(arm), p, false, std::move(detour->plan), false, t) !=
      LoopOutcome::kFollow)
    return false;
  ++detours_;
  look_after_ = &current_->motions.front();
  return true;
}

const Motion* BeliefLoop::motionAt(double t) const {
  if (!current_) return nullptr;
  const double local = t - t0_;
  for (const Motion& m : current_->motions)
    if (!m.trajectory.empty() && local <= m.trajectory.back().t + 1e-12) return &m;
  return nullptr;
}

BeliefLoop::NextUse BeliefLoop::nextUse(const Motion* now, bool counting_now) const {
  if (!current_) return NextUse::kEnd;
  bool after = false;
  for (const Motion& m : current_->motions) {
    if (counting_now) after = after || &m == now;
    if (after && m.inTissue()) return NextUse::kTissue;
    if (after && m.isHandoff()) return NextUse::kHandoff;
    after = after || &m == now;
  }
  return NextUse::kEnd;
}

void BeliefLoop::lookUntilPrecise(int arm, RunView& view) {
  // Counted by looks taken, not kept: a look that sees nothing is not kept.
  for (int looked = belief_.looks(arm);
       looked < NoiseSettings::kMaxLooks &&
       belief_.pointSigma(arm) > NoiseSettings::kTissueSigmaMm / 1000;
       ++looked)
    belief_.lookedAgain(view.look(arm, false));
}

const Plan* BeliefLoop::afterMotion(const TrajectorySample& at, double t, bool start,
                                    RunView& view) {
  if (!fresh_) return nullptr;
  fresh_ = false;
  const int h = at.holder();
  if (h == 0 || at.graspOf(otherArm(h)) >= 0 || !belief_.of(h)) return nullptr;
  const Motion* now = motionAt(at.t);
  const LoopPoint p{current_, now, start};
  // Whether the closure observed was the last before the grasp is used: at the start, none of
  // the plan has run.
  const NextUse use = nextUse(now, start);
  // A grasp not seen at its closure (the other instrument was still at the needle, or the
  // jaws hid it) is looked at again now that the motion is over.
  if (!belief_.seen(h)) belief_.lookedAgain(view.look(h, false));
  if (!belief_.seen(h) && lookFromElsewhere(h, at, p, t)) return take();
  if (use == NextUse::kTissue) lookUntilPrecise(h, view);
  const bool moved = belief_.movedFrom(h, at.graspOf(h));
  LoopOutcome out = LoopOutcome::kGoOn;
  if (use == NextUse::kHandoff) {
    if (moved) out = replan(h, at.joints(h), p, false, {}, false, t);
  } else if (accepted(h, at.joints(h), p) || corrected_ >= NoiseSettings::kCorrectiveCycles) {
    // The believed grasp ends what comes next, where the task can take it so; the next use of
    // a grasp has its own corrective cycles.
    corrected_ = 0;
    if (moved) out = replan(h, at.joints(h), p, true, {}, false, t);
  } else {
    ++corrections_;
    ++corrected_;
    out = replan(h, at.joints(h), p, false, {}, false, t);
  }
  return out == LoopOutcome::kGoOn ? nullptr : take();
}

bool BeliefLoop::accepted(int arm, const Joints& q, const LoopPoint& p) const {
  const Decision d(belief_, world_, arm, q);
  return task_.accepts(d.world, d.b.state, p);
}

Plan BeliefLoop::retreatFrom(const Motion& m, int receiver, const HybridState& giver,
                             double t_close) const {
  Plan retreat;
  retreat.scene = setup_.scene_name;
  retreat.solved = true;
  retreat.waypoints = {giver, giver};
  Motion back = m;
  // The giver holds throughout; the receiver comes and goes. A tip handoff's giver holds the
  // needle in the tissue, still: the retreat stays a motion in the tissue.
  back.type = m.inTissue() ? Motion::Type::kTipHandoff : Motion::Type::kTransfer;
  if (m.inTissue() && current_) {
    // The needle as the giver's fresh look has it: on the track turned through it, from where
    // the plan had it when the hands changed (the tip, or further on in the pull).
    const Pose& planned = current_->waypoints[static_cast<size_t>(m.from)].needle;
    back.track_offset = m.track_offset * planned.inverse() * giver.needle;
  }
  back.from = 0;
  back.to = 1;
  back.held = back.giver = back.receiver = giver.held;
  back.events.clear();
  back.trajectory.clear();
  const int g = otherArm(receiver);
  for (auto s = m.trajectory.rbegin(); s != m.trajectory.rend(); ++s) {
    if (s->t > t_close + 1e-12) continue;
    TrajectorySample r = *s;
    r.t = t_close - s->t;
    // Its jaws were at the needle (closing, or about to): they may touch it as they open.
    r.atNeedle(receiver) = s->atNeedle(receiver) || s->graspOf(receiver) >= 0;
    r.graspOf(receiver) = -1;
    r.graspOf(g) = giver.held.grasp;
    back.trajectory.push_back(r);
  }
  if (!back.trajectory.empty()) retreat.motions.push_back(std::move(back));
  return retreat;
}

Plan BeliefLoop::againInTissue(const Motion& m, const HybridState& held, int arm) const {
  // The jaws close at the re-grip's last sample.
  const std::vector<TrajectorySample>& tr = m.trajectory;
  const size_t close = tr.size() - 1;
  // The approach: back over the jaws closing, then along the tool axis with the jaws open, to
  // where they had opened at the pre-grasp (going back, the jaws never narrow until there).
  size_t in = close;
  while (in > 0 && tr[in - 1].atNeedle(arm) && tr[in - 1].jawOf(arm) >= tr[in].jawOf(arm) - 1e-9)
    --in;
  if (tr[close].graspOf(arm) < 0 || in == close || tr[in].jawOf(arm) <= tr[close].jawOf(arm))
    return {};
  Motion again = m;
  again.giver = again.held = again.receiver = m.receiver;
  again.from = 0;
  again.to = 1;
  again.events.clear();
  again.trajectory = {tr[close]};
  again.trajectory.front().t = 0;
  auto add = [&](size_t k, double dt) {
    TrajectorySample s = tr[k];
    s.t = again.trajectory.back().t + dt;
    again.trajectory.push_back(s);
  };
  for (size_t k = close; k-- > in;) add(k, tr[k + 1].t - tr[k].t);            // out, opening
  for (size_t k = in + 1; k < tr.size(); ++k) add(k, tr[k].t - tr[k - 1].t);  // in, closing
  Plan plan;
  plan.scene = setup_.scene_name;
  plan.solved = true;
  plan.waypoints = {held, held};
  plan.motions.push_back(std::move(again));
  return plan;
}

const Plan* BeliefLoop::retakeInTissue(int arm, const Motion& m, double t) {
  // Every try backs out along the re-grip's own approach (a try's motion goes out and in).
  if (tries_ == 0) {
    retake_ = m;
    retake_held_ = current_->waypoints[static_cast<size_t>(m.to)];
  }
  if (++tries_ >= NoiseSettings::kTriesPerHandoff) {
    gave_up_ = "PSM" + std::to_string(arm) + " missed the needle " + std::to_string(tries_) +
               " times at one re-grip in the tissue";
    return nullptr;
  }
  Plan rest = againInTissue(retake_, retake_held_, arm);
  if (rest.motions.empty()) {
    gave_up_ = "PSM" + std::to_string(arm) + " missed a re-grip with no approach to back out along";
    return nullptr;
  }
  // The grasp the re-grip aimed at, taken: the task's rest from there, as planned.
  const auto t0 = std::chrono::steady_clock::now();
  RegraspPlanner planner(world_, config_);
  const RestRequest request{world_,
                            planner,
                            rest.waypoints.back(),
                            LoopPoint{current_, &m, false},
                            true,
                            setup_.time_limit_s,
                            setup_.plan_seed + static_cast<unsigned>(replans_ + 1),
                            setup_.stop};
  const RestResult made = task_.rest(request, rest);
  replans_ += made.solves;
  SceneQuery query(world_.scene);
  const PlanCheck check =
      made.status == RestStatus::kMade ? checkPlan(world_, query, rest) : PlanCheck{};
  replan_time_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (made.status != RestStatus::kMade || !check.ok) {
    ++replans_failed_;
    gave_up_ = made.status == RestStatus::kMade
                   ? "a re-grip retried in the tissue failed its check: " + check.failures.front()
               : made.status == RestStatus::kFailed
                   ? "no rest after a re-grip retried in the tissue: " + made.why
                   : "the task has no rest after a re-grip retried in the tissue";
    return nullptr;
  }
  follow(std::move(rest), t);
  return take();
}

const Plan* BeliefLoop::afterMiss(int receiver, const TrajectorySample& at, double t,
                                  RunView& view) {
  const Motion* m = motionAt(at.t);
  if (m && m->type == Motion::Type::kRegrip && m->holder_during == 0)
    return retakeInTissue(receiver, *m, t);
  const int giver = otherArm(receiver);
  if (!m || at.graspOf(giver) < 0 || !belief_.of(giver)) return nullptr;
  // The receiver opens and backs off along its approach; the giver holds on, observed afresh (the
  // receiver's jaws may have moved the wire in the giver's: the looks before do not count).
  belief_.observed(view.look(giver, true));
  const Joints& q = m->trajectory.front().joints(giver);
  const Decision d(belief_, world_, giver, q);
  Plan retreat = retreatFrom(*m, receiver, d.b.state, at.t - t0_);
  if (retreat.motions.empty()) return nullptr;
  if (++tries_ >= NoiseSettings::kTriesPerHandoff) {
    gave_up_ = "PSM" + std::to_string(receiver) + " missed the needle " + std::to_string(tries_) +
               " times at one handoff";
    belief_.adopt(d.b.grasps);
    follow(std::move(retreat), t);
    return take();
  }
  // Without a rest the giver would let go of a needle nobody holds: this replan is required.
  const LoopOutcome out =
      replan(giver, q, LoopPoint{current_, m, false}, false, std::move(retreat), true, t);
  return out == LoopOutcome::kGoOn ? nullptr : take();
}

LoopOutcome BeliefLoop::replan(int arm, const Joints& q, const LoopPoint& p, bool keep, Plan prefix,
                               bool required, double t) {
  const auto t0 = std::chrono::steady_clock::now();
  const Decision d(belief_, world_, arm, q);
  RegraspPlanner planner(d.world, config_);
  Plan rest = std::move(prefix);
  const size_t before = rest.motions.size();
  if (before == 0) {
    rest.scene = setup_.scene_name;
    rest.solved = true;
  }
  const RestRequest request{d.world,
                            planner,
                            d.b.state,
                            p,
                            keep,
                            setup_.time_limit_s,
                            setup_.plan_seed + static_cast<unsigned>(replans_ + 1),
                            setup_.stop};
  const RestResult made = task_.rest(request, rest);
  replans_ += made.solves;
  LoopOutcome out = LoopOutcome::kGoOn;
  if (made.status == RestStatus::kMade) {
    // A rest is re-checked as every plan is before it runs.
    SceneQuery query(d.world.scene);
    const PlanCheck check = checkPlan(d.world, query, rest);
    if (check.ok) {
      belief_.adopt(d.b.grasps);
      follow(std::move(rest), t);
      out = LoopOutcome::kFollow;
    } else {
      rest.motions.resize(before);
      out = fail("a replanned rest failed its check: " + check.failures.front(), required,
                 std::move(rest), d.b.grasps, t);
    }
  } else if (made.status == RestStatus::kFailed || required) {
    rest.motions.resize(before);
    out = fail(made.status == RestStatus::kFailed ? made.why : "the task has no rest from here",
               required, std::move(rest), d.b.grasps, t);
  }
  replan_time_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

LoopOutcome BeliefLoop::fail(const std::string& why, bool required, Plan prefix,
                             const GraspSet& grasps, double t) {
  ++replans_failed_;
  if (!required) return LoopOutcome::kGoOn;  // the plan in force goes on
  gave_up_ = why;
  if (prefix.motions.empty()) return LoopOutcome::kGaveUp;
  belief_.adopt(grasps);
  follow(std::move(prefix), t);
  return LoopOutcome::kGaveUp;
}

const Plan* BeliefLoop::take() {
  const Plan* rest = next_;
  next_ = nullptr;
  return rest;
}

void BeliefLoop::follow(Plan rest, double t) {
  rests_.push_back(std::move(rest));
  current_ = &rests_.back();
  next_ = current_;
  t0_ = t;
}

}  // namespace nr
