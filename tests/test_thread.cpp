// The suture thread: on its own (src/thread/suture_thread.h), a needle of the real radius
// turned through a pad along its circle as a drive and a pull do, the thread's knot on the pad;
// and in the running suture example executed with it, its checks measured and shown failing.
#include <gtest/gtest.h>

#include <cmath>

#include "grasps/grasp_set.h"
#include "io/paths.h"
#include "io/plan_file.h"
#include "kinematics/psm_kinematics.h"
#include "pipeline/pipeline.h"
#include "scene_fixture.h"
#include "tasks/goals.h"
#include "tasks/suture/suture_task.h"
#include "tasks/suture/thread_draw.h"
#include "tasks/task_bench.h"
#include "thread/instrument_touch.h"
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
  SutureThread thread(s, flatPad(), c.at(entry - 0.3 - kPi));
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
  EXPECT_EQ(thread.stretch(), 0);  // 50 mm of thread is slack for one throw
  for (const Eigen::Vector3d& p : thread.points()) EXPECT_GT(p.z(), -0.002);
}

// A needle driven in and drawn back out the way it came leaves no passage: the thread does not
// go through a hole its needle never went through.
TEST(SutureThreadTest, ANeedleDrawnBackOutOfItsEntryLeavesNoPassage) {
  const Circle c = bite();
  const double entry = -std::asin(0.005 / kNeedleRadius);
  SutureThread thread(ThreadSettings{}, flatPad(), c.at(entry - 0.3 - kPi));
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

// A thread longer than the pad is wide hangs over its edge below the top's plane: that is no
// crossing of the pad, and a needle that never went in has none.
TEST(SutureThreadTest, AThreadHangingOverThePadsEdgeCrossesNothing) {
  ThreadSettings s;
  s.length_m = 0.3;
  SutureThread thread(s, flatPad(), Eigen::Vector3d(0.02, 0, 0.05));
  for (int i = 0; i < 4000; ++i) thread.step(kStep, Eigen::Vector3d(0.02, 0, 0.05));
  double lowest = 0;
  for (const Eigen::Vector3d& p : thread.points()) lowest = std::min(lowest, p.z());
  EXPECT_LT(lowest, -0.01);  // the premise: it does hang below the plane, off the pad
  EXPECT_TRUE(thread.crossings().empty());
}

// A running suture's throws: bites of 10 mm across y, 5 mm apart in x; between throws the needle
// is lifted and carried to the next.
TEST(SutureThreadTest, FollowsThrowAfterThrowThroughEveryHole) {
  const double half = 0.005, zc = std::sqrt(kNeedleRadius * kNeedleRadius - half * half);
  const double entry = -std::asin(half / kNeedleRadius), out = kPi - entry + 0.15;
  ThreadSettings s;
  SutureThread thread(s, flatPad(), Eigen::Vector3d(0.01, -0.01, 0.01));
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

// A needle carried far from the pad between two throws comes back with slack that the second
// throw's pull leaves in its loop; drawing the needle away after the pull takes it up.
TEST(SutureThreadTest, ALoopLeftLooseIsTakenUpByADrawAfterThePull) {
  const double half = 0.005, zc = std::sqrt(kNeedleRadius * kNeedleRadius - half * half);
  const double entry = -std::asin(half / kNeedleRadius), out = kPi - entry + 0.15;
  SutureThread thread(ThreadSettings{}, flatPad(), Eigen::Vector3d(0.01, -0.01, 0.01));
  Eigen::Vector3d tip(0.01, -0.02, 0.01), tail(0.01, -0.01, 0.01);
  for (int k = 0; k < 2; ++k) {
    const Circle c{Eigen::Vector3d(-0.005 * k, 0, zc), Eigen::Vector3d::UnitY()};
    carry(thread, tip, tail, c.at(entry - 0.3), c.at(entry - 0.3 - kPi));
    turnAndLift(thread, c, entry - 0.3, out, 0.003);
    tip = c.at(out) + Eigen::Vector3d(0, 0, 0.003);
    tail = c.at(out - kPi) + Eigen::Vector3d(0, 0, 0.003);
    if (k == 0) {  // far up and back
      const Eigen::Vector3d up(0, 0, 0.035);
      carry(thread, tip, tail, tip + up, tail + up);
      carry(thread, tip, tail, tip - up, tail - up);
    }
  }
  ASSERT_EQ(thread.passages(), 2u);
  EXPECT_GT(thread.loopRatio(), 1.2);
  carry(thread, tip, tail, tip + Eigen::Vector3d(0, 0, 0.04), tail + Eigen::Vector3d(0, 0, 0.04));
  EXPECT_LE(thread.loopRatio(), 1.2);
  EXPECT_NEAR(thread.accounted(), ThreadSettings{}.length_m, 1e-9);
}

// After a throw, the tail goes as far from the exit as the thread's reach before the thread
// stretches (the free end drawn through to its knot), and no further.
TEST(SutureThreadTest, TheTailGoesAsFarAsItsReachBeforeTheThreadStretches) {
  const Circle c = bite();
  const double entry = -std::asin(0.005 / kNeedleRadius);
  SutureThread thread(ThreadSettings{}, flatPad(), c.at(entry - 0.3 - kPi));
  EXPECT_FALSE(thread.reach()) << "no hole passed yet";
  turnAndLift(thread, c, entry - 0.3, kPi - entry + 0.15, 0.003);
  ASSERT_EQ(thread.passages(), 1u);
  const std::optional<ThreadReach> r = thread.reach();
  ASSERT_TRUE(r);
  EXPECT_LT((r->from - thread.channels()[0].exit()).norm(), 1e-12);
  // All but the channel and the knot's tail, to within the thread's radius it lies above the pad.
  EXPECT_NEAR(r->length_m,
              ThreadSettings{}.length_m - thread.channels()[0].length() - SutureThread::kKnotTailM,
              1e-3);
  Eigen::Vector3d tip = c.at(kPi - entry + 0.15) + Eigen::Vector3d(0, 0, 0.003);
  Eigen::Vector3d tail = c.at(-entry + 0.15) + Eigen::Vector3d(0, 0, 0.003);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  carry(thread, tip, tail, tip + (r->length_m - 0.001) * up, r->from + (r->length_m - 0.001) * up);
  EXPECT_EQ(thread.stretch(), 0.0);
  carry(thread, tip, tail, tip + 0.004 * up, tail + 0.004 * up);
  EXPECT_GT(thread.stretch(), 0.02);
  EXPECT_NEAR(thread.accounted(), ThreadSettings{}.length_m, 1e-9);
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
  // The pulls draw the loops between throws snug: the example needs no tighten.
  for (size_t i = 1; i < 4; ++i) EXPECT_LE(r.thread->throws[i].snug_ratio, 1.2) << i;
  EXPECT_LE(r.thread->max_stretch, 0.02);
  EXPECT_LE(r.thread->peak_tension_n, 2.0);
  EXPECT_TRUE(std::isnan(r.thread->throws[0].snug_ratio));  // no loop before the first throw
  EXPECT_TRUE(std::isnan(r.thread->instrument_touch_t)) << r.thread->instrument_touched;
  EXPECT_TRUE(r.verdict->verified) << r.firstFailure();
}

// During [from, to], the holder's tool tip is moved `offset` (world, m) off its commanded place:
// the needle goes into the tissue elsewhere than the plan's hole.
class ShiftTheHolder : public FaultHook {
 public:
  ShiftTheHolder(const Eigen::Vector3d& offset, double from, double to)
      : offset_(offset), from_(from), to_(to) {}
  void command(const mjData* d, const SceneModel& scene, const TrajectorySample& planned,
               ArmCommand* cmd) override {
    const int h = planned.holder();
    if (d->time < from_ || d->time > to_ || h == 0) return;
    Eigen::Matrix<double, 6, 1> twist = Eigen::Matrix<double, 6, 1>::Zero();
    twist.head<3>() = scene.arm(h).base.linear().transpose() * offset_;
    const Jacobian j = PsmKinematics::jacobian(cmd[h - 1].q);
    cmd[h - 1].q += j.colPivHouseholderQr().solve(twist);
  }

 private:
  Eigen::Vector3d offset_;
  double from_, to_;
};

// The distance to an instrument's capsule and box is to their surfaces, and a thread through a
// jaw touches it unless that jaw's arm holds the needle or the jaw is on the needle's wire (it
// is closing on it); one 5 mm clear touches nothing; one whose points straddle the jaw touches
// it between them.
TEST_F(ThreadRunTest, AThreadThroughAJawTouchesItUnlessItsArmHolds) {
  const mjModel* m = ctx().scene->model();
  OwnedData data = makeData(m);
  mj_forward(m, data.get());
  const mjData* d = data.get();
  const int shaft = mj_name2id(m, mjOBJ_GEOM, "psm1_shaft");
  const int jaw = mj_name2id(m, mjOBJ_GEOM, "psm1_jaw1");
  ASSERT_GE(shaft, 0);
  ASSERT_GE(jaw, 0);
  const auto centre = [d](int g) {
    return Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g));
  };
  const auto axis = [d](int g, int k) {
    return Eigen::Vector3d(d->geom_xmat[9 * g + k], d->geom_xmat[9 * g + 3 + k],
                           d->geom_xmat[9 * g + 6 + k]);
  };
  // 3 mm off the shaft's axis, sideways: 3 mm less its radius.
  EXPECT_NEAR(distanceToGeom(m, d, shaft, centre(shaft) + 0.003 * axis(shaft, 0)),
              0.003 - m->geom_size[3 * shaft], 1e-9);
  // Inside the jaw's box by its smallest half-size, and 1 mm past its face along its x.
  EXPECT_NEAR(distanceToGeom(m, d, jaw, centre(jaw)), -m->geom_size[3 * jaw], 1e-9);
  EXPECT_NEAR(
      distanceToGeom(m, d, jaw, centre(jaw) + (m->geom_size[3 * jaw] + 0.001) * axis(jaw, 0)),
      0.001, 1e-9);
  const InstrumentGeoms instruments(*ctx().scene);
  const Eigen::Vector3d tail = centre(jaw) + 0.02 * axis(jaw, 2);
  std::vector<Eigen::Vector3d> through, clear;
  for (int k = 0; k <= 40; ++k) {
    through.push_back(tail + (centre(jaw) - tail) * k / 20.0);
    clear.push_back(through.back() + 0.005 * axis(jaw, 0));
  }
  const Eigen::Isometry3d away(Eigen::Translation3d(1, 1, 1));  // a needle far from every jaw
  const std::optional<InstrumentTouch> touch =
      instruments.touch(m, d, through, 0.00035, {false, false}, away);
  ASSERT_TRUE(touch);
  EXPECT_EQ(ctx().scene->jawArmOfGeom(touch->geom), 1);
  const auto jawFree = [&](const std::optional<InstrumentTouch>& t) {
    return !t || ctx().scene->jawArmOfGeom(t->geom) == 0;
  };
  EXPECT_TRUE(jawFree(instruments.touch(m, d, through, 0.00035, {true, false}, away)));
  // The needle's middle (arc pi/2, at (0, R, 0) in its frame) at the jaw's centre: on the wire.
  const Eigen::Isometry3d on_jaw(
      Eigen::Translation3d(centre(jaw) - Eigen::Vector3d(0, kNeedleRadius, 0)));
  EXPECT_TRUE(jawFree(instruments.touch(m, d, through, 0.00035, {false, false}, on_jaw)));
  EXPECT_FALSE(instruments.touch(m, d, clear, 0.00035, {false, false}, away));
  // Two points 3 mm apart either side of the jaw, 1 mm thick across its x: each 1 mm clear of
  // it, the thread between them through it.
  const double half = m->geom_size[3 * jaw];
  ASSERT_LT(half, 0.0009);
  const std::vector<Eigen::Vector3d> across{centre(jaw) - 0.02 * axis(jaw, 0),
                                            centre(jaw) - 0.0015 * axis(jaw, 0),
                                            centre(jaw) + 0.0015 * axis(jaw, 0)};
  const std::optional<InstrumentTouch> between =
      instruments.touch(m, d, across, 0.00035, {false, false}, away);
  ASSERT_TRUE(between);
  EXPECT_EQ(ctx().scene->jawArmOfGeom(between->geom), 1);
}

// Throw 2's drive pushed 1.5 mm along the wound: its holes are not the plan's, and the thread's
// crossings there say so.
TEST_F(ThreadRunTest, AThrowWhoseThreadMissesItsHoleFails) {
  const Problem p = readProblem(dataDir() + "/scenes/problems/running_suture_example.json");
  Pipeline pipeline(ctx(), PlannerConfig::defaults());
  pipeline.setThread(ThreadSettings{});
  const PipelineRun clean = pipeline.run(p, "scenes/suture_pad.xml");
  ASSERT_TRUE(clean.plan && clean.verdict);
  ASSERT_TRUE(clean.verdict->verified) << clean.firstFailure();
  double from = -1, to = -1;
  for (const Motion& m : clean.plan->motions)
    if (m.throw_number == 2 && m.type == Motion::Type::kDrive)
      from = m.trajectory.front().t, to = m.trajectory.back().t;
  ASSERT_GT(to, from);
  ShiftTheHolder shift(Eigen::Vector3d(0.0015, 0, 0), from, to);
  PipelineHooks hooks;
  hooks.faults = &shift;
  const PipelineRun r = pipeline.replay(*clean.plan, &p, hooks);
  ASSERT_TRUE(r.thread && r.verdict);
  EXPECT_FALSE(r.verdict->verified);
  EXPECT_GT(r.thread->throws[1].entry_crossing_mm, 1.0);
  EXPECT_TRUE(says(*r.verdict, "throw 2: the thread does not go in at the entry hole"));
  EXPECT_LE(r.thread->throws[0].entry_crossing_mm, 1.0);
}

// A thread too short for the suture is refused while planning, at the throw it cannot reach,
// before anything is executed.
TEST_F(ThreadRunTest, AThreadTooShortForTheSutureIsRefusedAtTheThrowItCannotReach) {
  try {
    run(0.07);
    FAIL() << "a 70 mm thread was not refused";
  } catch (const InfeasibleThrow& e) {
    EXPECT_EQ(e.number(), 4);
    EXPECT_NE(e.reason().find("a longer thread would reach"), std::string::npos) << e.reason();
  }
}

// The example's plan, made for a 100 mm thread, executed with 70 mm: the pulls stretch it past
// its limit and its tear tension, and both checks fail.
TEST_F(ThreadRunTest, AThreadStretchedByThePullsFails) {
  const Problem p = readProblem(dataDir() + "/scenes/problems/running_suture_example.json");
  Pipeline pipeline(ctx(), PlannerConfig::defaults());
  pipeline.setThread(ThreadSettings{});
  const PipelineRun clean = pipeline.run(p, "scenes/suture_pad.xml");
  ASSERT_TRUE(clean.plan);
  ThreadSettings shorter;
  shorter.length_m = 0.07;
  pipeline.setThread(shorter);
  const PipelineRun r = pipeline.replay(*clean.plan, &p);
  ASSERT_TRUE(r.thread && r.verdict);
  EXPECT_GT(r.thread->max_stretch, 0.05);
  EXPECT_FALSE(r.verdict->verified);
  EXPECT_TRUE(says(*r.verdict, "the thread stretches"));
  EXPECT_TRUE(says(*r.verdict, "the thread pulls"));
}

// Seed 1's wound 18 (regrasp-bench --suture --throws 4 --seed 1): untethered, its regrasps after
// throw 1 carried the needle 90 mm from the pad, and came back with more slack than any tighten
// takes up. Tethered to the thread's reach, its pulls leave loops that the plan tightens snug.
class TightenTest : public ThreadRunTest {
 protected:
  static Problem wound18(const World& world) {
    BenchSettings s;
    s.trials = 50;
    s.seed = 1;
    return sutureTask().trials(world, s)->trial(18).problem;
  }
};

TEST_F(TightenTest, AThrowWhoseLoopThePullLeavesLooseIsTightenedInThePlan) {
  Pipeline pipeline(ctx(), PlannerConfig::defaults());
  pipeline.setThread(ThreadSettings{});
  const PipelineRun r = pipeline.run(wound18(ctx()), "scenes/suture_pad.xml");
  ASSERT_TRUE(r.plan && r.check && r.thread);
  EXPECT_TRUE(r.check->ok) << (r.check->failures.empty() ? "" : r.check->failures[0]);
  std::vector<int> tightened;
  for (size_t i = 0; i < r.plan->motions.size(); ++i) {
    const Motion& m = r.plan->motions[i];
    if (m.type != Motion::Type::kTighten) continue;
    tightened.push_back(m.throw_number);
    // After its throw's pull, by the puller, back where the pull left the needle.
    ASSERT_GT(i, 0u);
    EXPECT_EQ(r.plan->motions[i - 1].type, Motion::Type::kPull);
    EXPECT_EQ(m.held, r.plan->motions[i - 1].held);
    EXPECT_LT(translationDistance(r.plan->waypoints[size_t(m.to)].needle,
                                  r.plan->waypoints[size_t(m.from)].needle),
              1e-9);
    // It draws the needle away: its key frame is at the furthest sample.
    ASSERT_EQ(m.events.size(), 1u);
    EXPECT_EQ(m.events[0].second, "throw" + std::to_string(m.throw_number) + "_tightened");
    const Pose start =
        ctx().needleFromJoints(m.held.arm, m.trajectory.front().joints(m.held.arm), m.held.grasp);
    double furthest = 0;
    for (const TrajectorySample& x : m.trajectory)
      furthest = std::max(
          furthest,
          translationDistance(
              ctx().needleFromJoints(m.held.arm, x.joints(m.held.arm), m.held.grasp), start));
    EXPECT_GE(furthest, TightenPlanner::kDrawStepM - 1e-9);
  }
  EXPECT_FALSE(tightened.empty());
  ASSERT_TRUE(r.verdict);
  EXPECT_TRUE(r.verdict->verified) << r.firstFailure();
  for (size_t i = 1; i < r.thread->throws.size(); ++i)
    EXPECT_LE(r.thread->throws[i].snug_ratio, 1.2) << "throw " << i + 1;
  // The tighten reads back from the plan file as it was written.
  savePlan("tightened.json", *r.plan);
  const Plan back = loadPlan("tightened.json", ctx().grasps.size());
  ASSERT_EQ(back.motions.size(), r.plan->motions.size());
  for (size_t i = 0; i < back.motions.size(); ++i)
    EXPECT_EQ(back.motions[i].type, r.plan->motions[i].type) << i;
}

// The same wound's plan made without the thread (untethered, no tightens) executed with it: the
// needle carried far from the pad before throw 2 brings back slack that its pull leaves in the
// loop, and the check says so.
TEST_F(TightenTest, APlanMadeWithoutTheThreadLeavesALoopLoose) {
  const Problem p = wound18(ctx());
  Pipeline planner(ctx(), PlannerConfig::defaults(), false);
  const PipelineRun planned = planner.run(p, "scenes/suture_pad.xml");
  ASSERT_TRUE(planned.plan);
  Pipeline pipeline(ctx(), PlannerConfig::defaults());
  pipeline.setThread(ThreadSettings{});
  const PipelineRun r = pipeline.replay(*planned.plan, &p);
  ASSERT_TRUE(r.thread && r.verdict);
  for (const std::string& f : r.verdict->failures) std::printf("[ note ] %s\n", f.c_str());
  EXPECT_FALSE(r.verdict->verified);
  EXPECT_GT(r.thread->throws[1].snug_ratio, 1.2);
  EXPECT_TRUE(says(*r.verdict, "throw 2: the thread loop into the entry is loose"));
  // The loose loop is throw 2's own failure: the throw does not count as verified.
  const std::vector<ThrowReport> throws = dynamic_cast<const SutureRun&>(*r.task).throwReports(r);
  ASSERT_GE(throws.size(), 2u);
  EXPECT_EQ(throws[1].number, 2);
  EXPECT_FALSE(throws[1].verified);
}

// Without the thread, the same wound's plan has no tighten: plans are as they were.
TEST_F(TightenTest, WithoutTheThreadNoTightenIsPlanned) {
  Pipeline pipeline(ctx(), PlannerConfig::defaults(), false);
  const PipelineRun r = pipeline.run(wound18(ctx()), "scenes/suture_pad.xml");
  ASSERT_TRUE(r.plan);
  for (const Motion& m : r.plan->motions) EXPECT_NE(m.type, Motion::Type::kTighten);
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
