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
  plan.planning_time_s = result.time_s;
  plan.tree_nodes = result.tree_nodes;
  plan.handoffs = result.handoffs();
  if (!result.path.empty())
    plan.handoffs_needed =
        handoffCount(mp.world().grasps, result.path.front().held, result.path.back().held);
  plan.waypoints = result.path;
  double t = 0;
  std::vector<WorldSample> samples;
  for (size_t i = 1; i < result.path.size(); ++i) {
    const HybridState& a = result.path[i - 1];
    const HybridState& b = result.path[i];
    Motion m;
    m.from = static_cast<int>(i - 1);
    m.to = static_cast<int>(i);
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
  return plan;
}

void appendDrive(Plan& plan, const MotionPrimitives& mp, const NeedleDrive& drive,
                 const HeldBy& holder, const VelocityLimits& limits) {
  std::vector<WorldSample> samples;
  if (mp.drive(drive, holder, &samples) != MotionFailure::kNone)
    throw std::runtime_error("the stitch's drive cannot be made for this holder");
  Motion m;
  m.type = Motion::Type::kDrive;
  m.held = holder;
  m.stitch = drive.stitch();
  m.from = static_cast<int>(plan.waypoints.size()) - 1;
  plan.waypoints.push_back(HybridState{samples.back().needle, holder});
  m.to = m.from + 1;
  const double t0 = plan.motions.empty() ? 0.0 : plan.motions.back().trajectory.back().t;
  m.trajectory = timeSamples(samples, t0, limits);
  const std::optional<TissuePad>& pad = mp.world().scene->tissuePad();
  const std::vector<double> psis = drive.samplePsis();
  for (size_t i = 0; i < m.trajectory.size(); ++i) {
    if (pad) m.trajectory[i].needle_in_tissue = pad->needleHeight(samples[i].needle) < 0;
    if (psis[i] == drive.beta()) m.events.emplace_back(m.trajectory[i].t, "tip_at_exit");
  }
  m.events.insert(m.events.begin(), std::make_pair(t0, std::string("pre_drive")));
  plan.motions.push_back(std::move(m));
}

}  // namespace nr
