#include "world/problem_generator.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace nr {

ProblemGenerator::ProblemGenerator(const World& ctx, unsigned seed, GeneratorParams params)
    : ctx_(ctx), query_(ctx.scene), rng_(seed), params_(params) {}

StateSpec ProblemGenerator::drawState(int arm, const std::function<bool(int)>& grasp_ok) {
  std::uniform_int_distribution<int> grasp_dist(0, ctx_.grasps.plannable() - 1);
  for (int draw = 0; draw < params_.max_draws; ++draw) {
    int grasp;
    do grasp = grasp_dist(rng_);
    while (!grasp_ok(grasp));
    const Joints q = PsmKinematics::uniformWithinLimits(rng_);
    const Pose needle = ctx_.needleFromJoints(arm, q, grasp);
    if (needle.translation().norm() > params_.workspace_radius_m) continue;
    if (!ctx_.check(query_, ctx_.holding(HeldBy{arm, grasp}, q, needle)).ok()) continue;
    StateSpec s;
    s.arm = arm;
    s.grasp = grasp;
    s.joints = q;
    return s;
  }
  throw std::runtime_error("problem generator: no valid state found in the workspace");
}

unsigned ProblemGenerator::trialSeed(unsigned seed, int case_number, int trial) {
  unsigned long long x = (static_cast<unsigned long long>(seed) << 32) ^
                         (static_cast<unsigned long long>(case_number) << 24) ^
                         static_cast<unsigned>(trial);
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return static_cast<unsigned>(x ^ (x >> 31));
}

int ProblemGenerator::drawArm() { return std::uniform_int_distribution<int>(1, 2)(rng_); }

unsigned ProblemGenerator::drawSeed() { return static_cast<unsigned>(rng_()); }

double ProblemGenerator::drawBetween(double lo, double hi) {
  return lo + (hi - lo) * std::uniform_real_distribution<double>(0, 1)(rng_);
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

Problem ProblemGenerator::drawPadStart(const char* verb, const TissuePad** pad) {
  const std::optional<TissuePad>& scene_pad = ctx_.scene->tissuePad();
  if (!scene_pad)
    throw std::invalid_argument(std::string("the scene has no tissue_pad to ") + verb);
  *pad = &*scene_pad;
  Problem p;
  p.scene = ctx_.scene->path();
  p.start = drawState(drawArm(), [](int) { return true; });
  return p;
}

}  // namespace nr
