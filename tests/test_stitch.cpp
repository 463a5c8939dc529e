// Stitches: the drive's geometry, the choice of holder, the checks that refuse a needle in the
// tissue where it may not be, and the shipped example planned, executed and verified.
#include <gtest/gtest.h>

#include <random>

#include "core/input_error.h"
#include "execution_options.h"
#include "io/paths.h"
#include "motion/drive_check.h"
#include "motion/motion_check.h"
#include "pipeline/pipeline.h"
#include "plan_check/plan_checker.h"
#include "planning/plan_builder.h"
#include "scene_fixture.h"
#include "simulation/verifier.h"
#include "tasks/goals.h"
#include "tasks/stitch/stitch_task.h"
#include "world/problem_states.h"

namespace nr {
namespace {

constexpr double kPi = NeedleDrive::kPi;

// A stitch on the pad (top z = -0.03) through `centre` in the pad's plane, along angle `dir`.
StitchSpec stitchAt(double x, double y, double dir, double bite) {
  StitchSpec s;
  const Eigen::Vector3d c(x, y, -0.03), u(std::cos(dir), std::sin(dir), 0);
  s.entry = c - 0.5 * bite * u;
  s.exit = c + 0.5 * bite * u;
  return s;
}

class StitchTest : public SceneFixtureOf<sutureScenePath> {
 protected:
  const World& world() const { return ctx(); }
};

TEST(NeedleDrive, EveryDriveSampleKeepsTheNeedleOnTheCircleThroughEntryAndExit) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> dir(0, 2 * kPi), bite(0.006, 0.020), tilt(-0.3, 0.3);
  for (int trial = 0; trial < 50; ++trial) {
    StitchSpec s = stitchAt(0, 0.01, dir(rng), bite(rng));
    // A tilted surface too: the geometry does not assume +z.
    if (trial % 2) {
      s.normal = Eigen::Vector3d(tilt(rng), tilt(rng), 1).normalized();
      const Eigen::Vector3d u = (s.exit - s.entry).normalized();
      const Eigen::Vector3d v = (u - u.dot(s.normal) * s.normal).normalized();
      const double w = (s.exit - s.entry).norm();
      s.exit = s.entry + w * v;
    }
    const NeedleDrive d(s, kNeedleRadius);
    // 1e-12 m: the geometry is exact up to rounding of a few operations on centimetres.
    EXPECT_LT((d.tipAt(0) - s.entry).norm(), 1e-12);
    EXPECT_LT((d.tipAt(d.beta()) - s.exit).norm(), 1e-12) << "psi at the exit equals beta";
    EXPECT_DOUBLE_EQ(d.psiEnd(), d.beta() + 0.5);
    const std::vector<double> psis = d.samplePsis();
    EXPECT_DOUBLE_EQ(psis.front(), d.psiStart());
    EXPECT_DOUBLE_EQ(psis.back(), d.psiEnd());
    for (size_t i = 0; i < psis.size(); ++i) {
      if (i > 0) {
        EXPECT_LE(psis[i] - psis[i - 1], NeedleDrive::kMaxStep + 1e-12);
      }
      const Pose n = d.needleAt(psis[i]);
      EXPECT_TRUE(d.onCircle(n));
      EXPECT_LT(d.offCircle(d.tipAt(psis[i])), 1e-12);
      // Every point of the needle, not only the tip, is on the circle.
      for (double t : {0.0, 0.7, 1.9, kPi})
        EXPECT_LT(d.offCircle(n * Eigen::Vector3d(kNeedleRadius * std::cos(t),
                                                  kNeedleRadius * std::sin(t), 0)),
                  1e-12);
    }
    // The pre-drive pose: the smallest back-rotation with every point 2 mm above the surface.
    EXPECT_NEAR(d.lowestHeight(d.needleAt(d.psiStart())), NeedleDrive::kPreDriveLift, 1e-9);
    EXPECT_LT(d.lowestHeight(d.needleAt(d.psiStart() + 0.01)), NeedleDrive::kPreDriveLift);
    EXPECT_LT(d.psiStart(), 0);
  }
}

TEST(NeedleDrive, LowestPointOfTheArcMatchesDenseSampling) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 200; ++trial) {
    Pose p = Pose::Identity();
    p.linear() = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()) *
                  Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
    p.translation() = Eigen::Vector3d(0, 0, 0.01);
    double dense = 1e9;
    for (int i = 0; i <= 20000; ++i) {
      const double t = kPi * i / 20000;
      dense = std::min(
          dense,
          (p * Eigen::Vector3d(kNeedleRadius * std::cos(t), kNeedleRadius * std::sin(t), 0)).z());
    }
    // 1e-9 m: the dense sampling's own spacing (2e-6 m of arc) leaves about this much.
    EXPECT_NEAR(
        arcLowestHeight(p, kNeedleRadius, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()), dense,
        1e-9);
  }
}

TEST_F(StitchTest, AGraspPastTheUsableRuleIsRefused) {
  const NeedleDrive d(stitchAt(0, 0.01, 0, 0.012), kNeedleRadius);
  const DriveChecker checker(world());
  int refused = 0, allowed = 0;
  for (int g = 0; g < world().grasps.size(); ++g) {
    const double arc = world().grasps[g].params.arc;
    const DriveCandidate c = checker.check(d, HeldBy{2, g});
    if (arc + d.psiEnd() >= kPi - NeedleDrive::kJawKeepOut) {
      ++refused;
      EXPECT_FALSE(c.feasible) << g;
      EXPECT_NE(c.failure.find("jaws would reach the tissue"), std::string::npos) << c.failure;
    } else {
      ++allowed;
      EXPECT_EQ(c.failure.find("jaws would reach the tissue"), std::string::npos) << c.failure;
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_GT(allowed, 0);
}

TEST_F(StitchTest, TheArmThatCanDriveIsChosenAndForcingTheOtherIsRefusedWithTheReason) {
  // Driven towards -x only PSM1 can do it (measured: 12 feasible holders, none of PSM2's), and
  // towards +x only PSM2: the direction of the drive, more than where on the pad it lies,
  // decides which wrist can turn the needle through it.
  for (const auto& [dir, able] : {std::make_pair(kPi, 1), std::make_pair(0.0, 2)}) {
    Problem p;
    p.file = "stitch.json";
    p.scene = scene_->path();
    p.start.arm = 2;
    p.start.grasp = 0;
    PoseData start;
    start.position << 0, 0, 0.02;
    start.orientation_wxyz << 0.724548, -0.545479, 0.406826, -0.109434;
    p.start.needle = start;
    const auto goal = std::make_shared<StitchGoal>(stitchAt(0, 0.01, dir, 0.012));
    p.goal = goal;
    const TaskContext c{world(), query(), MotionResolution{}};
    const std::unique_ptr<TaskRun> run = stitchTask().prepare(c, p);
    const std::optional<StitchChoice>& choice = dynamic_cast<const StitchRun&>(*run).choice();
    ASSERT_TRUE(choice);
    const HybridState& g = run->goal();
    EXPECT_EQ(g.held.arm, able);
    EXPECT_EQ(choice->chosen().held, g.held);
    for (const DriveCandidate& c : choice->ranking)
      if (c.held.arm != able) {
        EXPECT_FALSE(c.feasible) << "the premise: the other arm cannot";
      }
    // Best first: margins never increase down the feasible ones.
    for (size_t i = 1; i < choice->ranking.size() && choice->ranking[i].feasible; ++i)
      EXPECT_GE(choice->ranking[i - 1].margin, choice->ranking[i].margin);
    goal->arm = 3 - able;
    try {
      stitchTask().prepare(c, p);
      FAIL() << "forcing PSM" << 3 - able << " was accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("stitch.json"), std::string::npos) << m;
      EXPECT_NE(m.find("goal.arm"), std::string::npos) << m;
      EXPECT_NE(m.find("no arm and grasp can drive this stitch"), std::string::npos) << m;
      EXPECT_NE(m.find("PSM" + std::to_string(3 - able)), std::string::npos) << m;
    }
  }
}

TEST_F(StitchTest, StitchGoalsOffThePadOrOfTheWrongBiteAreRefused) {
  const struct {
    StitchSpec spec;
    const char* field;
    const char* says;
  } cases[] = {
      {stitchAt(0, 0.01, 0, 0.004), "goal.stitch.exit", "[6, 20] mm"},
      {stitchAt(0, 0.01, 0, 0.024), "goal.stitch.exit", "[6, 20] mm"},
      {stitchAt(0, 0.01, 0, 0.0), "goal.stitch.exit", "same point as the entry"},
      {stitchAt(0.045, 0.01, 0, 0.012), "goal.stitch.exit", "outside the tissue pad"},
  };
  for (const auto& c : cases) {
    try {
      stitchDrive(world(), StitchGoal{c.spec}, "p.json");
      FAIL() << c.says;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
  StitchSpec above = stitchAt(0, 0.01, 0, 0.012);
  above.entry.z() += 0.001;
  EXPECT_THROW(stitchDrive(world(), StitchGoal{above}, "p.json"), InputError);
  StitchSpec flat = stitchAt(0, 0.01, 0, 0.012);
  flat.normal.setZero();
  EXPECT_THROW(stitchDrive(world(), StitchGoal{flat}, "p.json"), InputError);
  // The default scene has no pad.
  World plain(SceneModel::load(defaultScenePath()), GraspSet::paper());
  EXPECT_THROW(stitchDrive(plain, StitchGoal{stitchAt(0, 0.01, 0, 0.012)}, "p.json"), InputError);
}

// During the drive, the holder's commanded joints moved so that its tool tip sits `offset_m`
// along the drive's axis: the needle pushed off its circle's plane.
class PushOffTheCircle : public FaultHook {
 public:
  PushOffTheCircle(const NeedleDrive& d, double offset_m) : axis_(d.axis()), offset_(offset_m) {}
  void command(const mjData*, const SceneModel& scene, const TrajectorySample& planned,
               ArmCommand* cmd) override {
    if (!planned.needle_in_tissue) return;
    const int h = planned.holder();
    Eigen::Matrix<double, 6, 1> twist = Eigen::Matrix<double, 6, 1>::Zero();
    twist.head<3>() = scene.arm(h).base.linear().transpose() * axis_ * offset_;
    const Jacobian j = PsmKinematics::jacobian(cmd[h - 1].q);
    cmd[h - 1].q += j.colPivHouseholderQr().solve(twist);
  }

 private:
  Eigen::Vector3d axis_;
  double offset_;
};

TEST_F(StitchTest, TheExampleStitchPlansExecutesAndVerifiesWithMeasuredErrors) {
  const Problem p = readProblem(sourceDir() + "/scenes/problems/stitch_example.json");
  ASSERT_EQ(std::string(p.goal->task()), "stitch");
  Pipeline pipeline(world(), PlannerConfig::defaults());
  const PipelineRun run = pipeline.run(p, "scenes/suture_pad.xml");
  const StitchRun& stitch = dynamic_cast<const StitchRun&>(*run.task);
  ASSERT_TRUE(run.plan);
  EXPECT_TRUE(run.check->ok) << (run.check->failures.empty() ? "" : run.check->failures[0]);
  ASSERT_TRUE(run.verdict);
  EXPECT_TRUE(run.verdict->verified) << run.firstFailure();
  // Measured in the executed run: never exactly zero, within the limits.
  ASSERT_EQ(stitch.measured().size(), 1u);
  const DriveMeasure m = stitch.measured().front();
  EXPECT_GT(m.entry_error_mm, 0);
  EXPECT_GT(m.exit_error_mm, 0);
  EXPECT_GT(m.max_off_circle_mm, 0);
  EXPECT_LE(m.entry_error_mm, 0.5);
  EXPECT_LE(m.exit_error_mm, 0.5);
  EXPECT_LE(m.max_off_circle_mm, 0.5);
  const Motion& drive = run.plan->motions.back();
  ASSERT_EQ(drive.type, Motion::Type::kDrive);
  EXPECT_EQ(drive.held, stitch.choice()->chosen().held);
  bool in = false;
  for (const TrajectorySample& s : drive.trajectory) in |= s.needle_in_tissue;
  EXPECT_TRUE(in);
  const Report report = run.report();
  const Record* section = report.section("stitch");
  ASSERT_TRUE(section);
  EXPECT_GE(fieldOf(*section, "candidates_feasible").whole(), 1);
  EXPECT_LE(fieldOf(*section, "ranking").list().size(), 5u);
  EXPECT_DOUBLE_EQ(fieldOf(*section, "entry_error_mm").number(), m.entry_error_mm);

  // The same plan, its needle pushed 1 mm off the circle while in the tissue: caught.
  Executor executor(scene_);
  PushOffTheCircle push(*stitch.choice()->drive, 0.001);
  DriveMonitor drives(*run.plan);
  ExecutionOptions pushed = withFaults(&push);
  pushed.monitors = {&drives};
  const Verdict v = executeAndVerify(executor, *run.plan, drive.held, world().grasps, pushed);
  EXPECT_FALSE(v.verified);
  EXPECT_GT(drives.measures().front().max_off_circle_mm, 0.5);
  bool said = false;
  for (const std::string& f : v.failures)
    said |= f.find("from its drive circle") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST_F(StitchTest, ARegraspMotionThatDipsTheNeedleIntoThePadIsCaught) {
  // PSM2 holds the needle 2 mm above the pad (the example's pre-drive pose); a transfer takes it
  // 4 mm down and back: a motion no checker made.
  const NeedleDrive d(stitchAt(0, 0.01, 0, 0.012), kNeedleRadius);
  const HeldBy held{2, 106};
  const Pose above = d.needleAt(d.psiStart());
  Pose below = above;
  below.translation().z() -= 0.004;
  const MotionPrimitives mp(world());
  std::vector<WorldSample> down, up;
  ASSERT_EQ(mp.transfer(above, below, held, &down), MotionFailure::kNone);
  ASSERT_EQ(mp.transfer(below, above, held, &up), MotionFailure::kNone);
  ASSERT_TRUE(world().check(query(), down.front()).ok()) << "the premise: it starts valid";
  const SampleCheck deep = world().check(query(), down.back());
  EXPECT_EQ(deep.fault, Fault::kInTissue);
  EXPECT_NE(deep.describe().find("enters the tissue pad"), std::string::npos) << deep.describe();
  // The motion check refuses it.
  EXPECT_FALSE(checkMotion(world(), query(), down).ok);
  Plan plan;
  plan.waypoints = {HybridState{above, held}, HybridState{below, held}, HybridState{above, held}};
  Motion m;
  m.type = Motion::Type::kTransfer;
  m.held = held;
  m.trajectory = timeSamples(down, 0);
  plan.motions.push_back(m);
  m.from = 1;
  m.to = 2;
  m.trajectory = timeSamples(up, plan.motions.back().trajectory.back().t);
  plan.motions.push_back(m);
  const PlanCheck check = checkPlan(world(), query(), plan);
  EXPECT_FALSE(check.ok);
  bool named = false;
  for (const std::string& f : check.failures) named |= f.find("tissue pad") != std::string::npos;
  EXPECT_TRUE(named);
  Executor executor(scene_);
  const Verdict v = executeAndVerify(executor, plan, held, world().grasps);
  EXPECT_FALSE(v.verified);
  bool caught = false;
  for (const std::string& f : v.failures)
    caught |= f.find("enters the tissue pad outside a drive") != std::string::npos;
  EXPECT_TRUE(caught);
}

TEST_F(StitchTest, InstrumentsCollideWithThePadAndTheNeedleDoesNotInPhysics) {
  const mjModel* m = scene_->model();
  const int pad = scene_->tissuePad()->geom;
  auto collides = [m](int a, int b) {
    return (m->geom_contype[a] & m->geom_conaffinity[b]) ||
           (m->geom_contype[b] & m->geom_conaffinity[a]);
  };
  for (int g : scene_->needleGeoms()) EXPECT_FALSE(collides(g, pad));
  int instruments = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (scene_->armOfBody(m->geom_bodyid[g]) == 0 || scene_->isBoundGeom(g)) continue;
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;  // visual
    EXPECT_TRUE(collides(g, pad)) << mj_id2name(m, mjOBJ_GEOM, g);
    ++instruments;
  }
  EXPECT_EQ(instruments, 10);  // five collision geoms per arm
  // The pad as the interfaces fix it: top face z = -0.03, centre (0, 0.01), 80 x 80 mm.
  EXPECT_NEAR(scene_->tissuePad()->top.z(), -0.03, 1e-12);
  EXPECT_NEAR(scene_->tissuePad()->top.y(), 0.01, 1e-12);
  EXPECT_NEAR(scene_->tissuePad()->half_x, 0.04, 1e-12);
  EXPECT_NEAR(scene_->tissuePad()->half_y, 0.04, 1e-12);
}

}  // namespace
}  // namespace nr
