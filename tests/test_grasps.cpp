#include <gtest/gtest.h>

#include "grasps/grasp_set.h"
#include "grasps/handoff_rules.h"

namespace nr {
namespace {

TEST(GraspSet, PaperSetHas148GraspsIn64_42_42Sectors) {
  const GraspSet& g = GraspSet::paper();
  ASSERT_EQ(g.size(), 148);
  int count[3] = {0, 0, 0};
  for (int i = 0; i < g.size(); ++i) ++count[g.sector(i)];
  EXPECT_EQ(count[0], 64);
  EXPECT_EQ(count[1], 42);
  EXPECT_EQ(count[2], 42);
}

TEST(GraspSet, IndexFollowsDepthPlaneArcAndLastIsNominal) {
  const GraspSet& g = GraspSet::paper();
  // index = 49 i_d + 7 i_b + i_t
  const GraspParams& p = g[49 * 2 + 7 * 3 + 5].params;
  EXPECT_DOUBLE_EQ(p.depth, 0.004);
  EXPECT_NEAR(p.plane, -3.1415 + 3 * 1.04716, 1e-12);
  EXPECT_NEAR(p.arc, 0.0833 + 5 * 0.44025, 1e-12);
  const GraspParams& n = g[147].params;
  EXPECT_DOUBLE_EQ(n.depth, 0.003);
  EXPECT_DOUBLE_EQ(n.tilt, 0.0);
  EXPECT_DOUBLE_EQ(n.plane, 0.0);
  EXPECT_DOUBLE_EQ(n.arc, 0.0833);
}

// The grasped arc point sits on the tip z axis at z = -depth with the wire along tip x; every
// transform is a proper rotation. 1e-12: exact up to rounding.
TEST(GraspSet, GraspedPointLiesBetweenTheJawsWithTheWireAlongX) {
  const GraspSet& g = GraspSet::paper();
  for (int i = 0; i < g.size(); ++i) {
    const Grasp& grasp = g[i];
    const double t = grasp.params.arc;
    const Eigen::Vector3d on_arc(kNeedleRadius * std::cos(t), kNeedleRadius * std::sin(t), 0);
    const Eigen::Vector3d tangent(-std::sin(t), std::cos(t), 0);
    const Eigen::Vector3d p = grasp.needle_in_tip * on_arc;
    EXPECT_NEAR((p - Eigen::Vector3d(0, 0, -grasp.params.depth)).norm(), 0, 1e-12) << i;
    const Eigen::Vector3d dir = grasp.needle_in_tip.linear() * tangent;
    EXPECT_NEAR(std::abs(dir.x()), 1.0, 1e-12) << i;
    EXPECT_NEAR(grasp.needle_in_tip.linear().determinant(), 1.0, 1e-12);
  }
}

TEST(GraspSet, GridIsDataSoFinerSetsCanBeMade) {
  GraspGrid fine;
  fine.arc_count = 13;
  fine.arc_step = 0.44025 / 2;
  fine.append_nominal = false;
  const GraspSet g(fine);
  EXPECT_EQ(g.size(), 3 * 7 * 13);
  EXPECT_EQ(GraspSet::sectorOf(0.5), 0);
  EXPECT_EQ(GraspSet::sectorOf(1.5), 1);
  EXPECT_EQ(GraspSet::sectorOf(2.5), 2);
}

TEST(HandoffRules, CountsFollowTableI) {
  const GraspSet& g = GraspSet::paper();
  // grasp 0: arc 0.0833 (sector 0); grasp 3: arc 1.4043 (sector 1); grasp 1: arc 0.52 (sector 0)
  ASSERT_EQ(g.sector(0), 0);
  ASSERT_EQ(g.sector(1), 0);
  ASSERT_EQ(g.sector(3), 1);
  EXPECT_EQ(handoffCount(g, {1, 0}, {1, 0}), 0);
  EXPECT_EQ(handoffCount(g, {1, 0}, {2, 3}), 1);  // other arm, other sector
  EXPECT_EQ(handoffCount(g, {1, 0}, {1, 3}), 2);  // same arm, other grasp, other sector
  EXPECT_EQ(handoffCount(g, {1, 0}, {1, 1}), 2);  // same arm, other grasp, same sector
  EXPECT_EQ(handoffCount(g, {1, 0}, {2, 1}), 3);  // other arm, same sector
  EXPECT_EQ(handoffCount(g, {1, 0}, {2, 0}), 3);  // other arm, same grasp
}

TEST(HandoffRules, IntermediatesObeyTheSectorRuleAndShortenTheWay) {
  const GraspSet& g = GraspSet::paper();
  for (int a = 0; a < g.size(); a += 7) {
    for (int b = 0; b < g.size(); b += 5) {
      for (int arm_b = 1; arm_b <= 2; ++arm_b) {
        const HeldBy from{1, a}, to{arm_b, b};
        const int n = handoffCount(g, from, to);
        const auto next = nextHandoffCandidates(g, from, to);
        if (n == 0) {
          EXPECT_TRUE(next.empty());
          continue;
        }
        ASSERT_FALSE(next.empty()) << a << " " << b;
        for (const HeldBy& c : next) {
          EXPECT_TRUE(isLegalHandoff(g, from, c)) << "never both grippers in one sector";
          EXPECT_EQ(handoffCount(g, c, to), n - 1) << "one handoff closer";
        }
      }
    }
  }
}

}  // namespace
}  // namespace nr
