#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>

#include <chrono>
#include <random>

#include "core/input_error.h"
#include "io/paths.h"
#include "io/problem_file.h"
#include "planning/plan_builder.h"
#include "planning/regrasp_checkers.h"
#include "scene_fixture.h"
#include "world/plan_checker.h"
#include "world/problem_generator.h"
#include "world/problem_states.h"

namespace nr {
namespace ob = ompl::base;

class PlanningTest : public SceneFixture {
 protected:
  HybridState state(const StateSpec& s) const { return resolveState(ctx(), s, "test", "state"); }
};

TEST_F(PlanningTest, StateSpacePassesOmplSanityChecksForANonMetricSpace) {
  auto space = std::make_shared<HybridStateSpace>(ctx(), HybridSpaceParams{});
  space->setSeed(3);
  // Not checked: the triangle inequality and interpolation along a geodesic, which a
  // hybrid space with stochastic handoff steps does not have.
  const int flags =
      ob::StateSpace::STATESPACE_DISTANCE_DIFFERENT_STATES |
      ob::StateSpace::STATESPACE_DISTANCE_SYMMETRIC | ob::StateSpace::STATESPACE_DISTANCE_BOUND |
      ob::StateSpace::STATESPACE_RESPECT_BOUNDS | ob::StateSpace::STATESPACE_ENFORCE_BOUNDS_NO_OP |
      ob::StateSpace::STATESPACE_SERIALIZATION;
  EXPECT_NO_THROW(space->sanityChecks(1e-9, 1e-6, flags));
}

TEST_F(PlanningTest, DistanceAddsMuPerHandoff) {
  auto space = std::make_shared<HybridStateSpace>(ctx(), HybridSpaceParams{});
  ob::ScopedState<> a(space), b(space);
  Pose p = Pose::Identity();
  HybridStateSpace::set(a.get(), p, {1, 0});
  HybridStateSpace::set(b.get(), p, {2, 0});
  EXPECT_NEAR(space->distance(a.get(), b.get()), 300.0, 1e-9);
  HybridStateSpace::set(b.get(), p, {2, 3});
  EXPECT_NEAR(space->distance(a.get(), b.get()), 100.0, 1e-9);
  p.translation() << 0.01, 0, 0;
  HybridStateSpace::set(b.get(), p, {1, 0});
  EXPECT_NEAR(space->distance(a.get(), b.get()), 0.01, 1e-9);
}

TEST_F(PlanningTest, InterpolationIsATransferOrOneLegalHandoff) {
  HybridSpaceParams params;
  auto space = std::make_shared<HybridStateSpace>(ctx(), params);
  space->setSeed(5);
  ob::ScopedState<> a(space), b(space), x(space);
  Pose pa = Pose::Identity(), pb = Pose::Identity();
  pb.translation() << 0.02, 0, 0;
  HybridStateSpace::set(a.get(), pa, {1, 0});
  HybridStateSpace::set(b.get(), pb, {2, 0});  // N = 3
  int transfers = 0, handoffs = 0;
  for (int i = 0; i < 2000; ++i) {
    space->interpolate(a.get(), b.get(), 0.5, x.get());
    const HeldBy h = HybridStateSpace::heldBy(x.get());
    if (h == HeldBy{1, 0}) {
      ++transfers;
      EXPECT_NEAR(HybridStateSpace::pose(x.get()).translation().x(), 0.01, 1e-12);
    } else {
      ++handoffs;
      EXPECT_TRUE(isLegalHandoff(ctx().grasps, {1, 0}, h));
      EXPECT_EQ(h.arm, 2) << "N = 3 steps to the target arm first";
      EXPECT_EQ(handoffCount(ctx().grasps, h, {2, 0}), 2);
      EXPECT_NEAR(HybridStateSpace::pose(x.get()).translation().norm(), 0, 1e-12) << "pose kept";
    }
  }
  // Table II: 40 % transfers. Binomial(2000, 0.4) has sd 22: 6 sd either side.
  EXPECT_NEAR(transfers, 800, 130);
  EXPECT_EQ(transfers + handoffs, 2000);
}

TEST_F(PlanningTest, SamplerDrawsThroughForwardKinematics) {
  auto space = std::make_shared<HybridStateSpace>(ctx(), HybridSpaceParams{});
  space->setSeed(9);
  auto sampler = space->allocDefaultStateSampler();
  ob::ScopedState<> s(space);
  for (int i = 0; i < 500; ++i) {
    sampler->sampleUniform(s.get());
    const HeldBy h = HybridStateSpace::heldBy(s.get());
    const IkResult ik =
        PsmKinematics::inverse(ctx().tipInBase(h.arm, HybridStateSpace::pose(s.get()), h.grasp));
    ASSERT_TRUE(ik.ok()) << "every sample is reachable by its arm within limits";
  }
}

TEST_F(PlanningTest, ValidityCheckerRefusesUnreachableAndCollidingStates) {
  auto space = std::make_shared<HybridStateSpace>(ctx(), HybridSpaceParams{});
  auto si = std::make_shared<ob::SpaceInformation>(space);
  MotionPrimitives mp(ctx());
  CheckCounters counters;
  RegraspStateValidityChecker checker(si, mp, counters);
  Joints q;
  q << 0.1, -0.05, 0.16, 0.3, 0.0, 0.2;
  const Pose held = ctx().needleFromJoints(1, q, 147);
  EXPECT_TRUE(checker.isValid(held, {1, 147}));
  Pose far = held;
  far.translation() << 0, 0, -0.5;  // out of reach
  EXPECT_FALSE(checker.isValid(far, {1, 147}));
  // The needle inside the endoscope column, held by an arm that reaches there.
  Joints qe;
  qe << -0.2, 0.6, 0.2, 0, 0, 0;
  const Pose in_scope = ctx().needleFromJoints(1, qe, 147);
  EXPECT_FALSE(checker.isValid(in_scope, {1, 147}));
  EXPECT_GE(counters.state_checks.load(), 3);
}

TEST_F(PlanningTest, MotionValidatorCatchesBadMotionsAndAgreesBothWays) {
  auto space = std::make_shared<HybridStateSpace>(ctx(), HybridSpaceParams{});
  auto si = std::make_shared<ob::SpaceInformation>(space);
  MotionPrimitives mp(ctx());
  CheckCounters counters;
  RegraspMotionValidator mv(si, mp, counters);
  Joints q;
  q << 0.1, -0.05, 0.16, 0.3, 0.0, 0.2;
  const Pose a = ctx().needleFromJoints(1, q, 147);
  Joints q2 = q;
  q2[0] = -0.2;
  q2[1] = 0.6;
  q2[2] = 0.2;
  const Pose through_scope = ctx().needleFromJoints(1, q2, 147);
  EXPECT_FALSE(mv.check(a, {1, 147}, through_scope, {1, 147})) << "transfer into the endoscope";
  // Same-sector handoff is illegal whatever the geometry.
  EXPECT_FALSE(mv.check(a, {1, 147}, a, {2, 1}));
  // A handoff that moves the needle is not a handoff.
  Pose moved = a;
  moved.translation().x() += 0.001;
  EXPECT_FALSE(mv.check(a, {1, 147}, moved, {2, 3}));

  // Random valid pairs: forwards and backwards always agree.
  auto ss = std::make_shared<HybridStateSpace>(ctx(), HybridSpaceParams{});
  ss->setSeed(21);
  auto sampler = ss->allocDefaultStateSampler();
  ob::ScopedState<> s1(ss), s2(ss);
  int valid_handoffs = 0, valid_transfers = 0;
  for (int i = 0; i < 300; ++i) {
    sampler->sampleUniform(s1.get());
    const HeldBy h1 = HybridStateSpace::heldBy(s1.get());
    const Pose p1 = HybridStateSpace::pose(s1.get());
    // A transfer to a nearby pose, and a handoff to every legal grasp of the other arm.
    Pose p2 = p1;
    p2.translation() += Eigen::Vector3d(0.01, -0.005, 0.004);
    const bool f = mv.check(p1, h1, p2, h1), b = mv.check(p2, h1, p1, h1);
    ASSERT_EQ(f, b);
    valid_transfers += f;
    for (int g = 0; g < ctx().grasps.size(); g += 9) {
      const HeldBy h2{otherArm(h1.arm), g};
      const bool hf = mv.check(p1, h1, p1, h2), hb = mv.check(p1, h2, p1, h1);
      ASSERT_EQ(hf, hb) << "handoff " << h1.arm << "/" << h1.grasp << " <-> " << h2.grasp;
      valid_handoffs += hf;
    }
  }
  EXPECT_GT(valid_transfers, 0);
  EXPECT_GT(valid_handoffs, 0) << "some handoffs are possible, else the comparison says nothing";
}

// Open jaws are wider than the wrist: they open only at the pre-grasp, 12 mm from the wire, and
// are closed whenever the arm moves in joint space, so they never sweep the other instrument.
TEST_F(PlanningTest, HandoffOpensTheJawsOnlyInTheGraspZone) {
  MotionPrimitives mp(ctx());
  // The first of a fixed-seed stream of PSM1 poses that PSM2 reaches too.
  std::mt19937 rng(5);
  std::vector<WorldSample> samples;
  for (int draw = 0; draw < 10000 && samples.empty(); ++draw) {
    const Joints q = PsmKinematics::uniformWithinLimits(rng);
    if (mp.handoff(ctx().needleFromJoints(1, q, 147), {1, 147}, {2, 3}, &samples) !=
        MotionFailure::kNone)
      samples.clear();
  }
  ASSERT_FALSE(samples.empty()) << "no pose both arms reach";
  int open_samples = 0;
  for (const WorldSample& s : samples)
    for (int a = 0; a < 2; ++a) {
      EXPECT_LE(s.jaw[a], PsmKinematics::kJawApproach + 1e-12);
      if (s.jaw[a] > 0) {
        ++open_samples;
        EXPECT_TRUE(s.at_needle[a]) << "arm " << a + 1 << " open outside its grasp zone";
        EXPECT_LT(s.grasp[a], 0) << "open jaws do not hold";
      }
    }
  EXPECT_GT(open_samples, 0) << "both arms open at the needle";
  EXPECT_EQ(samples.back().jaw[0], 0.0);
  EXPECT_EQ(samples.back().jaw[1], 0.0);
}

// The approach opening clears the wire by more than the 1 mm planning clearance at every grasp
// depth, so a receiver coming in open does not push the needle; closed, the jaws are within it.
TEST_F(PlanningTest, ApproachOpeningClearsTheWireAtEveryDepth) {
  Joints q;
  q << 0.1, -0.05, 0.16, 0.3, 0.0, 0.2;
  SceneQuery& query = ctx().queries.local();
  for (int grasp : {0, 49, 98}) {  // depth 2, 3, 4 mm
    WorldSample c;                 // nobody's jaws allowed at the needle
    c.q[0] = q;
    c.needle = ctx().needleFromJoints(1, q, grasp);
    c.jaw[0] = PsmKinematics::kJawApproach;
    std::vector<ContactPair> why;
    EXPECT_FALSE(query.inCollision(c, &why))
        << "grasp " << grasp << ": " << (why.empty() ? "" : why[0].body1 + "-" + why[0].body2);
    c.jaw[0] = 0;
    EXPECT_TRUE(query.inCollision(c)) << "grasp " << grasp << ": closed jaws hold the wire";
  }
}

struct Case {
  int handoffs;
  unsigned seed;
};

class SolveTest : public PlanningTest, public ::testing::WithParamInterface<Case> {};

// Fixed-seed problems needing 1, 2 and 3 handoffs are solved; the plan is re-checked densely by
// an independent pass and uses at least Table I's number of handoffs.
TEST_P(SolveTest, GeneratedProblemIsSolvedAndPassesTheIndependentRecheck) {
  ProblemGenerator gen(ctx(), GetParam().seed);
  const Problem p = gen.generate(GetParam().handoffs);
  const HybridState s = state(p.start), g = state(p.goal);
  ASSERT_EQ(handoffCount(ctx().grasps, s.held, g.held), GetParam().handoffs);
  for (const PlannerConfig& cfg : {PlannerConfig::defaults(), PlannerConfig::paper()}) {
    RegraspPlanner planner(ctx(), cfg);
    const PlanningResult r = planner.solve(s, g, 30.0, p.seed);
    ASSERT_TRUE(r.solved) << cfg.name;
    EXPECT_GE(r.handoffs(), GetParam().handoffs) << cfg.name;
    EXPECT_TRUE(r.path.front().held == s.held);
    EXPECT_TRUE(r.path.back().held == g.held);
    EXPECT_LT(translationDistance(r.path.back().needle, g.needle), 1e-9);
    const Plan plan = buildPlan(planner.primitives(), r, "scene.xml");
    const PlanCheck check = checkPlan(ctx(), plan);
    EXPECT_TRUE(check.ok) << cfg.name << ": " << (check.failures.empty() ? "" : check.failures[0]);
    EXPECT_GT(check.samples, 50);
    std::printf(
        "[ note ] %s, %d handoffs needed: %.4f s, %d tree nodes, %ld state checks, %ld motion "
        "checks, %d handoffs in plan\n",
        cfg.name.c_str(), GetParam().handoffs, r.time_s, r.tree_nodes, r.state_checks,
        r.motion_checks, r.handoffs());
  }
}
INSTANTIATE_TEST_SUITE_P(Handoffs, SolveTest,
                         ::testing::Values(Case{1, 101}, Case{2, 102}, Case{3, 103}),
                         [](const auto& info) {
                           return "N" + std::to_string(info.param.handoffs);
                         });

TEST_F(PlanningTest, PaperExampleIsSolvedAndTheSameSeedGivesTheSamePlan) {
  const Problem p = loadProblem(defaultProblemPath(), ctx().grasps.size());
  const HybridState s = state(p.start), g = state(p.goal);
  EXPECT_EQ(s.held.arm, 2);
  EXPECT_EQ(s.held.grasp, 0);
  EXPECT_EQ(g.held.arm, 1);
  EXPECT_EQ(g.held.grasp, 147);
  EXPECT_EQ(handoffCount(ctx().grasps, s.held, g.held), 3);
  RegraspPlanner planner(ctx());
  const PlanningResult a = planner.solve(s, g, 30.0, p.seed);
  const PlanningResult b = planner.solve(s, g, 30.0, p.seed);
  ASSERT_TRUE(a.solved);
  EXPECT_TRUE(checkPlan(ctx(), buildPlan(planner.primitives(), a, "s")).ok);
  std::printf(
      "[ note ] paper example: %.4f s, %d tree nodes, %ld state checks, %ld motion checks, %d "
      "handoffs\n",
      a.time_s, a.tree_nodes, a.state_checks, a.motion_checks, a.handoffs());
  ASSERT_EQ(a.path.size(), b.path.size());
  for (size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_TRUE(a.path[i].held == b.path[i].held);
    EXPECT_EQ(translationDistance(a.path[i].needle, b.path[i].needle), 0.0) << "bit-identical";
  }
  EXPECT_EQ(a.tree_nodes, b.tree_nodes);
}

TEST_F(PlanningTest, UnreachableGoalEndsAtTheTimeLimitWithNoPlan) {
  const Problem p = loadProblem(defaultProblemPath(), ctx().grasps.size());
  const HybridState s = state(p.start);
  HybridState g = s;
  g.held = HeldBy{1, 147};
  g.needle.translation() << 0, 0, -0.5;  // no arm reaches here
  RegraspPlanner planner(ctx());
  const auto t0 = std::chrono::steady_clock::now();
  const PlanningResult r = planner.solve(s, g, 0.5, 1);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.solved);
  EXPECT_TRUE(r.path.empty());
  // Past the limit only by the iteration under way (a few motion checks, milliseconds). The
  // bound is 1 s so that a loaded machine cannot fail it; missing it means a solve that does
  // not stop, not a slow one. regrasp-bench reports the measured overshoot.
  EXPECT_LT(elapsed, 0.5 + 1.0);
  EXPECT_GE(r.time_s, 0.5);
}

TEST_F(PlanningTest, InvalidStartsAreRefusedWithTheReason) {
  StateSpec s;
  s.arm = 2;
  s.grasp = 0;
  PoseData far;
  far.position << 0, 0, -0.5;
  s.needle = far;
  try {
    state(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot hold"), std::string::npos) << e.what();
  }
  // In collision: the needle held inside the endoscope.
  StateSpec c;
  c.arm = 1;
  c.grasp = 147;
  Joints q;
  q << -0.2, 0.6, 0.2, 0, 0, 0;
  c.joints = q;
  try {
    state(c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("endoscope_column"), std::string::npos) << e.what();
  }
}

TEST_F(PlanningTest, GeneratorGivesValidProblemsNeedingExactlyTheAskedHandoffs) {
  ProblemGenerator gen(ctx(), 77);
  for (int n = 1; n <= 3; ++n) {
    for (int i = 0; i < 5; ++i) {
      const Problem p = gen.generate(n);
      const HybridState s = state(p.start), g = state(p.goal);  // throws if invalid
      EXPECT_EQ(handoffCount(ctx().grasps, s.held, g.held), n);
      EXPECT_LE(s.needle.translation().norm(), 0.05);
      EXPECT_LE(g.needle.translation().norm(), 0.05);
    }
  }
}

TEST_F(PlanningTest, PlanCheckerCatchesABadPlan) {
  const Problem p = loadProblem(defaultProblemPath(), ctx().grasps.size());
  RegraspPlanner planner(ctx());
  const PlanningResult r = planner.solve(state(p.start), state(p.goal), 30.0, p.seed);
  ASSERT_TRUE(r.solved);
  const Plan good = buildPlan(planner.primitives(), r, "s");
  ASSERT_TRUE(checkPlan(ctx(), good).ok);
  Plan jump = good;
  jump.motions[0].trajectory[5].q[0][0] += 0.5;
  EXPECT_FALSE(checkPlan(ctx(), jump).ok);
  Plan nobody = good;
  for (auto& s : nobody.motions[0].trajectory) s.grasp[0] = s.grasp[1] = -1;
  const PlanCheck c = checkPlan(ctx(), nobody);
  ASSERT_FALSE(c.ok);
  EXPECT_NE(c.failures[0].find("no arm holds"), std::string::npos);
  Plan wrong_grasp = good;
  for (auto& m : wrong_grasp.motions)
    for (auto& s : m.trajectory)
      if (s.grasp[0] >= 0 && s.grasp[1] >= 0) s.grasp[0] = (s.grasp[0] + 1) % 147;
  EXPECT_FALSE(checkPlan(ctx(), wrong_grasp).ok) << "holders' implied needle poses disagree";
}

}  // namespace nr
