#include "planning/plan_builder.h"

#include <algorithm>
#include <stdexcept>

namespace nr {

std::vector<TrajectorySample> timeSamples(const std::vector<WorldSample>& samples, double t0,
                                          const VelocityLimits& limits) {
  // At least 2 ms between samples so the servos' velocity feed-forward stays bounded.
  constexpr double kMinStep = 0.002;
  std::vector<TrajectorySample> out;
  out.reserve(samples.size());
  double t = t0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const WorldSample& s = samples[i];
    if (i > 0) {
      const WorldSample& p = samples[i - 1];
      double dt = kMinStep;
      for (int a = 0; a < 2; ++a) {
        for (int j = 0; j < 6; ++j)
          dt = std::max(dt, std::abs(s.q[a][j] - p.q[a][j]) / limits.of(j));
        dt = std::max(dt, std::abs(s.jaw[a] - p.jaw[a]) / limits.jaw);
      }
      t += dt;
    }
    TrajectorySample ts;
    static_cast<ArmsState&>(ts) = s;
    ts.t = t;
    out.push_back(ts);
  }
  return out;
}

Plan buildPlan(const MotionPrimitives& mp, const PlanningResult& result, const std::string& scene,
               const VelocityLimits& limits) {
  Plan plan;
  plan.scene = scene;
  plan.solved = result.solved;
  appendRegrasp(plan, mp, result, limits);
  return plan;
}

void appendRegrasp(Plan& plan, const MotionPrimitives& mp, const PlanningResult& result,
                   const VelocityLimits& limits) {
  plan.planning_time_s += result.time_s;
  plan.tree_nodes += result.tree_nodes;
  plan.handoffs += result.handoffs();
  if (!result.path.empty())
    plan.handoffs_needed +=
        handoffCount(mp.world().grasps, result.path.front().held, result.path.back().held);
  // The path's first waypoint is the plan's last when the plan goes on from there.
  const int first = plan.waypoints.empty() ? 0 : static_cast<int>(plan.waypoints.size()) - 1;
  plan.waypoints.insert(plan.waypoints.end(),
                        result.path.begin() + (plan.waypoints.empty() ? 0 : 1), result.path.end());
  double t = endTime(plan);
  std::vector<WorldSample> samples;
  for (size_t i = 1; i < result.path.size(); ++i) {
    const HybridState& a = result.path[i - 1];
    const HybridState& b = result.path[i];
    Motion m;
    m.from = first + static_cast<int>(i - 1);
    m.to = m.from + 1;
    samples.clear();
    MotionFailure f;
    if (a.held == b.held) {
      m.type = Motion::Type::kTransfer;
      m.held = a.held;
      f = mp.transfer(a.needle, b.needle, a.held, &samples);
    } else {
      m.type = Motion::Type::kHandoff;
      m.giver = a.held;
      m.receiver = b.held;
      f = mp.handoff(a.needle, a.held, b.held, &samples,
                     i - 1 < result.routes.size() ? result.routes[i - 1] : HandoffRoute{});
    }
    if (f != MotionFailure::kNone)
      throw std::runtime_error("step " + std::to_string(i) + " of the path is not a valid motion");
    m.trajectory = timeSamples(samples, t, limits);
    t = m.trajectory.back().t;
    plan.motions.push_back(std::move(m));
  }
}

namespace {

// Appends motion `m` made of `samples` (the needle on `drive`'s circle or leaving it), timed
// from the plan's end and ending at waypoint `end`; samples with part of the needle below the
// surface are marked `needle_in_tissue`. Returns the motion as appended.
Motion& appendOnCircle(Plan& plan, const MotionPrimitives& mp, Motion m,
                       const std::vector<WorldSample>& samples, const HybridState& end,
                       const VelocityLimits& limits) {
  m.from = static_cast<int>(plan.waypoints.size()) - 1;
  m.to = m.from + 1;
  plan.waypoints.push_back(end);
  m.trajectory = timeSamples(samples, endTime(plan), limits);
  const std::optional<TissuePad>& pad = mp.world().scene->tissuePad();
  for (size_t i = 0; i < m.trajectory.size(); ++i) {
    if (pad) m.trajectory[i].needle_in_tissue = pad->needleHeight(samples[i].needle) < 0;
    if (samples[i].holder() == 0) m.trajectory[i].needle = samples[i].needle;
  }
  plan.motions.push_back(std::move(m));
  return plan.motions.back();
}

Motion onCircle(Motion::Type type, const NeedleDrive& drive) {
  Motion m;
  m.type = type;
  m.stitch = drive.stitch();
  m.psi_out = drive.psiOut();
  m.track_offset = drive.offset();
  return m;
}

}  // namespace

double endTime(const Plan& plan) {
  return plan.motions.empty() ? 0.0 : plan.motions.back().trajectory.back().t;
}

void appendDrive(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                 const HeldBy& holder, const VelocityLimits& limits) {
  std::vector<WorldSample> samples;
  if (mp.drive(drive, holder, &samples) != MotionFailure::kNone)
    throw std::runtime_error("the stitch's drive cannot be made for this holder");
  Motion m = onCircle(Motion::Type::kDrive, drive);
  m.held = holder;
  Motion& made = appendOnCircle(plan, mp, std::move(m), samples,
                                HybridState{samples.back().needle, holder}, limits);
  const std::vector<double> psis = drive.samplePsis();
  for (size_t i = 0; i < made.trajectory.size(); ++i)
    if (psis[i] == drive.beta()) made.events.emplace_back(made.trajectory[i].t, "tip_at_exit");
  made.events.insert(made.events.begin(),
                     std::make_pair(made.trajectory.front().t, std::string("pre_drive")));
}

void appendTipHandoff(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                      const HeldBy& driver, const HeldBy& puller, const HandoffRoute& route,
                      const VelocityLimits& limits) {
  appendTipHandoffAt(plan, mp, drive, drive.needleAt(drive.psiEnd()), driver, puller, route,
                     limits);
}

void appendTipHandoffAt(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                        const Pose& at, const HeldBy& driver, const HeldBy& puller,
                        const HandoffRoute& route, const VelocityLimits& limits) {
  std::vector<WorldSample> samples;
  if (mp.handoff(at, driver, puller, &samples, route, nullptr, &drive) != MotionFailure::kNone)
    throw std::runtime_error("the throw's tip handoff cannot be made for these holders");
  Motion m = onCircle(Motion::Type::kTipHandoff, drive);
  m.held = m.receiver = puller;
  m.giver = driver;
  Motion& made = appendOnCircle(plan, mp, std::move(m), samples, HybridState{at, puller}, limits);
  if (const std::optional<double> both = bothHoldingMidpoint(made))
    made.events.emplace_back(*both, "tip_handoff");
}

void appendPull(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                const HeldBy& puller, const VelocityLimits& limits) {
  std::vector<WorldSample> samples;
  if (mp.pull(drive, puller, &samples) != MotionFailure::kNone)
    throw std::runtime_error("the throw's pull cannot be made for this holder");
  Motion m = onCircle(Motion::Type::kPull, drive);
  m.held = puller;
  Motion& made = appendOnCircle(plan, mp, std::move(m), samples,
                                HybridState{samples.back().needle, puller}, limits);
  made.events.emplace_back(made.trajectory.back().t, "pulled");
}

void appendPullPart(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                    const HeldBy& holder, double psi_from, double psi_to,
                    const VelocityLimits& limits) {
  if (psi_from == drive.psiEnd() && psi_to == drive.psiPull())
    return appendPull(plan, mp, drive, holder, limits);
  std::vector<WorldSample> samples;
  if (mp.pullPart(drive, holder, psi_from, psi_to, &samples) != MotionFailure::kNone ||
      samples.empty())
    throw std::runtime_error("the throw's pull part cannot be made for this holder");
  Motion m = onCircle(Motion::Type::kPull, drive);
  m.held = holder;
  m.psi_from = psi_from;
  m.psi_to = psi_to;
  Motion& made = appendOnCircle(plan, mp, std::move(m), samples,
                                HybridState{samples.back().needle, holder}, limits);
  if (psi_to == drive.psiPull()) made.events.emplace_back(made.trajectory.back().t, "pulled");
}

void appendRegrip(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                  const Pose& needle, const HeldBy& from, const HeldBy& to,
                  const std::vector<Joints>& route, const VelocityLimits& limits) {
  std::vector<WorldSample> samples;
  if (from.arm != to.arm || mp.regrip(drive, needle, from.arm, from.grasp, to.grasp, &samples,
                                      route) != MotionFailure::kNone)
    throw std::runtime_error("the throw's re-grip cannot be made for these grasps");
  Motion m = onCircle(Motion::Type::kRegrip, drive);
  m.giver = from;
  m.held = m.receiver = to;
  m.holder_during = 0;
  Motion& made = appendOnCircle(plan, mp, std::move(m), samples, HybridState{needle, to}, limits);
  for (const TrajectorySample& s : made.trajectory)
    if (s.holder() == 0 && s.jawOf(to.arm) == 0) {  // closed, between the grasps
      made.events.emplace_back(s.t, "regrip");
      break;
    }
}

MotionFailure tightenSamples(const MotionPrimitives& mp, const Pose& at, const HeldBy& held,
                             double draw_m, std::vector<WorldSample>* samples) {
  const std::optional<TissuePad>& pad = mp.world().scene->tissuePad();
  if (!pad) return MotionFailure::kUnreachable;  // no pad to draw away from
  Pose away = at;
  away.translation() += draw_m * pad->normal;
  std::vector<WorldSample> back;
  samples->clear();
  MotionFailure f = mp.transfer(at, away, held, samples);
  if (f == MotionFailure::kNone) f = mp.transfer(away, at, held, &back);
  if (f != MotionFailure::kNone) return f;
  samples->insert(samples->end(), back.begin() + 1, back.end());
  return f;
}

void appendTighten(Plan& plan, const HeldBy& held, const std::vector<WorldSample>& samples,
                   const VelocityLimits& limits) {
  Motion m;
  m.type = Motion::Type::kTighten;
  m.held = held;
  m.from = static_cast<int>(plan.waypoints.size()) - 1;
  m.to = m.from + 1;
  plan.waypoints.push_back(HybridState{samples.back().needle, held});
  m.trajectory = timeSamples(samples, endTime(plan), limits);
  size_t far = 0;  // the draw's end: the sample furthest from where it starts
  for (size_t i = 1; i < samples.size(); ++i)
    if ((samples[i].needle.translation() - samples[0].needle.translation()).norm() >
        (samples[far].needle.translation() - samples[0].needle.translation()).norm())
      far = i;
  m.events.emplace_back(m.trajectory[far].t, "tightened");
  plan.motions.push_back(std::move(m));
}

}  // namespace nr
