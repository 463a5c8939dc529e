// Handoffs the receiver can reach: a blocked straight approach is planned around, a start inside
// the planning clearance (touching nothing) is accepted and left along a short stretch, a
// start that touches is refused with a message that says so, and a handoff checked in pieces,
// the part at the needle first, answers as the check of the whole does.
#include <gtest/gtest.h>
#include <ompl/base/SpaceInformation.h>

#include <random>

#include "core/input_error.h"
#include "motion/motion_check.h"
#include "plan_check/plan_checker.h"
#include "planning/plan_builder.h"
#include "planning/regrasp_checkers.h"
#include "planning/regrasp_planner.h"
#include "scene_fixture.h"
#include "simulation/verifier.h"
#include "world/problem_states.h"

namespace nr {
namespace {
namespace ob = ompl::base;

Joints joints(double a, double b, double c, double d, double e, double f) {
  Joints q;
  q << a, b, c, d, e, f;
  return q;
}

// Found by seeded sampling of states where both arms hold (PSM1 grasp 114 giving, PSM2 grasp
// 139 receiving): both hold there with the clearance, but PSM2's straight joint-space path from
// home to its pre-grasp passes within the clearance of the scene.
const Joints kGiver = joints(0.126938794815, -0.099495907886, 0.185794815086, -0.350187394185,
                             -0.454168966971, -0.099516789800);
const HeldBy kGiverHolds{1, 114}, kReceiverHolds{2, 139};

// Found by walking a generated start (problem seed 1722) along a joint-space line towards its
// own instrument and bisecting: PSM2 holds with grasp 37 and the needle lies 0.5 mm from
// psm2_tool_roll_link (kNear) or 0.1 mm inside it (kInside). The goal is the generated one.
const Joints kNear = joints(0.019466153319864, -0.057512958420234, 0.139099694715164,
                            2.177169802367050, 1.180611781654325, -1.276772835315544);
const Joints kInside = joints(0.066201942245691, -0.047416203278551, 0.140239507407646,
                              2.197481396237329, 1.239291197894493, -1.254529049530521);
const Joints kNearGoal = joints(-0.189010259243342, 0.057897477217413, 0.136088805880822,
                                -0.365475424708682, 1.025699641968500, 0.614898509780700);

class HandoffTest : public SceneFixture {
 protected:
  StateSpec spec(int arm, int grasp, const Joints& q) const {
    StateSpec s;
    s.arm = arm;
    s.grasp = grasp;
    s.joints = q;
    return s;
  }
  // The holder's arm moving along a joint-space line, carrying the needle, the other at home.
  std::vector<WorldSample> carried(const HeldBy& held, const Joints& a, const Joints& b) const {
    const MotionPrimitives mp(ctx());
    std::vector<Joints> path;
    mp.jointPath(a, b, &path);
    std::vector<WorldSample> out;
    for (const Joints& q : path)
      out.push_back(ctx().holding(held, q, ctx().needleFromJoints(held.arm, q, held.grasp)));
    return out;
  }
};

TEST_F(HandoffTest, ABlockedStraightApproachIsPlannedSymmetricallyAndExecutes) {
  const Pose at = ctx().needleFromJoints(1, kGiver, kGiverHolds.grasp);
  ASSERT_TRUE(ctx().checkState(query(), at, kGiverHolds).ok());
  ASSERT_TRUE(ctx().checkState(query(), at, kReceiverHolds).ok());
  const MotionPrimitives mp(ctx());
  // The premise: the straight handoff is blocked in the receiver's free path, nowhere else.
  std::vector<WorldSample> samples;
  HandoffLayout layout;
  ASSERT_EQ(mp.handoff(at, kGiverHolds, kReceiverHolds, &samples, {}, &layout),
            MotionFailure::kNone);
  const MotionCheck straight = checkMotion(ctx(), query(), samples);
  ASSERT_FALSE(straight.ok);
  EXPECT_EQ(layout.freeArmAt(straight.step), 2);

  auto space = std::make_shared<HybridStateSpace>(ctx(), HybridSpaceParams{});
  auto si = std::make_shared<ob::SpaceInformation>(space);
  SceneQuery& q = query();
  CheckCounters c1, c2, c3;
  CancelToken never;
  RegraspMotionValidator unrouted(si, mp, q, c1, never, false);
  RegraspMotionValidator routed(si, mp, q, c2, never, true);
  RegraspMotionValidator reversed(si, mp, q, c3, never, true);
  // Routes seeded as a solve with seed 7 seeds them, each with answers of its own.
  for (RegraspMotionValidator* v : {&unrouted, &routed, &reversed})
    v->startSolve(7, std::make_shared<MotionAnswers>());
  EXPECT_FALSE(unrouted.check(at, kGiverHolds, at, kReceiverHolds));
  ASSERT_TRUE(routed.check(at, kGiverHolds, at, kReceiverHolds));
  // Asked the other way round, on its own validator: the same answer and the same route.
  ASSERT_TRUE(reversed.check(at, kReceiverHolds, at, kGiverHolds));
  const HandoffRoute route = routed.route(at, kGiverHolds, kReceiverHolds);
  const HandoffRoute back = reversed.route(at, kReceiverHolds, kGiverHolds);
  EXPECT_TRUE(route.via[0].empty());
  ASSERT_FALSE(route.via[1].empty());
  ASSERT_EQ(back.via[1].size(), route.via[1].size());
  for (size_t i = 0; i < route.via[1].size(); ++i) EXPECT_EQ(back.via[1][i], route.via[1][i]);
  // The routed samples are what the check passed: they keep the rule, densely too.
  samples.clear();
  ASSERT_EQ(mp.handoff(at, kGiverHolds, kReceiverHolds, &samples, route), MotionFailure::kNone);
  EXPECT_TRUE(checkMotion(ctx(), query(), samples).ok);

  // Planned with routing from the first motion check: one handoff, taken along a route, and
  // the plan passes the independent re-check and executes.
  PlannerConfig config = PlannerConfig::defaults();
  config.route_after_motion_checks = 0;
  RegraspPlanner planner(ctx(), config);
  const PlanningResult r =
      planner.solve(HybridState{at, kGiverHolds}, HybridState{at, kReceiverHolds}, 30.0, 1);
  ASSERT_TRUE(r.solved);
  EXPECT_EQ(r.handoffs(), 1);
  bool used = false;
  for (const HandoffRoute& h : r.routes) used |= !h.via[0].empty() || !h.via[1].empty();
  EXPECT_TRUE(used);
  const Plan plan = buildPlan(planner.primitives(), r, "t");
  const PlanCheck check = checkPlan(ctx(), query(), plan);
  EXPECT_TRUE(check.ok) << (check.failures.empty() ? "" : check.failures[0]);
  Executor executor(scene_);
  const Verdict v = executeAndVerify(executor, plan, kReceiverHolds, ctx().grasps);
  EXPECT_TRUE(v.verified) << (v.failures.empty() ? "" : v.failures[0]);
}

TEST_F(HandoffTest, AStartInsideTheClearanceIsAcceptedAndPlanned) {
  const HeldBy held{2, 37};
  const WorldSample near = ctx().holding(held, kNear, ctx().needleFromJoints(2, kNear, 37));
  // The premise, measured: 0.5 mm from the instrument (to the bisection's precision).
  const SampleCheck strict = ctx().check(query(), near, true);
  ASSERT_EQ(strict.fault, Fault::kCollision);
  EXPECT_NEAR(strict.clearance, 0.0005, 1e-6);
  const std::string said = strict.describe();
  EXPECT_NE(said.find("comes within the 1 mm clearance of"), std::string::npos) << said;
  EXPECT_NE(said.find("psm2_tool_roll_link"), std::string::npos) << said;
  EXPECT_EQ(said.find("touches"), std::string::npos) << said;

  const HybridState start = resolveState(ctx(), query(), spec(2, 37, kNear), "t", "start");
  const HybridState goal = resolveState(ctx(), query(), spec(1, 3, kNearGoal), "t", "goal");
  RegraspPlanner planner(ctx());
  const PlanningResult r = planner.solve(start, goal, 30.0, 1);
  ASSERT_TRUE(r.solved);
  EXPECT_EQ(r.handoffs(), 1);
  const Plan plan = buildPlan(planner.primitives(), r, "t");
  const PlanCheck check = checkPlan(ctx(), query(), plan);
  EXPECT_TRUE(check.ok) << (check.failures.empty() ? "" : check.failures[0]);
  Executor executor(scene_);
  const Verdict v = executeAndVerify(executor, plan, goal.held, ctx().grasps);
  EXPECT_TRUE(v.verified) << (v.failures.empty() ? "" : v.failures[0]);
}

TEST_F(HandoffTest, AStartThatTouchesIsRefusedSayingSo) {
  try {
    resolveState(ctx(), query(), spec(2, 37, kInside), "start.json", "start");
    FAIL() << "a needle 0.1 mm inside the instrument was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("start.json"), std::string::npos) << m;
    EXPECT_NE(m.find("psm2_tool_roll_link touches needle"), std::string::npos) << m;
    EXPECT_EQ(m.find("clearance"), std::string::npos) << m;
  }
}

TEST_F(HandoffTest, CollisionMessagesSayTouchesOnlyWhenThePairTouches) {
  SampleCheck c;
  c.fault = Fault::kCollision;
  c.contacts = {ContactPair{"psm1_tool_roll_link", "needle", 0.0004}};
  EXPECT_EQ(c.describe(), "psm1_tool_roll_link comes within the 1 mm clearance of needle (0.4 mm)");
  // The nearest pair names the fault, wherever it is listed.
  c.contacts.push_back(ContactPair{"psm2_shaft", "endoscope_column", -0.0002});
  EXPECT_EQ(c.describe(), "psm2_shaft touches endoscope_column");
}

TEST_F(HandoffTest, LeavingAnEndMayOnlyMoveAwayFromWhatItIsNear) {
  const HeldBy held{2, 37};
  // Away: from 0.5 mm outward along the line the bisection came in on, reversed.
  const Joints away = kNear + 3.0 * (kNear - kInside);
  const std::vector<WorldSample> leaving = carried(held, kNear, away);
  ASSERT_GE(leaving.size(), 3u);
  EXPECT_FALSE(checkMotion(ctx(), query(), leaving).ok) << "strictly, the first sample is inside";
  const MotionCheck from_end = checkMotion(ctx(), query(), leaving, false, MotionEnds{true, false});
  EXPECT_TRUE(from_end.ok) << from_end.why.describe();
  // The same motion arriving at the end: allowed at its last sample, the same samples.
  std::vector<WorldSample> arriving(leaving.rbegin(), leaving.rend());
  EXPECT_TRUE(checkMotion(ctx(), query(), arriving, false, MotionEnds{false, true}).ok);
  // First towards the instrument, though never touching (0.5 mm to about 0.25 mm), then away
  // and out of the clearance within the stretch: refused, for coming closer.
  const Joints mid = kNear + 0.5 * (kInside - kNear);
  std::vector<WorldSample> closer = carried(held, kNear, mid);
  const std::vector<WorldSample> out = carried(held, mid, away);
  closer.insert(closer.end(), out.begin() + 1, out.end());
  const MotionCheck towards = checkMotion(ctx(), query(), closer, true, MotionEnds{true, false});
  EXPECT_FALSE(towards.ok);
  EXPECT_EQ(towards.why.fault, Fault::kCollision);
  // Staying inside longer than the stretch: refused too (towards the instrument and stopping
  // there never leaves).
  const std::vector<WorldSample> stays = carried(held, kNear, mid);
  EXPECT_FALSE(checkMotion(ctx(), query(), stays, false, MotionEnds{true, false}).ok);
  // The plan checker holds a plan's first samples to the same rule: a plan that moves closer
  // to what its start is near is refused.
  Plan plan;
  Motion m;
  m.type = Motion::Type::kTransfer;
  for (size_t i = 0; i < closer.size(); ++i) {
    TrajectorySample s;
    static_cast<ArmsState&>(s) = closer[i];
    s.t = 0.1 * static_cast<double>(i);
    m.trajectory.push_back(s);
  }
  plan.motions.push_back(m);
  plan.waypoints = {HybridState{closer.front().needle, held},
                    HybridState{closer.back().needle, held}};
  EXPECT_FALSE(checkPlan(ctx(), query(), plan).ok);
}

// The validator checks a handoff in three pieces, the part at the needle first: it answers as
// the check of the whole handoff does, and refuses one that collides at the needle.
TEST_F(HandoffTest, AHandoffThatCollidesAtTheNeedleIsRefused) {
  // The grasp pair of a benchmark problem (1 handoff, trial 74 of seed 1) whose direct handoff
  // collides at the needle at most poses where both hold; poses drawn until both hold, seeded.
  const HeldBy giver{1, 127}, receiver{2, 34};
  const MotionPrimitives mp(ctx());
  auto space = std::make_shared<HybridStateSpace>(ctx(), HybridSpaceParams{});
  auto si = std::make_shared<ob::SpaceInformation>(space);
  SceneQuery& q = query();
  std::mt19937 rng(1);
  int at_needle = 0, tried = 0;
  for (int draw = 0; draw < 20000 && tried < 8; ++draw) {
    const Pose at = ctx().needleFromJoints(1, PsmKinematics::uniformWithinLimits(rng), giver.grasp);
    if (!ctx().checkState(query(), at, giver).ok() || !ctx().checkState(query(), at, receiver).ok())
      continue;
    std::vector<WorldSample> whole;
    HandoffLayout layout;
    if (mp.handoff(at, giver, receiver, &whole, {}, &layout) != MotionFailure::kNone) continue;
    ++tried;
    const std::vector<WorldSample> core(whole.begin() + static_cast<long>(layout.end[1]),
                                        whole.begin() + static_cast<long>(layout.begin[0]));
    const bool core_ok = checkMotion(ctx(), q, core).ok;
    const bool whole_ok = checkMotion(ctx(), q, whole).ok;
    // Without routes, so that the answer is the straight handoff's.
    CheckCounters counters;
    CancelToken never;
    const RegraspMotionValidator validator(si, mp, q, counters, never);
    EXPECT_EQ(validator.check(at, giver, at, receiver), whole_ok) << "draw " << draw;
    EXPECT_TRUE(core_ok || !whole_ok) << "draw " << draw;
    at_needle += !core_ok;
  }
  EXPECT_EQ(tried, 8);
  EXPECT_GE(at_needle, 1);
}

}  // namespace
}  // namespace nr
