// The world's one rule and its motion check: what World::check refuses, that MotionBound really
// bounds how far points travel along a step, and that a plan whose every sample is valid is
// still refused when the straight step between two samples passes through the endoscope.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "motion/motion_check.h"
#include "motion/motion_primitives.h"
#include "plan_check/plan_checker.h"
#include "scene_fixture.h"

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
  ASSERT_TRUE(ctx().check(query(), good).ok()) << ctx().check(query(), good, true).describe();

  WorldSample nobody = good;
  nobody.grasp[0] = -1;
  EXPECT_EQ(ctx().check(query(), nobody).fault, Fault::kNoHolder);

  WorldSample past = good;
  past.q[1][4] = 2.0;  // the resting arm's wrist pitch past 1.57
  const SampleCheck limits = ctx().check(query(), past, true);
  EXPECT_EQ(limits.fault, Fault::kJointLimits);
  EXPECT_NE(limits.describe().find("PSM2 joint wrist_pitch"), std::string::npos);

  WorldSample moved = good;
  moved.needle.translation().x() += 1e-4;  // 0.1 mm off where the holder puts it
  EXPECT_EQ(ctx().check(query(), moved).fault, Fault::kHoldersDisagree);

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
    EXPECT_EQ(ctx().check(query(), both).fault, Fault::kSameSector);
  }
  EXPECT_TRUE(found);

  // Outside the view: the needle held far to the side, straight up from PSM1's RCM.
  Joints up = PsmKinematics::home();
  up[2] = 0.06;
  EXPECT_EQ(ctx().check(query(), held(up)).fault, Fault::kOutOfView);

  Joints into_scope;
  into_scope << -0.2, 0.6, 0.2, 0, 0, 0;
  const SampleCheck hit = ctx().check(query(), held(into_scope), true);
  EXPECT_EQ(hit.fault, Fault::kCollision);
  EXPECT_NE(hit.describe().find("endoscope_column"), std::string::npos) << hit.describe();
}

TEST_F(WorldTest, CheckStateFindsTheJointsOrSaysWhyNot) {
  WorldSample at;
  const Pose p = ctx().needleFromJoints(1, reference(), 147);
  ASSERT_TRUE(ctx().checkState(query(), p, {1, 147}, false, &at).ok());
  EXPECT_LT((at.q[0] - reference()).norm(), 1e-8);
  EXPECT_EQ(at.q[1], PsmKinematics::home()) << "the other arm rests at home";
  Pose far = p;
  far.translation() << 0, 0, -0.5;
  const SampleCheck c = ctx().checkState(query(), far, {1, 147}, true);
  EXPECT_EQ(c.fault, Fault::kUnreachable);
  EXPECT_EQ(ctx().checkState(query(), p, {3, 147}).fault, Fault::kBadHolder);
  EXPECT_EQ(ctx().checkState(query(), p, {1, 148}).fault, Fault::kBadHolder);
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
  SceneQuery query(world.scene);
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
      if (world.check(query, a).ok() && world.check(query, b).ok()) return HiddenCrossing{a, b};
    }
  }
  return {};
}

TEST_F(WorldTest, AStepThroughTheEndoscopeIsCaughtBetweenValidSamples) {
  const HiddenCrossing x = findHiddenCrossing(ctx(), held(reference()));
  ASSERT_TRUE(ctx().check(query(), x.a).ok() && ctx().check(query(), x.b).ok())
      << "no such step found";

  // As a motion the planner would check.
  const MotionCheck motion = checkMotion(ctx(), query(), {x.a, x.b}, true);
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
  const PlanCheck check = checkPlan(ctx(), query(), plan, tol);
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

namespace nr {
namespace {

// Independent geometry for the test below: exact segment-segment and point-to-box distances.
double segmentSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                      const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  // Dense parameter search refined by the closed form for one parameter: exact enough for a
  // 0.01 mm tolerance on segments up to 0.3 m.
  double best = 1e9;
  const Eigen::Vector3d u = p1 - p0, v = q1 - q0;
  for (int i = 0; i <= 2000; ++i) {
    const Eigen::Vector3d p = p0 + u * (i / 2000.0);
    const double t =
        v.squaredNorm() > 0 ? std::clamp((p - q0).dot(v) / v.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (q0 + t * v)).norm());
  }
  return best;
}
double pointBox(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Matrix3d& r,
                const Eigen::Vector3d& half) {
  const Eigen::Vector3d l = r.transpose() * (p - c);
  return (l.cwiseAbs() - half).cwiseMax(0.0).norm();
}
std::vector<Eigen::Vector3d> boxSurface(const Eigen::Vector3d& c, const Eigen::Matrix3d& r,
                                        const Eigen::Vector3d& half, double h) {
  std::vector<Eigen::Vector3d> pts;
  for (int f = 0; f < 3; ++f)
    for (int s = -1; s <= 1; s += 2) {
      const int a = (f + 1) % 3, b = (f + 2) % 3;
      const int na = std::max(1, static_cast<int>(2 * half[a] / h)),
                nb = std::max(1, static_cast<int>(2 * half[b] / h));
      for (int i = 0; i <= na; ++i)
        for (int j = 0; j <= nb; ++j) {
          Eigen::Vector3d l;
          l[f] = s * half[f];
          l[a] = half[a] * (2.0 * i / na - 1);
          l[b] = half[b] * (2.0 * j / nb - 1);
          pts.push_back(c + r * l);
        }
    }
  return pts;
}

// Conservative advancement trusts the distances MuJoCo reports within the query margin. On
// random close configurations of both instruments and the needle, every pair the planning
// model asks is held against independent geometry: a reported distance is never above the true
// one (beyond the 0.05 mm sampling of box surfaces), and a pair not reported is truly no closer
// than its margin; the jaws' enclosing capsules are never further than the boxes they enclose.
TEST_F(WorldTest, OwnNarrowPhaseFindsExactlyWhatMjCollisionFinds) {
  // Near configurations (PSM2 pointed at the needle PSM1 holds, backed off 0-20 mm, sometimes
  // at home, jaws open or closed) on every kind of model a query uses.
  mjData* d = mj_makeData(scene_->planningModel());
  SceneQuery query(scene_);
  std::mt19937 rng(21);
  long compared = 0;
  int samples = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    WorldSample s = held(PsmKinematics::uniformWithinLimits(rng));
    const int grasp = std::uniform_int_distribution<int>(0, 146)(rng);
    const IkResult ik = ctx().holdingJoints(2, s.needle, grasp);
    if (!ik.ok()) continue;
    if (trial % 5 != 0) {
      s.q[1] = ik.q;
      s.q[1][2] -= std::uniform_real_distribution<double>(0.0, 0.02)(rng);
      s.jaw[1] = std::uniform_real_distribution<double>(0.0, 0.8)(rng);
      s.at_needle[1] = trial % 3 == 0;
    }
    ++samples;
    for (const bool distances : {true, false}) {
      query.proximity(s, nullptr, distances);
      const unsigned v = SceneQuery::variantOf(s);
      const mjModel* m = distances ? scene_->planningModel(v) : scene_->clearanceModel(v);
      writeSample(*scene_, s, d->qpos);
      mj_kinematics(m, d);
      mj_collision(m, d);
      std::vector<std::tuple<int, int, double>> ours, theirs;
      for (const SceneQuery::GeomContact& k : query.contacts()) {
        const auto [a, b] = std::minmax(k.geom1, k.geom2);
        ours.emplace_back(a, b, k.dist);
      }
      for (int i = 0; i < d->ncon; ++i) {
        const auto [a, b] = std::minmax(d->contact[i].geom1, d->contact[i].geom2);
        theirs.emplace_back(a, b, d->contact[i].dist);
      }
      std::sort(ours.begin(), ours.end());
      std::sort(theirs.begin(), theirs.end());
      // The same collision functions on the same frames: the same numbers, bit for bit.
      ASSERT_EQ(ours, theirs) << "trial " << trial << (distances ? " (distances)" : "");
      compared += static_cast<long>(theirs.size());
    }
  }
  mj_deleteData(d);
  EXPECT_GT(samples, 300);
  EXPECT_GT(compared, 5000) << "the premise: many contacts compared";
}

TEST_F(WorldTest, ReportedDistancesAreNeverAboveTheTrueOnes) {
  mjData* d = mj_makeData(scene_->planningModel());
  const mjModel* m = nullptr;
  std::mt19937 rng(8);
  const double h = 0.00005;
  int pairs_tested = 0, boxes_tested = 0;
  auto segment = [&](int g, Eigen::Vector3d* a, Eigen::Vector3d* b) {
    const Eigen::Vector3d c = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g);
    const Eigen::Vector3d z(d->geom_xmat[9 * g + 2], d->geom_xmat[9 * g + 5],
                            d->geom_xmat[9 * g + 8]);
    *a = c - m->geom_size[3 * g + 1] * z;
    *b = c + m->geom_size[3 * g + 1] * z;
  };
  auto frame = [&](int g) {
    return Eigen::Matrix3d(
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g));
  };
  for (int trial = 0; trial < 400 && pairs_tested < 4000; ++trial) {
    // PSM1 holds the needle; PSM2 is put near it by pointing its tool at the needle.
    WorldSample s = held(PsmKinematics::uniformWithinLimits(rng));
    m = scene_->planningModel(SceneQuery::variantOf(s));  // what the planner would ask
    const IkResult ik =
        ctx().holdingJoints(2, s.needle, std::uniform_int_distribution<int>(0, 146)(rng));
    if (!ik.ok()) continue;
    s.q[1] = ik.q;
    s.q[1][2] -= std::uniform_real_distribution<double>(0.0, 0.02)(rng);  // back off 0-20 mm
    writeSample(*scene_, s, d->qpos);
    mj_kinematics(m, d);
    mj_collision(m, d);
    std::map<std::pair<int, int>, double> reported;
    bool touching = false;
    for (int i = 0; i < d->ncon; ++i) {
      const auto key = std::minmax(d->contact[i].geom1, d->contact[i].geom2);
      auto it = reported.find(key);
      reported[key] =
          it == reported.end() ? d->contact[i].dist : std::min(it->second, d->contact[i].dist);
      touching = touching || d->contact[i].dist < 0.0005;
    }
    if (touching) continue;  // surface distances say nothing of penetration
    for (int g1 = 0; g1 < m->ngeom; ++g1)
      for (int g2 = g1 + 1; g2 < m->ngeom; ++g2) {
        const bool asked = (m->geom_contype[g1] & m->geom_conaffinity[g2]) ||
                           (m->geom_contype[g2] & m->geom_conaffinity[g1]);
        if (!asked || m->geom_bodyid[g1] == m->geom_bodyid[g2]) continue;
        const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
        if (m->body_parentid[b1] == b2 || m->body_parentid[b2] == b1) continue;
        if (scene_->armOfBody(b1) != 0 && scene_->armOfBody(b1) == scene_->armOfBody(b2))
          continue;  // within one arm: excluded by construction
        double truth;
        const int t1 = m->geom_type[g1], t2 = m->geom_type[g2];
        if (t1 == mjGEOM_CAPSULE && t2 == mjGEOM_CAPSULE) {
          Eigen::Vector3d a0, a1, b0, b1v;
          segment(g1, &a0, &a1);
          segment(g2, &b0, &b1v);
          truth = segmentSegment(a0, a1, b0, b1v) - m->geom_size[3 * g1] - m->geom_size[3 * g2];
        } else {
          const int box = t1 == mjGEOM_BOX ? g1 : g2, other = box == g1 ? g2 : g1;
          const Eigen::Vector3d c = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * box);
          const Eigen::Vector3d half(m->geom_size[3 * box], m->geom_size[3 * box + 1],
                                     m->geom_size[3 * box + 2]);
          const std::vector<Eigen::Vector3d> pts = boxSurface(c, frame(box), half, h);
          truth = 1e9;
          if (m->geom_type[other] == mjGEOM_BOX) {
            const Eigen::Vector3d co = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * other);
            const Eigen::Vector3d ho(m->geom_size[3 * other], m->geom_size[3 * other + 1],
                                     m->geom_size[3 * other + 2]);
            for (const Eigen::Vector3d& p : pts)
              truth = std::min(truth, pointBox(p, co, frame(other), ho));
            ++boxes_tested;
          } else {
            Eigen::Vector3d a0, a1;
            segment(other, &a0, &a1);
            for (const Eigen::Vector3d& p : pts) {
              const Eigen::Vector3d v = a1 - a0;
              const double t = std::clamp((p - a0).dot(v) / v.squaredNorm(), 0.0, 1.0);
              truth = std::min(truth, (p - (a0 + t * v)).norm() - m->geom_size[3 * other]);
            }
          }
          truth -= 0.0;  // truth is now an upper bound of the true distance, within h of it
        }
        const double margin = std::max(m->geom_margin[g1], m->geom_margin[g2]);
        const auto it = reported.find(std::minmax(g1, g2));
        ++pairs_tested;
        if (it != reported.end())
          ASSERT_LE(it->second, truth + 1e-5)
              << mj_id2name(m, mjOBJ_GEOM, g1) << " - " << mj_id2name(m, mjOBJ_GEOM, g2);
        else
          ASSERT_GE(truth + 2 * h, margin) << "missed: " << mj_id2name(m, mjOBJ_GEOM, g1) << " - "
                                           << mj_id2name(m, mjOBJ_GEOM, g2);
      }
  }
  mj_deleteData(d);
  EXPECT_GT(pairs_tested, 1000);
  EXPECT_GT(boxes_tested, 20) << "jaw against jaw was tested too";
}

}  // namespace
}  // namespace nr

namespace nr {
namespace {

// Two parts on one arm move together but for the joints that carry only one of them: the
// needle and its holder's wrist and shaft. On random steps of the holder, the path of the
// needle's tracked points seen from the other part's body never exceeds their approach bound.
TEST_F(WorldTest, ApproachOfPartsOnOneArmBoundsTheirRelativeTravel) {
  std::mt19937 rng(12);
  const MotionBound bound(*scene_);
  const mjModel* m = scene_->planningModel();
  SceneQuery query(scene_);
  std::normal_distribution<double> step(0, 0.05);
  const std::vector<CollisionPart>& parts = scene_->collisionParts();
  int needle = -1;  // the needle's part: the one its holder carries (arm -1)
  for (size_t p = 0; p < parts.size(); ++p)
    if (parts[p].arm == -1) needle = static_cast<int>(p);
  int pairs = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const WorldSample a = held(PsmKinematics::uniformWithinLimits(rng));
    WorldSample b = a;
    for (int j = 0; j < 6; ++j) b.q[0][j] += (j == 2 ? 0.1 : 1.0) * step(rng);
    b.needle = ctx().needleFromJoints(1, b.q[0], 147);
    query.set(a);
    const Reach reach = bound.reach(query.data(), a);
    PathLength path;
    path.add(a, b);
    for (size_t p = 0; p < parts.size(); ++p) {
      if (parts[p].arm != 1) continue;
      const double limit = bound.approach(reach, needle, static_cast<int>(p), path);
      const int body = parts[p].body;
      auto inBody = [&](const mjData* d) {
        const Pose frame = bodyPose(d, body).inverse();
        std::vector<Eigen::Vector3d> pts;
        for (int g : scene_->needleGeoms()) {
          const Eigen::Vector3d c = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g);
          const Eigen::Vector3d z(d->geom_xmat[9 * g + 2], d->geom_xmat[9 * g + 5],
                                  d->geom_xmat[9 * g + 8]);
          for (double s : {-1.0, 0.0, 1.0})
            pts.push_back(frame * (c + s * m->geom_size[3 * g + 1] * z));
        }
        return pts;
      };
      query.set(a);
      std::vector<Eigen::Vector3d> last = inBody(query.data());
      double most = 0;
      std::vector<double> travelled(last.size(), 0.0);
      for (int i = 1; i <= 100; ++i) {
        query.set(between(ctx(), a, b, i / 100.0));
        const std::vector<Eigen::Vector3d> now = inBody(query.data());
        for (size_t k = 0; k < now.size(); ++k) {
          travelled[k] += (now[k] - last[k]).norm();
          most = std::max(most, travelled[k]);
        }
        last = now;
      }
      // 1e-9 m: the two bodies' poses come from different chains of products; where no joint
      // moves one against the other (the jaws, welded to the same wrist) only rounding remains.
      ASSERT_LE(most, limit + 1e-9) << "trial " << trial << ", part " << p;
      ++pairs;
    }
  }
  EXPECT_GT(pairs, 100);
}

// The motion check against a dense one on many motions: transfers and handoffs from random
// valid states. Dense: every sample queried (the clearance) and twenty configurations inside
// every step (half of it). Whatever the motion check passes, the dense check passes too, and it
// asks far fewer queries.
TEST_F(WorldTest, MotionCheckNeverPassesWhatADenseCheckRefuses) {
  std::mt19937 rng(31);
  const MotionPrimitives mp(ctx());
  SceneQuery& scratch = query();
  int motions = 0, passed = 0, refused_by_both = 0;
  long fast_queries = 0, dense_queries = 0;
  std::uniform_int_distribution<int> grasp(0, 146);
  for (int draw = 0; draw < 3000 && motions < 120; ++draw) {
    const Joints q = PsmKinematics::uniformWithinLimits(rng);
    const HeldBy h{1 + static_cast<int>(rng() % 2), grasp(rng)};
    const Pose p = ctx().needleFromJoints(h.arm, q, h.grasp);
    if (!ctx().checkState(scratch, p, h).ok()) continue;
    std::vector<WorldSample> s;
    if (rng() % 2) {
      Pose to = p;
      to.translation() += Eigen::Vector3d(std::normal_distribution<double>(0, 0.015)(rng),
                                          std::normal_distribution<double>(0, 0.015)(rng),
                                          std::normal_distribution<double>(0, 0.015)(rng));
      if (mp.transfer(p, to, h, &s) != MotionFailure::kNone) continue;
    } else {
      const HeldBy r{otherArm(h.arm), grasp(rng)};
      if (mp.handoff(p, h, r, &s) != MotionFailure::kNone) continue;
    }
    ++motions;
    const long q0 = scratch.queries();
    const MotionCheck fast = checkMotion(ctx(), scratch, s);
    fast_queries += scratch.queries() - q0;
    bool dense = true;
    const long q1 = scratch.queries();
    for (size_t i = 0; i < s.size() && dense; ++i) {
      dense = ctx().check(scratch, s[i]).ok();
      for (int k = 1; k < 20 && dense && i + 1 < s.size(); ++k)
        dense = ctx()
                    .check(scratch, between(ctx(), s[i], s[i + 1], k / 20.0), false,
                           0.5 * SceneModel::kPlanningClearance)
                    .ok();
    }
    dense_queries += scratch.queries() - q1;
    if (fast.ok) {
      ++passed;
      ASSERT_TRUE(dense) << "motion " << motions << " passed but a dense check refuses it";
    } else {
      refused_by_both += !dense;
    }
  }
  std::printf(
      "[ note ] %d motions: %d passed; of the %d refused, %d refused densely too; %ld "
      "queries against %ld dense\n",
      motions, passed, motions - passed, refused_by_both, fast_queries, dense_queries);
  EXPECT_GE(motions, 100);
  EXPECT_GT(passed, 10) << "some valid motions, else the comparison says nothing";
  EXPECT_GT(motions - passed, 10) << "some refused ones too";
  EXPECT_LT(fast_queries * 10, dense_queries) << "the check asks far fewer queries";
}

}  // namespace
}  // namespace nr
