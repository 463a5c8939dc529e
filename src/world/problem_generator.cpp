#include "world/problem_generator.h"

#include <cmath>
#include <stdexcept>

namespace nr {

ProblemGenerator::ProblemGenerator(const World& ctx, unsigned seed, GeneratorParams params)
    : ctx_(ctx), rng_(seed), params_(params) {}

StateSpec ProblemGenerator::drawState(int arm, const std::function<bool(int)>& grasp_ok) {
  std::uniform_int_distribution<int> grasp_dist(0, ctx_.grasps.plannable() - 1);
  for (int draw = 0; draw < params_.max_draws; ++draw) {
    int grasp;
    do grasp = grasp_dist(rng_);
    while (!grasp_ok(grasp));
    const Joints q = PsmKinematics::uniformWithinLimits(rng_);
    const Pose needle = ctx_.needleFromJoints(arm, q, grasp);
    if (needle.translation().norm() > params_.workspace_radius_m) continue;
    if (!ctx_.check(ctx_.holding(HeldBy{arm, grasp}, q, needle)).ok()) continue;
    StateSpec s;
    s.arm = arm;
    s.grasp = grasp;
    s.joints = q;
    return s;
  }
  throw std::runtime_error("problem generator: no valid state found in the workspace");
}

Problem ProblemGenerator::generate(int handoffs) {
  if (handoffs < 1 || handoffs > 3) throw std::invalid_argument("handoffs must be 1, 2 or 3");
  Problem p;
  p.scene = ctx_.scene->path();
  const int start_arm = std::uniform_int_distribution<int>(1, 2)(rng_);
  p.start = drawState(start_arm, [](int) { return true; });
  const int s_sector = ctx_.grasps.sector(p.start.grasp);
  const int goal_arm = handoffs == 2 ? start_arm : otherArm(start_arm);
  p.goal = drawState(goal_arm, [&](int g) {
    const int s = ctx_.grasps.sector(g);
    return handoffs == 3 ? s == s_sector : s != s_sector;
  });
  p.seed = static_cast<unsigned>(rng_());
  return p;
}

Eigen::Vector3d ProblemGenerator::drawOnPad(const TissuePad& pad, double r) {
  std::uniform_real_distribution<double> unit(0, 1);
  // Uniform over the disc: the radius goes as the square root of a uniform draw.
  const double at_r = r * std::sqrt(unit(rng_));
  const double at = 2 * M_PI * unit(rng_);
  return pad.top + at_r * (std::cos(at) * pad.axes.col(0) + std::sin(at) * pad.axes.col(1));
}

Eigen::Vector3d ProblemGenerator::drawDirection(const TissuePad& pad) {
  const double dir = 2 * M_PI * std::uniform_real_distribution<double>(0, 1)(rng_);
  return std::cos(dir) * pad.axes.col(0) + std::sin(dir) * pad.axes.col(1);
}

Problem ProblemGenerator::generateStitch(const StitchDrawParams& params) {
  const std::optional<TissuePad>& pad = ctx_.scene->tissuePad();
  if (!pad) throw std::invalid_argument("the scene has no tissue_pad to stitch");
  Problem p;
  p.scene = ctx_.scene->path();
  const int start_arm = std::uniform_int_distribution<int>(1, 2)(rng_);
  p.start = drawState(start_arm, [](int) { return true; });
  std::uniform_real_distribution<double> unit(0, 1);
  const double bite = params.min_bite_m + (params.max_bite_m - params.min_bite_m) * unit(rng_);
  const Eigen::Vector3d u = drawDirection(*pad);
  const Eigen::Vector3d mid = drawOnPad(*pad, params.within_m - bite / 2);
  StitchGoal g;
  g.spec.entry = mid - bite / 2 * u;
  g.spec.exit = mid + bite / 2 * u;
  g.spec.normal = pad->normal;
  p.stitch = g;
  p.seed = static_cast<unsigned>(rng_());
  return p;
}

Problem ProblemGenerator::generateSuture(const SutureDrawParams& params) {
  const std::optional<TissuePad>& pad = ctx_.scene->tissuePad();
  if (!pad) throw std::invalid_argument("the scene has no tissue_pad to suture");
  Problem p;
  p.scene = ctx_.scene->path();
  const int start_arm = std::uniform_int_distribution<int>(1, 2)(rng_);
  p.start = drawState(start_arm, [](int) { return true; });
  std::uniform_real_distribution<double> unit(0, 1);
  SutureGoal::Wound w;
  w.throws = params.throws;
  const Eigen::Vector3d d = drawDirection(*pad);
  const Eigen::Vector3d mid = drawOnPad(*pad, params.within_m);
  const double spacing =
      params.min_spacing_m + (params.max_spacing_m - params.min_spacing_m) * unit(rng_);
  w.bite = params.min_bite_m + (params.max_bite_m - params.min_bite_m) * unit(rng_);
  // The throws span the wound, centred on its midpoint; one throw sits at `from`, and `to`
  // only gives the wound its direction.
  const double half = 0.5 * spacing * (params.throws - 1);
  w.from = mid - half * d;
  w.to = params.throws > 1 ? mid + half * d : mid + spacing * d;
  SutureGoal g;
  g.normal = pad->normal;
  g.wound = w;
  g.throws = throwsAlong(w, g.normal);
  p.suture = g;
  p.seed = static_cast<unsigned>(rng_());
  return p;
}

}  // namespace nr
