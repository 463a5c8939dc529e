#include "planning/arm_path_planner.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include "motion/motion_check.h"

namespace nr {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

Joints jointsOf(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  Joints q;
  for (int j = 0; j < 6; ++j) q[j] = v->values[j];
  return q;
}

void setJoints(ob::State* s, const Joints& q) {
  auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  for (int j = 0; j < 6; ++j) v->values[j] = q[j];
}

// Uniform joint samples from a seeded generator (OMPL's own samplers draw from its global seed
// sequence).
class SeededJointSampler : public ob::RealVectorStateSampler {
 public:
  SeededJointSampler(const ob::StateSpace* space, unsigned seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, unsigned seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

// The world with `arm` at joints q, jaws closed, holding nothing; the rest as given.
WorldSample withArm(const WorldSample& others, int arm, const Joints& q) {
  WorldSample s = others;
  s.joints(arm) = q;
  s.jawOf(arm) = 0;
  s.graspOf(arm) = -1;
  s.atNeedle(arm) = false;
  return s;
}

class ArmStateChecker : public ob::StateValidityChecker {
 public:
  ArmStateChecker(const ob::SpaceInformationPtr& si, const World& world, SceneQuery& query,
                  const WorldSample& others, int arm)
      : ob::StateValidityChecker(si), world_(world), query_(query), others_(others), arm_(arm) {}
  bool isValid(const ob::State* s) const override {
    return world_.check(query_, withArm(others_, arm_, jointsOf(s))).ok();
  }

 private:
  const World& world_;
  SceneQuery& query_;
  const WorldSample& others_;
  int arm_;
};

class ArmMotionChecker : public ob::MotionValidator {
 public:
  ArmMotionChecker(const ob::SpaceInformationPtr& si, const MotionPrimitives& mp, SceneQuery& query,
                   const WorldSample& others, int arm)
      : ob::MotionValidator(si), mp_(mp), query_(query), others_(others), arm_(arm) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    std::vector<Joints> path;
    mp_.jointPath(jointsOf(a), jointsOf(b), &path);
    std::vector<WorldSample> samples;
    samples.reserve(path.size());
    for (const Joints& q : path) samples.push_back(withArm(others_, arm_, q));
    const bool ok = nr::checkMotion(mp_.world(), query_, samples).ok;
    ++(ok ? valid_ : invalid_);
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last) const override {
    const bool ok = checkMotion(a, b);
    if (!ok) {
      if (last.first) si_->copyState(last.first, a);
      last.second = 0;
    }
    return ok;
  }

 private:
  const MotionPrimitives& mp_;
  SceneQuery& query_;
  const WorldSample& others_;
  int arm_;
};

}  // namespace

std::optional<std::vector<Joints>> ArmPathPlanner::plan(int arm, const Joints& to,
                                                        const WorldSample& others,
                                                        unsigned seed) const {
  return plan(arm, PsmKinematics::home(), to, others, seed);
}

std::optional<std::vector<Joints>> ArmPathPlanner::plan(int arm, const Joints& from,
                                                        const Joints& to, const WorldSample& others,
                                                        unsigned seed) const {
  // One space for both halves, as each half alone would make it.
  const ob::SpaceInformationPtr si = space(arm, others, seed);
  const std::optional<std::vector<Joints>> via = foundIn(si, from, to);
  if (!via) return std::nullopt;
  return simplifiedIn(si, from, to, *via, seed);
}

ob::SpaceInformationPtr ArmPathPlanner::space(int arm, const WorldSample& others,
                                              unsigned seed) const {
  auto space = std::make_shared<ob::RealVectorStateSpace>(6);
  ob::RealVectorBounds bounds(6);
  for (int j = 0; j < 6; ++j) {
    bounds.setLow(static_cast<unsigned>(j), PsmKinematics::lowerLimits()[j]);
    bounds.setHigh(static_cast<unsigned>(j), PsmKinematics::upperLimits()[j]);
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededJointSampler>(s, seed); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      std::make_shared<ArmStateChecker>(si, mp_.world(), query_, others, arm));
  si->setMotionValidator(std::make_shared<ArmMotionChecker>(si, mp_, query_, others, arm));
  si->setup();
  return si;
}

std::optional<std::vector<Joints>> ArmPathPlanner::found(int arm, const Joints& from,
                                                         const Joints& to,
                                                         const WorldSample& others,
                                                         unsigned seed) const {
  return foundIn(space(arm, others, seed), from, to);
}

std::vector<Joints> ArmPathPlanner::simplified(int arm, const Joints& from, const Joints& to,
                                               const std::vector<Joints>& via,
                                               const WorldSample& others, unsigned seed) const {
  return simplifiedIn(space(arm, others, seed), from, to, via, seed);
}

std::optional<std::vector<Joints>> ArmPathPlanner::foundIn(const ob::SpaceInformationPtr& si,
                                                           const Joints& from,
                                                           const Joints& to) const {
  ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
  setJoints(start.get(), from);
  setJoints(goal.get(), to);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  constexpr double kGoalThreshold = 1e-9;  // the goal is the pre-grasp itself, up to rounding
  pdef->setStartAndGoalStates(start, goal, kGoalThreshold);
  og::RRTConnect rrt(si);
  rrt.setRange(budget_.range);
  rrt.setProblemDefinition(pdef);
  rrt.setup();
  int evaluations = 0;
  const ob::PlannerTerminationCondition ptc([&] { return ++evaluations > budget_.iterations; });
  if (rrt.solve(ptc) != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution())
    return std::nullopt;
  const auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  std::vector<Joints> via;
  for (size_t i = 1; i + 1 < path.getStateCount(); ++i) via.push_back(jointsOf(path.getState(i)));
  return via;
}

std::vector<Joints> ArmPathPlanner::simplifiedIn(const ob::SpaceInformationPtr& si,
                                                 const Joints& from, const Joints& to,
                                                 const std::vector<Joints>& via,
                                                 unsigned seed) const {
  og::PathGeometric path(si);
  ob::ScopedState<> q(si->getStateSpace());
  auto append = [&](const Joints& j) {
    setJoints(q.get(), j);
    path.append(q.get());
  };
  append(from);
  for (const Joints& v : via) append(v);
  append(to);
  SeededSimplifier simplifier(si, seed);
  simplifier.shortcutPath(path, static_cast<unsigned>(budget_.shortcut_steps),
                          static_cast<unsigned>(budget_.shortcut_steps));
  simplifier.reduceVertices(path, static_cast<unsigned>(budget_.shortcut_steps));
  std::vector<Joints> out;
  for (size_t i = 1; i + 1 < path.getStateCount(); ++i) out.push_back(jointsOf(path.getState(i)));
  return out;
}

}  // namespace nr
