// Owns the paper's hybrid object state space on OMPL: needle pose in SE(3) x holding arm x grasp
// index, with the distance d_SE3 + mu * N (N the handoff count of Table I) and the stochastic
// interpolation of Table II: a pure transfer step with probability p, otherwise one handoff
// toward the target. The sampler draws an arm's joint vector and a grasp and maps them through
// forward kinematics (paper eq. 3). One space serves one thread of a solve (its interpolation and
// samplers are that thread's); the threads share what their hold tests answered.
#pragma once

#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/DiscreteStateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/util/RandomNumbers.h>

#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/seeds.h"
#include "planning/planner_config.h"
#include "planning/shared_answers.h"
#include "world/world.h"

namespace nr {

class HybridStateSpace : public ompl::base::CompoundStateSpace {
 public:
  using StateType = ompl::base::CompoundStateSpace::StateType;
  // Decides whether (pose, held) is a valid state; used to pre-filter handoff candidates. No
  // answer means the state was not checked (the search is being abandoned): taken as "does not
  // hold" and not remembered.
  using HoldTest = std::function<std::optional<bool>(const Pose&, const HeldBy&)>;

  HybridStateSpace(const World& ctx, HybridSpaceParams params);

  static Pose pose(const ompl::base::State* s);
  static HeldBy heldBy(const ompl::base::State* s);
  static void set(ompl::base::State* s, const Pose& pose, const HeldBy& held);

  double distance(const ompl::base::State* a, const ompl::base::State* b) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  // The SE(3) part's extent plus three handoffs, the most Table I ever asks.
  double getMaximumExtent() const override;
  bool isMetricSpace() const override { return false; }
  bool hasSymmetricInterpolate() const override { return false; }
  ompl::base::StateSamplerPtr allocDefaultStateSampler() const override;

  void setHoldTest(HoldTest test) { hold_test_ = std::move(test); }
  // The start and goal holders; with route_only, every holder used lies on a shortest route.
  void setRoute(const HeldBy& start, const HeldBy& goal);
  // The route another space was given (what setRoute worked out, copied: one solve's threads).
  void setRoute(const HybridStateSpace& like);
  bool onRoute(const HeldBy& h) const;
  const std::vector<HeldBy>& routeHolders() const { return route_holders_; }
  // Legal one-handoff steps between route holders, one level further from the start.
  const std::vector<std::pair<HeldBy, HeldBy>>& routeSteps() const { return route_steps_; }
  const HoldTest& holdTest() const { return hold_test_; }
  // The solve's tether, if it has one: samples are drawn where it holds.
  void setTether(const std::optional<NeedleTether>& tether) { tether_ = tether; }
  const std::optional<NeedleTether>& tether() const { return tether_; }
  // Seeds the interpolation and every sampler allocated from now on: the same seed, the same plan.
  void setSeed(std::uint_fast32_t seed) {
    rng_.setLocalSeed(seed);
    sampler_seed_ = seed * kSeedSpread + 1;  // in uint_fast32_t's width, not wrapped to 32 bits
  }
  const World& context() const { return ctx_; }
  const HybridSpaceParams& params() const { return params_; }
  // Remembers its hold answers with `like`'s from now on: one solve's threads extend from the
  // same tree nodes, and a hold one thread tested is not tested again by the other.
  void shareHoldAnswers(const HybridStateSpace& like) { holds_ = like.holds_; }
  // Starts afresh (a new solve: its start and goal are its own, so are its clearances).
  void forgetHoldAnswers() { holds_ = std::make_shared<HoldAnswers>(); }

 private:
  HeldBy pickHandoff(const ompl::base::State* from, const HeldBy& a, const HeldBy& b) const;
  bool holds(const ompl::base::State* at, const Pose& here, const HeldBy& h) const;
  // Whether a holder holds the needle at a tree node's pose (its seven pose values, then the
  // holder): one answer per state, the first.
  struct FirstAnswerKept {
    bool operator()(bool, bool) const { return false; }
  };
  using HoldAnswers = SharedAnswers<std::array<double, 8>, bool, FirstAnswerKept>;
  const World& ctx_;
  HybridSpaceParams params_;
  HoldTest hold_test_;
  std::optional<NeedleTether> tether_;
  bool has_route_ = false;
  HeldBy route_start_, route_goal_;
  std::vector<HeldBy> route_holders_;
  std::vector<std::pair<HeldBy, HeldBy>> route_steps_;
  // interpolate() is const to OMPL, and runs on this space's one thread.
  mutable ompl::RNG rng_;
  mutable std::vector<HeldBy> candidates_;  // pickHandoff's scratch
  std::shared_ptr<HoldAnswers> holds_ = std::make_shared<HoldAnswers>();
  // OMPL may allocate samplers from several threads.
  mutable std::atomic<std::uint_fast32_t> sampler_seed_{1};
};

// Needle poses are drawn within this box (m) around the workspace centre: wide enough for every
// pose either arm can hold the needle at (insertion <= 0.23 m from an RCM 0.15 m from the
// origin, plus the needle's size).
constexpr double kPoseBound = 0.4;

class HybridStateSampler : public ompl::base::StateSampler {
 public:
  HybridStateSampler(const HybridStateSpace* space, std::uint_fast32_t seed);
  void sampleUniform(ompl::base::State* state) override;
  void sampleUniformNear(ompl::base::State* state, const ompl::base::State* near,
                         double distance) override;
  void sampleGaussian(ompl::base::State* state, const ompl::base::State* mean,
                      double stdDev) override;

 private:
  bool sampleBridge(ompl::base::State* state);
  Joints uniformJoints();
  const HybridStateSpace* hybrid_;
};

}  // namespace nr
