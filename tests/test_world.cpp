// The world's one rule and its motion check: what World::check refuses, that MotionBound really
// bounds how far points travel along a step, and that a plan whose every sample is valid is
// still refused when the straight step between two samples passes through the endoscope.
#include <gtest/gtest.h>

#include <random>

#include "scene_fixture.h"
#include "world/motion_check.h"
#include "world/motion_primitives.h"
#include "world/plan_checker.h"

namespace nr {
namespace {

class WorldTest : public SceneFixture {
 protected:
  // PSM1 holding the needle with the nominal grasp at q.
  WorldSample held(const Joints& q) const {
    return ctx().holding({1, 147}, q, ctx().needleFromJoints(1, q, 147));
  }
  static Joints reference() {
    Joints q;
    q << 0.1, -0.05, 0.16, 0.3, 0.0, 0.2;
    return q;
  }
};

TEST_F(WorldTest, CheckRefusesEachBrokenRuleWithItsFault) {
  const WorldSample good = held(reference());
  ASSERT_TRUE(ctx().check(good).ok()) << ctx().check(good, true).describe();

  WorldSample nobody = good;
  nobody.grasp[0] = -1;
  EXPECT_EQ(ctx().check(nobody).fault, Fault::kNoHolder);

  WorldSample past = good;
  past.q[1][4] = 2.0;  // the resting arm's wrist pitch past 1.57
  const SampleCheck limits = ctx().check(past, true);
  EXPECT_EQ(limits.fault, Fault::kJointLimits);
  EXPECT_NE(limits.describe().find("PSM2 joint wrist_pitch"), std::string::npos);

  WorldSample moved = good;
  moved.needle.translation().x() += 1e-4;  // 0.1 mm off where the holder puts it
  EXPECT_EQ(ctx().check(moved).fault, Fault::kHoldersDisagree);

  // Both arms holding in one sector (147 and 0 are both in sector 0), at a pose both reach.
  ASSERT_EQ(ctx().grasps.sector(0), ctx().grasps.sector(147));
  std::mt19937 rng(1);
  bool found = false;
  for (int draw = 0; draw < 100000 && !found; ++draw) {
    WorldSample both = held(PsmKinematics::uniformWithinLimits(rng));
    const IkResult ik = ctx().holdingJoints(2, both.needle, 0);
    if (!ik.ok()) continue;
    both.q[1] = ik.q;
    both.grasp[1] = 0;
    found = true;
    EXPECT_EQ(ctx().check(both).fault, Fault::kSameSector);
  }
  EXPECT_TRUE(found);

  // Outside the view: the needle held far to the side, straight up from PSM1's RCM.
  Joints up = PsmKinematics::home();
  up[2] = 0.06;
  EXPECT_EQ(ctx().check(held(up)).fault, Fault::kOutOfView);

  Joints into_scope;
  into_scope << -0.2, 0.6, 0.2, 0, 0, 0;
  const SampleCheck hit = ctx().check(held(into_scope), true);
  EXPECT_EQ(hit.fault, Fault::kCollision);
  EXPECT_NE(hit.describe().find("endoscope_column"), std::string::npos) << hit.describe();
}

TEST_F(WorldTest, CheckStateFindsTheJointsOrSaysWhyNot) {
  WorldSample at;
  const Pose p = ctx().needleFromJoints(1, reference(), 147);
  ASSERT_TRUE(ctx().checkState(p, {1, 147}, false, &at).ok());
  EXPECT_LT((at.q[0] - reference()).norm(), 1e-8);
  EXPECT_EQ(at.q[1], PsmKinematics::home()) << "the other arm rests at home";
  Pose far = p;
  far.translation() << 0, 0, -0.5;
  const SampleCheck c = ctx().checkState(far, {1, 147}, true);
  EXPECT_EQ(c.fault, Fault::kUnreachable);
  EXPECT_EQ(ctx().checkState(p, {3, 147}).fault, Fault::kBadHolder);
  EXPECT_EQ(ctx().checkState(p, {1, 148}).fault, Fault::kBadHolder);
}

// Points tracked along a step: each collision geom's centre and the ends of its long axis.
std::vector<Eigen::Vector3d> trackedPoints(const mjModel* m, const mjData* d,
                                           const std::vector<int>& geoms) {
  std::vector<Eigen::Vector3d> pts;
  for (int g : geoms) {
    const Eigen::Vector3d c = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g);
    const Eigen::Matrix3d r =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
    pts.push_back(c);
    const double half =
        m->geom_type[g] == mjGEOM_CAPSULE ? m->geom_size[3 * g + 1] : m->geom_size[3 * g + 2];
    for (double s : {-1.0, 1.0}) pts.push_back(c + s * half * r.col(2));
  }
  return pts;
}

// The bound is an upper bound: on random steps of both arms (the needle held by PSM1), no
// tracked point of a collision geom (visual-only geoms never collide and are not bounded),
// measured at 200 points along the step, travels further than the bound.
TEST_F(WorldTest, MotionBoundIsNeverBelowHowFarPointsTravel) {
  std::mt19937 rng(3);
  const MotionBound bound(*scene_);
  const mjModel* m = scene_->planningModel();
  std::vector<int> geoms;
  for (int g = 0; g < m->ngeom; ++g) {
    const bool collides = m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0;
    if (collides && (scene_->armOfBody(m->geom_bodyid[g]) != 0 || scene_->isNeedleGeom(g)))
      geoms.push_back(g);
  }
  SceneQuery query(scene_);
  std::normal_distribution<double> step(0, 0.05);
  double tightest = 0;
  for (int trial = 0; trial < 200; ++trial) {
    WorldSample a = held(PsmKinematics::uniformWithinLimits(rng));
    a.q[1] = PsmKinematics::uniformWithinLimits(rng);
    a.jaw[1] = 0.2;
    WorldSample b = a;
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 6; ++j) b.q[k][j] += (j == 2 ? 0.1 : 1.0) * step(rng);
    b.jaw[1] = 0.0;
    query.set(a);
    const double limit = bound(query.data(), a, b);
    std::vector<Eigen::Vector3d> last = trackedPoints(m, query.data(), geoms);
    std::vector<double> travelled(last.size(), 0.0);
    for (int i = 1; i <= 200; ++i) {
      query.set(between(ctx(), a, b, i / 200.0));
      const std::vector<Eigen::Vector3d> now = trackedPoints(m, query.data(), geoms);
      for (size_t p = 0; p < now.size(); ++p) travelled[p] += (now[p] - last[p]).norm();
      last = now;
    }
    const double most = *std::max_element(travelled.begin(), travelled.end());
    ASSERT_LE(most, limit) << "trial " << trial;
    tightest = std::max(tightest, most / limit);
  }
  // A bound ten times too loose would still pass the above but cost ten times the checks.
  EXPECT_GT(tightest, 0.3) << "the bound is far looser than it needs to be";
}

// A step whose ends are both valid but whose inside passes through the endoscope: PSM1 holds
// the needle in view (the reference pose) and PSM2, holding nothing, turns its outer yaw or
// pitch by 0.25 rad so that its 8 mm shaft jumps the 12 mm column, as a receiver on its way
// in might. Found by a fixed-seed search for a middle that hits the column and ends that are
// clear. (Under the plan checker's 0.1 rad jump guard no shaft clears the column in one step;
// the test raises the guard for this step.)
struct HiddenCrossing {
  WorldSample a, b;
};
HiddenCrossing findHiddenCrossing(const World& world, const WorldSample& holding) {
  std::mt19937 rng(17);
  SceneQuery& query = world.queries.local();
  auto with = [&](const Joints& q2) {
    WorldSample s = holding;
    s.q[1] = q2;
    return s;
  };
  for (int draw = 0; draw < 200000; ++draw) {
    const Joints mid = PsmKinematics::uniformWithinLimits(rng);
    std::vector<ContactPair> why;
    if (!query.inCollision(with(mid), &why) || why.size() != 1 ||
        (why.front().body1 != "endoscope_column" && why.front().body2 != "endoscope_column"))
      continue;
    for (int j = 0; j < 2; ++j) {
      Joints qa = mid, qb = mid;
      qa[j] -= 0.125;
      qb[j] += 0.125;
      const WorldSample a = with(qa), b = with(qb);
      if (world.check(a).ok() && world.check(b).ok()) return HiddenCrossing{a, b};
    }
  }
  return {};
}

TEST_F(WorldTest, AStepThroughTheEndoscopeIsCaughtBetweenValidSamples) {
  const HiddenCrossing x = findHiddenCrossing(ctx(), held(reference()));
  ASSERT_TRUE(ctx().check(x.a).ok() && ctx().check(x.b).ok()) << "no such step found";

  // As a motion the planner would check.
  const MotionCheck motion = checkMotion(ctx(), {x.a, x.b}, true);
  EXPECT_FALSE(motion.ok);
  EXPECT_TRUE(motion.inside);
  EXPECT_NE(motion.why.describe().find("endoscope_column"), std::string::npos)
      << motion.why.describe();

  // As a plan: two samples, each valid, one step apart.
  Plan plan;
  plan.waypoints = {HybridState{x.a.needle, {1, 147}}, HybridState{x.b.needle, {1, 147}}};
  Motion m;
  m.held = {1, 147};
  for (const WorldSample* s : {&x.a, &x.b}) {
    TrajectorySample t;
    static_cast<ArmsState&>(t) = *s;
    t.t = m.trajectory.empty() ? 0.0 : 0.5;
    m.trajectory.push_back(t);
  }
  plan.motions.push_back(m);
  PlanCheckTolerances tol;
  tol.max_joint_step_rad = 0.3;  // let this one long step through the jump guard
  const PlanCheck check = checkPlan(ctx(), plan, tol);
  ASSERT_FALSE(check.ok);
  ASSERT_EQ(check.failures.size(), 1u) << "the samples themselves are valid";
  EXPECT_NE(check.failures[0].find("inside the step"), std::string::npos) << check.failures[0];
  EXPECT_NE(check.failures[0].find("endoscope_column"), std::string::npos) << check.failures[0];
  EXPECT_GT(check.queries, 2) << "the step was sub-sampled";
}

// Both directions of a motion are the same samples reversed, bit for bit, also for a pure
// rotation of the needle (whose two ends have the same position).
TEST_F(WorldTest, MotionsAreTheSameSamplesBothWaysEvenForAPureRotation) {
  const MotionPrimitives mp(ctx());
  const Pose a = ctx().needleFromJoints(1, reference(), 147);
  Pose b = a;
  b.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix() * a.linear();
  ASSERT_EQ(a.translation(), b.translation());
  std::vector<WorldSample> ab, ba;
  ASSERT_EQ(mp.transfer(a, b, {1, 147}, &ab), MotionFailure::kNone);
  ASSERT_EQ(mp.transfer(b, a, {1, 147}, &ba), MotionFailure::kNone);
  ASSERT_EQ(ab.size(), ba.size());
  ASSERT_GT(ab.size(), 2u);
  for (size_t i = 0; i < ab.size(); ++i) {
    const WorldSample& x = ab[i];
    const WorldSample& y = ba[ba.size() - 1 - i];
    EXPECT_EQ(x.q[0], y.q[0]) << i;
    EXPECT_TRUE(x.needle.matrix() == y.needle.matrix()) << i;
  }
  EXPECT_NE(MotionPrimitives::poseBefore(a, b), MotionPrimitives::poseBefore(b, a));
}

}  // namespace
}  // namespace nr
