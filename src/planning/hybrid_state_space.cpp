#include "planning/hybrid_state_space.h"

#include <algorithm>
#include <cmath>

namespace nr {
namespace ob = ompl::base;

HybridStateSpace::HybridStateSpace(const World& ctx, HybridSpaceParams params)
    : ctx_(ctx), params_(params) {
  setName("HybridNeedleSpace");
  auto se3 = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);
  bounds.setLow(-kPoseBound);
  bounds.setHigh(kPoseBound);
  se3->setBounds(bounds);
  addSubspace(se3, 1.0);
  addSubspace(std::make_shared<ob::DiscreteStateSpace>(1, 2), 0.0);
  addSubspace(std::make_shared<ob::DiscreteStateSpace>(0, ctx.grasps.size() - 1), 0.0);
  lock();
}

Pose HybridStateSpace::pose(const ob::State* s) {
  const auto* se3 = s->as<StateType>()->as<ob::SE3StateSpace::StateType>(0);
  const auto& r = se3->rotation();
  return toPose(Eigen::Vector3d(se3->getX(), se3->getY(), se3->getZ()),
                Eigen::Quaterniond(r.w, r.x, r.y, r.z));
}

HeldBy HybridStateSpace::heldBy(const ob::State* s) {
  const auto* c = s->as<StateType>();
  return HeldBy{c->as<ob::DiscreteStateSpace::StateType>(1)->value,
                c->as<ob::DiscreteStateSpace::StateType>(2)->value};
}

void HybridStateSpace::set(ob::State* s, const Pose& pose, const HeldBy& held) {
  auto* c = s->as<StateType>();
  auto* se3 = c->as<ob::SE3StateSpace::StateType>(0);
  se3->setXYZ(pose.translation().x(), pose.translation().y(), pose.translation().z());
  Eigen::Quaterniond q(pose.linear());
  q.normalize();
  se3->rotation().w = q.w();
  se3->rotation().x = q.x();
  se3->rotation().y = q.y();
  se3->rotation().z = q.z();
  c->as<ob::DiscreteStateSpace::StateType>(1)->value = held.arm;
  c->as<ob::DiscreteStateSpace::StateType>(2)->value = held.grasp;
}

double HybridStateSpace::distance(const ob::State* a, const ob::State* b) const {
  const double se3 = getSubspace(0)->distance(a->as<StateType>()->components[0],
                                              b->as<StateType>()->components[0]);
  return se3 + params_.mu * handoffCount(ctx_.grasps, heldBy(a), heldBy(b));
}

void HybridStateSpace::setRoute(const HeldBy& start, const HeldBy& goal) {
  has_route_ = true;
  route_start_ = start;
  route_goal_ = goal;
  route_holders_.clear();
  for (int arm = 1; arm <= 2; ++arm)
    for (int g = 0; g < ctx_.grasps.plannable(); ++g)
      if (onRoute(HeldBy{arm, g})) route_holders_.push_back(HeldBy{arm, g});
  // An extra grasp (an observed one) is on the route only as the end that holds it.
  for (const HeldBy& end : {start, goal})
    if (ctx_.grasps.isExtra(end.grasp) &&
        std::find(route_holders_.begin(), route_holders_.end(), end) == route_holders_.end())
      route_holders_.push_back(end);
  route_steps_.clear();
  for (const HeldBy& a : route_holders_)
    for (const HeldBy& b : route_holders_)
      if (isLegalHandoff(ctx_.grasps, a, b) &&
          handoffCount(ctx_.grasps, start, b) == handoffCount(ctx_.grasps, start, a) + 1)
        route_steps_.emplace_back(a, b);
}

void HybridStateSpace::setRoute(const HybridStateSpace& like) {
  has_route_ = like.has_route_;
  route_start_ = like.route_start_;
  route_goal_ = like.route_goal_;
  route_holders_ = like.route_holders_;
  route_steps_ = like.route_steps_;
}

bool HybridStateSpace::onRoute(const HeldBy& h) const {
  if (!has_route_) return true;
  const GraspSet& g = ctx_.grasps;
  return handoffCount(g, route_start_, h) + handoffCount(g, h, route_goal_) ==
         handoffCount(g, route_start_, route_goal_);
}

double HybridStateSpace::getMaximumExtent() const {
  return getSubspace(0)->getMaximumExtent() + 3.0 * params_.mu;
}

void HybridStateSpace::interpolate(const ob::State* from, const ob::State* to, double t,
                                   ob::State* state) const {
  const HeldBy a = heldBy(from), b = heldBy(to);
  auto moveThePose = [&] {
    // Transfer step: carry the needle toward the target pose with the grasp unchanged.
    getSubspace(0)->interpolate(from->as<StateType>()->components[0],
                                to->as<StateType>()->components[0], t,
                                state->as<StateType>()->components[0]);
    state->as<StateType>()->as<ob::DiscreteStateSpace::StateType>(1)->value = a.arm;
    state->as<StateType>()->as<ob::DiscreteStateSpace::StateType>(2)->value = a.grasp;
  };
  if (a == b) return moveThePose();
  if (rng_.uniform01() < params_.transfer_probability) return moveThePose();
  // Handoff step: the needle stays, the holder changes one handoff toward the target.
  const HeldBy next = pickHandoff(from, a, b);
  copyState(state, from);
  state->as<StateType>()->as<ob::DiscreteStateSpace::StateType>(1)->value = next.arm;
  state->as<StateType>()->as<ob::DiscreteStateSpace::StateType>(2)->value = next.grasp;
}

HeldBy HybridStateSpace::pickHandoff(const ob::State* from, const HeldBy& a,
                                     const HeldBy& b) const {
  std::vector<HeldBy>& candidates = candidates_;
  candidates = nextHandoffCandidates(ctx_.grasps, a, b);
  // On-route candidates first (the goal-directed setting), the others after them.
  size_t on = candidates.size();
  if (params_.route_only)
    on = static_cast<size_t>(std::stable_partition(candidates.begin(), candidates.end(),
                                                   [this](const HeldBy& c) { return onRoute(c); }) -
                             candidates.begin());
  auto uniformIn = [this](size_t lo, size_t hi) {  // an index in [lo, hi)
    return lo + static_cast<size_t>(rng_.uniformInt(0, static_cast<int>(hi - lo) - 1));
  };
  if (params_.candidates_must_be_valid && hold_test_) {
    // Uniformly among the candidates the receiver can hold here, on-route ones if any: draw
    // without replacement and stop at the first that holds (about 1/p hold tests, not all).
    const Pose here = pose(from);
    for (const auto& [lo, hi] :
         {std::make_pair(size_t{0}, on), std::make_pair(on, candidates.size())})
      for (size_t i = lo; i < hi; ++i) {
        std::swap(candidates[i], candidates[uniformIn(i, hi)]);
        if (holds(from, here, candidates[i])) return candidates[i];
      }
    // None can hold: the step then fails its check and the tree stops extending here.
    // Forcing a transfer instead would creep toward the target pose without ever reaching it,
    // and RRT-Connect's connect loop would never end.
  }
  return candidates[uniformIn(0, on > 0 ? on : candidates.size())];
}

bool HybridStateSpace::holds(const ob::State* at, const Pose& here, const HeldBy& h) const {
  // RRT-Connect extends from the same tree node many times: remember its answers.
  const auto* se3 = at->as<StateType>()->as<ob::SE3StateSpace::StateType>(0);
  const HoldAnswers::Key key{
      se3->getX(),       se3->getY(),       se3->getZ(),       se3->rotation().w,
      se3->rotation().x, se3->rotation().y, se3->rotation().z, static_cast<double>(holderKey(h))};
  bool known = false;
  if (holds_->find(key, &known)) {
    return known;
  }
  const std::optional<bool> ok = hold_test_(here, h);
  if (!ok) return false;
  holds_->store(key, *ok);
  return *ok;
}

ob::StateSamplerPtr HybridStateSpace::allocDefaultStateSampler() const {
  return std::make_shared<HybridStateSampler>(this, sampler_seed_.fetch_add(1));
}

HybridStateSampler::HybridStateSampler(const HybridStateSpace* space, std::uint_fast32_t seed)
    : ob::StateSampler(space), hybrid_(space) {
  rng_.setLocalSeed(seed);
}

Joints HybridStateSampler::uniformJoints() {
  Joints q;
  for (int j = 0; j < 6; ++j)
    q[j] = rng_.uniformReal(PsmKinematics::lowerLimits()[j], PsmKinematics::upperLimits()[j]);
  return q;
}

void HybridStateSampler::sampleUniform(ob::State* state) {
  // Paper eq. 3: a random arm's random joint vector within limits, a random grasp, and the
  // needle where that grasp puts it.
  const World& ctx = hybrid_->context();
  const HybridSpaceParams& params = hybrid_->params();
  if (params.bridge_probability > 0 && rng_.uniform01() < params.bridge_probability &&
      sampleBridge(state))
    return;
  int arm = rng_.uniformInt(1, 2);
  int grasp = rng_.uniformInt(0, ctx.grasps.plannable() - 1);
  if (params.route_only && !hybrid_->routeHolders().empty() &&
      rng_.uniform01() >= params.off_route_probability) {
    const auto& holders = hybrid_->routeHolders();
    const HeldBy h =
        holders[static_cast<size_t>(rng_.uniformInt(0, static_cast<int>(holders.size()) - 1))];
    arm = h.arm;
    grasp = h.grasp;
  }
  Pose pose = ctx.needleFromJoints(arm, uniformJoints(), grasp);
  // A tethered needle: joints drawn again (no scene query) until the tail is within reach, so
  // that the trees grow where the thread lets the needle go; the checker refuses what is not.
  constexpr int kTetherAttempts = 50;
  const std::optional<NeedleTether>& tether = hybrid_->tether();
  for (int i = 0; i < kTetherAttempts && tether && !tether->holds(pose); ++i)
    pose = ctx.needleFromJoints(arm, uniformJoints(), grasp);
  HybridStateSpace::set(state, pose, HeldBy{arm, grasp});
}

bool HybridStateSampler::sampleBridge(ob::State* state) {
  // Rejection sampling of poses where a step of the route can happen: a random joint vector of
  // the first holder's arm, kept when the second holder can hold the needle there too.
  const auto& steps = hybrid_->routeSteps();
  const auto& test = hybrid_->holdTest();
  if (steps.empty() || !test) return false;
  const World& ctx = hybrid_->context();
  constexpr int kAttempts = 20;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const auto& step =
        steps[static_cast<size_t>(rng_.uniformInt(0, static_cast<int>(steps.size()) - 1))];
    const Joints q = uniformJoints();
    const Pose pose = ctx.needleFromJoints(step.first.arm, q, step.first.grasp);
    if (hybrid_->tether() && !hybrid_->tether()->holds(pose)) continue;
    // The second holder first: whether it reaches at all is the cheap question (no query).
    if (!test(pose, step.second).value_or(false) || !test(pose, step.first).value_or(false))
      continue;
    HybridStateSpace::set(state, pose, rng_.uniform01() < 0.5 ? step.first : step.second);
    return true;
  }
  return false;
}

namespace {

// Moves the SE(3) part of `state` (already a copy of its centre) by a random translation and
// rotation: each coordinate by `step(rng)`, the rotation about a uniformly random axis by
// `angle(rng)`. Drawn from the hybrid sampler's own seeded generator, so a seed gives the same
// samples every time (a fresh OMPL sampler would draw from OMPL's global seed sequence).
template <typename Step, typename Angle>
void perturbPose(ob::State* state, ompl::RNG& rng, Step step, Angle angle) {
  const Pose centre = HybridStateSpace::pose(state);
  Pose p = centre;
  for (int i = 0; i < 3; ++i)
    p.translation()[i] = std::clamp(centre.translation()[i] + step(rng), -kPoseBound, kPoseBound);
  Eigen::Vector3d axis(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
  if (axis.norm() < 1e-12) axis = Eigen::Vector3d::UnitZ();
  p.linear() =
      Eigen::AngleAxisd(angle(rng), axis.normalized()).toRotationMatrix() * centre.linear();
  HybridStateSpace::set(state, p, HybridStateSpace::heldBy(state));
}

}  // namespace

void HybridStateSampler::sampleUniformNear(ob::State* state, const ob::State* near,
                                           double distance) {
  space_->copyState(state, near);
  perturbPose(
      state, rng_, [distance](ompl::RNG& r) { return r.uniformReal(-distance, distance); },
      [distance](ompl::RNG& r) { return distance * std::cbrt(r.uniform01()); });
}

void HybridStateSampler::sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) {
  space_->copyState(state, mean);
  perturbPose(
      state, rng_, [stdDev](ompl::RNG& r) { return r.gaussian(0.0, stdDev); },
      [stdDev](ompl::RNG& r) { return r.gaussian(0.0, stdDev); });
}

}  // namespace nr
