// The suture thread: on its own (src/thread/suture_thread.h), a needle of the real radius
// turned through a pad along its circle as a drive and a pull do, the thread's knot on the pad;
// and in the running suture example executed with it, its checks measured and shown failing.
#include <gtest/gtest.h>

#include <cmath>

#include "grasps/grasp_set.h"
#include "io/paths.h"
#include "pipeline/pipeline.h"
#include "scene_fixture.h"
#include "tasks/goals.h"
#include "thread/suture_thread.h"

namespace nr {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kStep = 0.0005;  // s: the executor's

TissuePad flatPad() {
  TissuePad pad;
  pad.half_x = pad.half_y = 0.05;
  pad.half_z = 0.002;
  return pad;  // top at the origin, normal +z
}

// A needle of kNeedleRadius whose circle, in the plane of `along` and z, dips below the top: the
// point at turn `a` (its tip at a, its tail half a turn behind).
struct Circle {
  Eigen::Vector3d centre;
  Eigen::Vector3d along = Eigen::Vector3d::UnitX();
  Eigen::Vector3d at(double a) const {
    return centre + kNeedleRadius * (std::sin(a) * along - std::cos(a) * Eigen::Vector3d::UnitZ());
  }
};

// Turns the tip from `from` to `to` (rad), then lifts the needle `lift` m, `speed` m/s.
void turnAndLift(SutureThread& thread, const Circle& c, double from, double to, double lift,
                 double speed = 0.01) {
  const double da = speed * kStep / kNeedleRadius;
  for (double a = from; a < to; a += da) {
    thread.tipAt(c.at(a));
    thread.step(kStep, c.at(a - kPi));
  }
  for (double z = 0; z < lift; z += speed * kStep) {
    const Eigen::Vector3d up(0, 0, z);
    thread.tipAt(c.at(to) + up);
    thread.step(kStep, c.at(to - kPi) + up);
  }
  for (int i = 0; i < 200; ++i) thread.step(kStep, c.at(to - kPi) + Eigen::Vector3d(0, 0, lift));
}

// A bite of 10 mm: entry at x = -5 mm, exit at x = +5 mm.
Circle bite() {
  const double half = 0.005;
  return {Eigen::Vector3d(0, 0, std::sqrt(kNeedleRadius * kNeedleRadius - half * half))};
}

// Moves the needle's tip and tail in a straight line from where they are to `tip`, `tail`.
void carry(SutureThread& thread, Eigen::Vector3d& tip, Eigen::Vector3d& tail,
           const Eigen::Vector3d& to_tip, const Eigen::Vector3d& to_tail, double speed = 0.01) {
  const int n = std::max(1, int((to_tail - tail).norm() / (speed * kStep)));
  const Eigen::Vector3d tip0 = tip, tail0 = tail;
  for (int i = 1; i <= n; ++i) {
    tip = tip0 + (to_tip - tip0) * i / n;
    tail = tail0 + (to_tail - tail0) * i / n;
    thread.tipAt(tip);
    thread.step(kStep, tail);
  }
}

TEST(SutureThreadTest, PassesThroughTheHolesTheTipMadeAndNowhereElse) {
  const Circle c = bite();
  const double entry = -std::asin(0.005 / kNeedleRadius);
  ThreadSettings s;
  s.length_m = 0.05;
  // The knot 6 mm across from the exit, the needle's tail above the pad.
  SutureThread thread(s, flatPad(), c.at(entry - 0.3 - kPi), Eigen::Vector3d(0.005, -0.006, 0));
  turnAndLift(thread, c, entry - 0.3, kPi - entry + 0.15, 0.004);
  ASSERT_EQ(thread.channels().size(), 1u);
  EXPECT_TRUE(thread.channels()[0].complete);
  EXPECT_NEAR(thread.channels()[0].entry().x(), -0.005, 2e-5);
  EXPECT_NEAR(thread.channels()[0].exit().x(), 0.005, 2e-5);
  const std::vector<ThreadCrossing> x = thread.crossings();
  ASSERT_EQ(x.size(), 2u);
  EXPECT_TRUE(x[0].entry);
  EXPECT_FALSE(x[1].entry);
  // Within a tenth of the 1 mm a run is judged by: the ring holds the crossing to the hole.
  EXPECT_LT((x[0].point - Eigen::Vector3d(-0.005, 0, 0)).norm(), 1e-4);
  EXPECT_LT((x[1].point - Eigen::Vector3d(0.005, 0, 0)).norm(), 1e-4);
  EXPECT_LT(std::abs(thread.stretch()), 0.01);
  for (const Eigen::Vector3d& p : thread.points()) EXPECT_GT(p.z(), -0.002);
}

// A needle driven in and drawn back out the way it came leaves no passage: the thread does not
// go through a hole its needle never went through.
TEST(SutureThreadTest, ANeedleDrawnBackOutOfItsEntryLeavesNoPassage) {
  const Circle c = bite();
  const double entry = -std::asin(0.005 / kNeedleRadius);
  SutureThread thread(ThreadSettings{}, flatPad(), c.at(entry - 0.3 - kPi),
                      Eigen::Vector3d(0.005, -0.006, 0));
  const double da = 0.01 * kStep / kNeedleRadius;
  // In until the tail is 2 mm into the tissue, then back the way it came.
  const double deepest = kPi + entry + 0.002 / kNeedleRadius;
  for (double a = entry - 0.3; a < deepest; a += da) {
    thread.tipAt(c.at(a));
    thread.step(kStep, c.at(a - kPi));
  }
  for (double a = deepest; a > entry - 0.3; a -= da) {
    thread.tipAt(c.at(a));
    thread.step(kStep, c.at(a - kPi));
  }
  EXPECT_EQ(thread.passages(), 0u);
  EXPECT_TRUE(thread.crossings().empty());
  EXPECT_NEAR(thread.accounted(), ThreadSettings{}.length_m, 1e-9);
}

// A running suture's throws: bites of 10 mm across y, 5 mm apart in x, the knot one spacing
// before the first exit; between throws the needle is lifted and carried to the next.
TEST(SutureThreadTest, FollowsThrowAfterThrowThroughEveryHole) {
  const double half = 0.005, zc = std::sqrt(kNeedleRadius * kNeedleRadius - half * half);
  const double entry = -std::asin(half / kNeedleRadius), out = kPi - entry + 0.15;
  ThreadSettings s;
  SutureThread thread(s, flatPad(), Eigen::Vector3d(0.01, -0.01, 0.01),
                      Eigen::Vector3d(0.005, half, 0));
  Eigen::Vector3d tip(0.01, -0.02, 0.01), tail(0.01, -0.01, 0.01);
  for (int k = 0; k < 4; ++k) {
    const Circle c{Eigen::Vector3d(-0.005 * k, 0, zc), Eigen::Vector3d::UnitY()};
    carry(thread, tip, tail, c.at(entry - 0.3), c.at(entry - 0.3 - kPi));
    turnAndLift(thread, c, entry - 0.3, out, 0.004);
    tip = c.at(out) + Eigen::Vector3d(0, 0, 0.004);
    tail = c.at(out - kPi) + Eigen::Vector3d(0, 0, 0.004);
    carry(thread, tip, tail, tip + Eigen::Vector3d(0, 0, 0.01), tail + Eigen::Vector3d(0, 0, 0.01));
  }
  ASSERT_EQ(thread.channels().size(), 4u);
  const std::vector<ThreadCrossing> x = thread.crossings();
  ASSERT_EQ(x.size(), 8u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT((x[2 * k].point - Eigen::Vector3d(-0.005 * k, -half, 0)).norm(), 1e-4) << k;
    EXPECT_LT((x[2 * k + 1].point - Eigen::Vector3d(-0.005 * k, half, 0)).norm(), 1e-4) << k;
  }
  EXPECT_LT(thread.stretch(), 0.02);
  EXPECT_NEAR(thread.accounted(), s.length_m, 1e-9);
}

class ThreadRunTest : public SceneFixtureOf<sutureScenePath> {
 protected:
  // The running suture example planned, executed and verified with a thread of `length_m`.
  PipelineRun run(double length_m) {
    Pipeline pipeline(ctx(), PlannerConfig::defaults());
    ThreadSettings t;
    t.length_m = length_m;
    pipeline.setThread(t);
    return pipeline.run(readProblem(dataDir() + "/scenes/problems/running_suture_example.json"),
                        "scenes/suture_pad.xml");
  }
  static bool says(const Verdict& v, const std::string& what) {
    for (const std::string& f : v.failures)
      if (f.find(what) != std::string::npos) return true;
    return false;
  }
};

TEST_F(ThreadRunTest, TheExampleThreadsEveryHoleInOrderWithinItsLength) {
  const PipelineRun r = run(0.10);
  ASSERT_TRUE(r.thread && r.verdict);
  ASSERT_EQ(r.thread->throws.size(), 4u);
  for (const ThreadThrow& t : r.thread->throws) {
    SCOPED_TRACE("throw " + std::to_string(t.number));
    // Measured where the executed tip made the holes: never exactly on the planned points.
    EXPECT_GT(t.entry_crossing_mm, 0);
    EXPECT_LE(t.entry_crossing_mm, 1.0);
    EXPECT_GT(t.exit_crossing_mm, 0);
    EXPECT_LE(t.exit_crossing_mm, 1.0);
  }
  // The needle's moves after each pull draw the loops between throws snug.
  for (size_t i = 1; i < 4; ++i) EXPECT_LE(r.thread->throws[i].snug_ratio, 1.2) << i;
  EXPECT_LE(r.thread->max_stretch, 0.02);
  EXPECT_LE(r.thread->peak_tension_n, 2.0);
  EXPECT_FALSE(says(*r.verdict, "stretches"));
  EXPECT_FALSE(says(*r.verdict, "crosses the pad's top"));
}

// The loop from the knot to the first entry is left as long as the needle's moves leave it:
// loose, and the check says so.
TEST_F(ThreadRunTest, ALoopLeftLooseFailsItsThrow) {
  const PipelineRun r = run(0.10);
  ASSERT_TRUE(r.thread && r.verdict);
  EXPECT_GT(r.thread->throws[0].snug_ratio, 1.2);
  EXPECT_FALSE(r.verdict->verified);
  EXPECT_TRUE(says(*r.verdict, "throw 1: the thread loop into the entry is loose"));
}

// A thread too short for the suture is stretched by the pulls past its limit and its tear
// tension: both checks fail.
TEST_F(ThreadRunTest, AThreadStretchedByThePullsFails) {
  const PipelineRun r = run(0.07);
  ASSERT_TRUE(r.thread && r.verdict);
  EXPECT_GT(r.thread->max_stretch, 0.05);
  EXPECT_FALSE(r.verdict->verified);
  EXPECT_TRUE(says(*r.verdict, "the thread stretches"));
  EXPECT_TRUE(says(*r.verdict, "the thread pulls"));
}

// Regrasp problems have no pad: no thread, whatever the setting.
TEST_F(ThreadRunTest, ASceneWithoutAPadHasNoThread) {
  const std::shared_ptr<const SceneModel> scene = SceneModel::load(defaultScenePath());
  const World world(scene, GraspSet::paper());
  Pipeline pipeline(world, PlannerConfig::defaults());
  pipeline.setThread(ThreadSettings{});
  const PipelineRun r = pipeline.run(readProblem(dataDir() + "/scenes/problems/paper_example.json"),
                                     "scenes/dual_psm_needle.xml");
  EXPECT_FALSE(r.thread);
  ASSERT_TRUE(r.verdict);
  EXPECT_TRUE(r.verdict->verified) << r.firstFailure();
}

}  // namespace
}  // namespace nr
