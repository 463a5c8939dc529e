#include "tasks/regrasp/direct_probe.h"

#include <ompl/base/SpaceInformation.h>

#include <limits>
#include <memory>
#include <random>

#include "motion/motion_primitives.h"
#include "planning/regrasp_checkers.h"

namespace nr {

DirectProbe probeDirect(const World& world, const HybridState& start, const HybridState& goal,
                        int draws_per_level, unsigned seed) {
  const GraspSet& g = world.grasps;
  const int n = handoffCount(g, start.held, goal.held);
  const MotionPrimitives mp(world);
  auto space = std::make_shared<HybridStateSpace>(world, HybridSpaceParams{});
  auto si = std::make_shared<ompl::base::SpaceInformation>(space);
  CheckCounters counters;
  CancelToken never;
  SceneQuery query(world.scene);
  RegraspMotionValidator handoffs(si, mp, query, counters, never, true);
  handoffs.startSolve(seed, std::make_shared<MotionAnswers>());
  std::mt19937 rng(seed);
  constexpr int kMotionsTried = 20;
  DirectProbe probe;
  probe.states = probe.motions = std::numeric_limits<int>::max();
  for (int level = 1; level <= n; ++level) {
    std::vector<std::pair<HeldBy, HeldBy>> steps;
    for (int ga = 1; ga <= 2; ++ga)
      for (int a = 0; a < g.size(); ++a)
        for (int gb = 1; gb <= 2; ++gb)
          for (int b = 0; b < g.size(); ++b) {
            const HeldBy from{ga, a}, to{gb, b};
            if (isLegalHandoff(g, from, to) && handoffCount(g, start.held, from) == level - 1 &&
                handoffCount(g, start.held, to) == level &&
                handoffCount(g, to, goal.held) == n - level)
              steps.emplace_back(from, to);
          }
    int states = 0, motions = 0, tried = 0;
    for (int draw = 0; draw < draws_per_level && !steps.empty(); ++draw) {
      const auto& [from, to] = steps[rng() % steps.size()];
      const Joints q = PsmKinematics::uniformWithinLimits(rng);
      const Pose at = world.needleFromJoints(from.arm, q, from.grasp);
      const IkResult other = world.holdingJoints(to.arm, at, to.grasp);
      if (!other.ok()) continue;
      WorldSample both = world.holding(from, q, at);
      both.joints(to.arm) = other.q;
      both.graspOf(to.arm) = to.grasp;
      if (!world.check(query, both).ok()) continue;
      ++states;
      if (tried++ < kMotionsTried) motions += handoffs.check(at, from, at, to);
    }
    probe.states = std::min(probe.states, states);
    probe.motions = std::min(probe.motions, motions);
  }
  if (n == 0) probe.states = probe.motions = 0;
  return probe;
}

}  // namespace nr
