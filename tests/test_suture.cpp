// The running suture: the pull's geometry, the choice of driver and puller and what it refuses,
// the verifier catching a bad pull or tip handoff, and the shipped four-throw example planned,
// executed and verified with every check measured.
#include <gtest/gtest.h>

#include <random>

#include "core/input_error.h"
#include "io/paths.h"
#include "io/problem_file.h"
#include "pipeline/pipeline.h"
#include "scene_fixture.h"
#include "simulation/timeline.h"
#include "simulation/verifier.h"
#include "suture/suture_planner.h"
#include "suture/throw_choice.h"
#include "world/plan_checker.h"

namespace nr {
namespace {

constexpr double kPi = NeedleDrive::kPi;

Problem example() {
  return loadProblem(sourceDir() + "/scenes/problems/running_suture_example.json", 148);
}

// The example with its first throw only: what the fault tests execute (one throw, not four).
Problem oneThrow() {
  Problem p = example();
  p.suture->throws.resize(1);
  p.suture->wound.reset();
  return p;
}

Eigen::Vector3d pointAt(const Pose& needle, double t) {
  return needle * Eigen::Vector3d(kNeedleRadius * std::cos(t), kNeedleRadius * std::sin(t), 0);
}

class SutureTest : public SceneFixtureOf<sutureScenePath> {
 protected:
  static void SetUpTestSuite() {
    SceneFixtureOf<sutureScenePath>::SetUpTestSuite();
    pipeline_ = std::make_unique<Pipeline>(*ctx_, PlannerConfig::defaults(), false);
    one_ = std::make_unique<PipelineRun>(pipeline_->run(oneThrow(), "scenes/suture_pad.xml"));
  }
  static void TearDownTestSuite() {
    one_.reset();
    pipeline_.reset();
    SceneFixtureOf<sutureScenePath>::TearDownTestSuite();
  }
  const World& world() const { return ctx(); }
  // The one-throw plan's motion of a type.
  static const Motion& motionOf(const Plan& plan, Motion::Type type) {
    for (const Motion& m : plan.motions)
      if (m.type == type) return m;
    throw std::logic_error("no such motion");
  }
  static Motion& motionOf(Plan& plan, Motion::Type type) {
    return const_cast<Motion&>(motionOf(static_cast<const Plan&>(plan), type));
  }
  Verdict execute(const Plan& plan, const HybridState& goal, FaultHook* faults = nullptr) const {
    Executor executor(scene_);
    return executeAndVerify(executor, plan, goal, world().grasps, {}, faults);
  }
  static bool says(const std::vector<std::string>& failures, const std::string& what) {
    for (const std::string& f : failures)
      if (f.find(what) != std::string::npos) return true;
    return false;
  }

  static inline std::unique_ptr<Pipeline> pipeline_;
  static inline std::unique_ptr<PipelineRun> one_;
};

TEST(NeedlePull, EveryPullSampleKeepsTheNeedleOnTheCircleAndTheTailEndsPastTheExit) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> dir(0, 2 * kPi), bite(0.006, 0.020), out(0.5, 1.2);
  for (int trial = 0; trial < 40; ++trial) {
    StitchSpec s;
    const Eigen::Vector3d c(0, 0.01, -0.03), u(std::cos(dir(rng)), std::sin(dir(rng)), 0);
    const double w = bite(rng);
    s.entry = c - 0.5 * w * u.normalized();
    s.exit = c + 0.5 * w * u.normalized();
    const NeedleDrive d(s, kNeedleRadius, out(rng));
    size_t turns = 0;
    const std::vector<Pose> poses = d.pullPoses(&turns);
    ASSERT_GT(turns, 1u);
    ASSERT_GT(poses.size(), turns);
    // The turn: from the drive's end to psi_pull, every point on the circle (1e-12 m: exact up
    // to the rounding of a few operations on centimetres), at most 1 deg apart.
    EXPECT_LT(rotationDistance(poses.front(), d.needleAt(d.psiEnd())), 1e-12);
    for (size_t i = 0; i < turns; ++i) {
      EXPECT_TRUE(d.onCircle(poses[i]));
      for (double t : {0.0, 0.9, 2.1, kPi}) EXPECT_LT(d.offCircle(pointAt(poses[i], t)), 1e-12);
      if (i > 0) {
        EXPECT_LE(rotationDistance(poses[i - 1], poses[i]), NeedleDrive::kMaxStep + 1e-9);
      }
    }
    // At psi_pull the tail (t = 0) is 0.15 rad of circle past the exit: it was at the exit
    // 0.15 rad before, and the whole needle is above the surface.
    const Pose pulled_on_circle = poses[turns - 1];
    EXPECT_LT(rotationDistance(pulled_on_circle, d.needleAt(d.psiPull())), 1e-12);
    EXPECT_LT((pointAt(d.needleAt(d.psiPull() - NeedleDrive::kTailOut), 0) - s.exit).norm(), 1e-12);
    EXPECT_GT(d.lowestHeight(pulled_on_circle), 0);
    // Then the lift: along the normal only, at most 0.5 mm apart, to every point 2.5 mm above.
    for (size_t i = turns; i < poses.size(); ++i) {
      const Eigen::Vector3d step = poses[i].translation() - poses[i - 1].translation();
      EXPECT_LE(step.norm(), NeedleDrive::kMaxLiftStep + 1e-12);
      EXPECT_LT((step - step.dot(d.normal()) * d.normal()).norm(), 1e-12);
      EXPECT_LT(rotationDistance(poses[i], pulled_on_circle), 1e-12);
    }
    EXPECT_NEAR(d.lowestHeight(poses.back()), NeedleDrive::kPullLift, 1e-9);
    EXPECT_LT(rotationDistance(poses.back(), d.pulledPose()), 1e-12);
    EXPECT_LT((poses.back().translation() - d.pulledPose().translation()).norm(), 1e-12);
  }
}

TEST_F(SutureTest, ATipGraspWhoseJawsWouldReachTheTissueIsRefused) {
  const ThrowGoal t = example().suture->throws.front();
  // At psi_out 1.2 two of the grid's arc angles lie past pi - psi_out + 0.15 and five do not.
  const NeedleDrive d(t.spec, kNeedleRadius, 1.2);
  const DriveChecker checker(world());
  int refused = 0, allowed = 0;
  for (int g = 0; g < world().grasps.size(); ++g) {
    const double arc = world().grasps[g].params.arc;
    const DriveCandidate c = checker.checkPull(d, HeldBy{1, g});
    if (arc <= kPi - d.psiOut() + NeedleDrive::kJawKeepOut) {
      ++refused;
      EXPECT_FALSE(c.feasible) << g;
      EXPECT_NE(c.failure.find("not a tip grasp, its jaws would reach the tissue"),
                std::string::npos)
          << c.failure;
    } else {
      ++allowed;
      EXPECT_EQ(c.failure.find("not a tip grasp"), std::string::npos) << c.failure;
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_GT(allowed, 0);
}

TEST_F(SutureTest, ADriverAndAPullerOnTheSameArmAreRefused) {
  ASSERT_TRUE(one_->suture);
  const ThrowChoice& c = one_->suture->choices.front();
  const ThrowPair& chosen = c.chosen();
  ASSERT_NE(chosen.driver.held.arm, chosen.puller.held.arm);
  for (const ThrowPair& p : c.ranking) EXPECT_NE(p.driver.held.arm, p.puller.held.arm);
  // The tip handoff between two grasps of one arm is no handoff.
  ThrowChooser chooser(world());
  const HeldBy same_arm{chosen.driver.held.arm, chosen.puller.held.grasp};
  HandoffRoute route;
  std::string why;
  EXPECT_FALSE(chooser.tipHandoff(*c.drive, chosen.driver.held, same_arm, 1, &route, &why));
  // And a throw limited to one arm for both is refused, saying why.
  ThrowGoal goal = example().suture->throws.front();
  goal.driver_arm = goal.puller_arm = chosen.driver.held.arm;
  try {
    chooser.choose(goal, 2, 1, "suture.json");
    FAIL() << "a throw with driver and puller on one arm was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("suture.json: goal.suture throw 2: no (driver, puller) pair"),
              std::string::npos)
        << m;
  }
}

// Moves the holder's tool tip `offset_m` along the circle's axis during [from, to]: the needle
// leaves its circle while it is in the tissue.
class PushDuring : public FaultHook {
 public:
  PushDuring(const NeedleDrive& d, double offset_m, double from, double to)
      : axis_(d.axis()), offset_(offset_m), from_(from), to_(to) {}
  void command(const mjData* d, const SceneModel& scene, const TrajectorySample& planned,
               ArmCommand* cmd) override {
    if (d->time < from_ || d->time > to_ || !planned.needle_in_tissue) return;
    const int h = planned.holder();
    Eigen::Matrix<double, 6, 1> twist = Eigen::Matrix<double, 6, 1>::Zero();
    twist.head<3>() = scene.arm(h).base.linear().transpose() * axis_ * offset_;
    const Jacobian j = PsmKinematics::jacobian(cmd[h - 1].q);
    cmd[h - 1].q += j.colPivHouseholderQr().solve(twist);
  }

 private:
  Eigen::Vector3d axis_;
  double offset_, from_, to_;
};

TEST_F(SutureTest, APullPushedOffTheCircleIsCaught) {
  ASSERT_TRUE(one_->plan);
  const Motion& pull = motionOf(*one_->plan, Motion::Type::kPull);
  // The plan as it is verifies (the premise), ...
  const Verdict clean = execute(*one_->plan, one_->goal);
  ASSERT_TRUE(clean.verified) << clean.failures.front();
  ASSERT_EQ(clean.throws.size(), 1u);
  EXPECT_LE(clean.throws[0].pull_max_off_circle_mm, 0.5);
  // ... pushed 1 mm off the circle in the pull, it does not.
  PushDuring push(*one_->suture->choices[0].drive, 0.001, pull.trajectory.front().t,
                  pull.trajectory.back().t);
  const Verdict v = execute(*one_->plan, one_->goal, &push);
  EXPECT_FALSE(v.verified);
  ASSERT_EQ(v.throws.size(), 1u);
  EXPECT_GT(v.throws[0].pull_max_off_circle_mm, 0.5);
  EXPECT_FALSE(v.throws[0].verified);
  EXPECT_TRUE(says(v.failures, "throw 1: the needle strays")) << v.failures.front();
}

TEST_F(SutureTest, APullStoppedBeforeTheTailIsOutIsCaught) {
  Plan plan = *one_->plan;
  Motion& pull = motionOf(plan, Motion::Type::kPull);
  // Halfway round: the tail is still in the tissue.
  pull.trajectory.resize(pull.trajectory.size() / 3);
  const WorldSample end = worldSampleOf(world(), pull.trajectory.back());
  plan.waypoints.back().needle = end.needle;
  const PlanCheck check = checkPlanTarget(world(), plan, one_->target);
  EXPECT_FALSE(check.ok);
  EXPECT_TRUE(says(check.failures, "its pull does not take the needle out of the tissue"))
      << (check.failures.empty() ? "" : check.failures.front());
  const Verdict v = execute(plan, HybridState{end.needle, pull.held});
  EXPECT_FALSE(v.verified);
  ASSERT_EQ(v.throws.size(), 1u);
  EXPECT_FALSE(v.throws[0].pulled_out);
  EXPECT_LT(v.throws[0].pulled_height_mm, 0);
  EXPECT_TRUE(says(v.failures, "throw 1: the pull leaves the needle's lowest point"));
}

TEST_F(SutureTest, ATipHandoffWhoseDriverReleasesBeforeThePullerHoldsIsCaught) {
  Plan plan = *one_->plan;
  Motion& tip = motionOf(plan, Motion::Type::kTipHandoff);
  const int driver = tip.giver.arm, puller = tip.receiver.arm;
  // Where both hold, neither does: the driver has opened, the puller not yet closed.
  int emptied = 0;
  for (TrajectorySample& s : tip.trajectory)
    if (s.graspOf(driver) >= 0 && s.graspOf(puller) >= 0) {
      s.graspOf(driver) = s.graspOf(puller) = -1;
      ++emptied;
    }
  ASSERT_GT(emptied, 0);
  const PlanCheck check = checkPlan(world(), plan);
  EXPECT_FALSE(check.ok);
  EXPECT_TRUE(says(check.failures, "no arm holds the needle"))
      << (check.failures.empty() ? "" : check.failures.front());
  const Verdict v = execute(plan, one_->goal);
  EXPECT_FALSE(v.verified);
  EXPECT_TRUE(v.needle_dropped);
  EXPECT_TRUE(says(v.failures, "needle dropped")) << v.failures.front();
}

TEST_F(SutureTest, TheExampleRunsFourThrowsEveryCheckMeasuredAndVerified) {
  Pipeline pipeline(world(), PlannerConfig::defaults());
  const PipelineRun run = pipeline.run(example(), "scenes/suture_pad.xml");
  ASSERT_TRUE(run.plan);
  EXPECT_TRUE(run.check->ok) << (run.check->failures.empty() ? "" : run.check->failures[0]);
  ASSERT_TRUE(run.verdict);
  EXPECT_TRUE(run.verdict->verified) << run.firstFailure();
  ASSERT_EQ(run.verdict->throws.size(), 4u);
  for (const Verdict::Throw& t : run.verdict->throws) {
    SCOPED_TRACE("throw " + std::to_string(t.number));
    // Measured in the executed run: never exactly zero, within the limits.
    for (double e :
         {t.entry_error_mm, t.exit_error_mm, t.max_off_circle_mm, t.pull_max_off_circle_mm}) {
      EXPECT_GT(e, 0);
      EXPECT_LE(e, 0.5);
    }
    EXPECT_GE(t.pulled_height_mm, 2.0);
    EXPECT_TRUE(t.pulled_out);
    EXPECT_TRUE(t.verified);
  }
  // Each throw: its regrasp, then drive, tip handoff and pull, all carrying its number.
  int last = 0;
  for (const Motion& m : run.plan->motions) {
    EXPECT_GE(m.throw_number, last);
    last = m.throw_number;
  }
  EXPECT_EQ(last, 4);
  const Report report = run.report();
  ASSERT_EQ(report.suture.size(), 4u);
  for (const ThrowReport& t : report.suture) {
    EXPECT_TRUE(t.planned);
    EXPECT_GE(t.psi_out, 0.5);
    EXPECT_LE(t.psi_out, 1.2 + 1e-12);
    EXPECT_GE(t.ranking.size(), 1u);
    EXPECT_LE(t.ranking.size(), 5u);
    EXPECT_NE(t.driver.arm, t.puller.arm);
  }
  // The key frames of every throw.
  std::vector<std::string> labels;
  for (const auto& [t, label] : Timeline::of(*run.plan).key_frames) labels.push_back(label);
  for (int k = 1; k <= 4; ++k)
    for (const char* e : {"pre_drive", "tip_at_exit", "tip_handoff", "pulled"}) {
      const std::string want = "_throw" + std::to_string(k) + "_" + e;
      bool found = false;
      for (const std::string& l : labels)
        found |= l.size() == want.size() + 3 && l.substr(3) == want;
      EXPECT_TRUE(found) << want;
    }
}

}  // namespace
}  // namespace nr
