#include <gtest/gtest.h>

#include "execution_options.h"
#include "io/paths.h"
#include "plan_check/plan_checker.h"
#include "planning/plan_builder.h"
#include "planning/regrasp_planner.h"
#include "rendering/offscreen_renderer.h"
#include "scene/scene_query.h"
#include "scene_fixture.h"
#include "simulation/verifier.h"
#include "tasks/goals.h"
#include "tasks/regrasp/regrasp_goal.h"
#include "tasks/regrasp/regrasp_task.h"
#include "world/problem_generator.h"
#include "world/problem_states.h"

namespace nr {

// The faults the verifier must catch, installed through the executor's fault hook.
// The receiving weld of `arm` never engages.
class WeldNeverEngages : public FaultHook {
 public:
  explicit WeldNeverEngages(int arm) : arm_(arm) {}
  bool weldEngages(int arm, double) override { return arm != arm_; }

 private:
  int arm_;
};

// The servos of `arm` get 1/1000 of their force range.
class WeakServos : public FaultHook {
 public:
  explicit WeakServos(int arm) : arm_(arm) {}
  void prepare(mjModel* m, const SceneModel& scene) override {
    const ArmIndex& arm = scene.arm(arm_);
    for (size_t j = 0; j < 6; ++j)
      for (int act : {arm.pos_actuator[j], arm.vel_actuator[j]})
        for (int k = 0; k < 2; ++k) m->actuator_forcerange[2 * act + k] *= 1e-3;
  }

 private:
  int arm_;
};

// From `at_s` the arm not holding drives its shaft through the needle's centre, 20 mm past it,
// over one second.
class KnockWithRestingArm : public FaultHook {
 public:
  explicit KnockWithRestingArm(double at_s) : at_s_(at_s) {}
  void command(const mjData* d, const SceneModel& scene, const TrajectorySample& planned,
               ArmCommand* cmd) override {
    if (d->time < at_s_) return;
    for (int a = 0; a < 2; ++a) {
      if (planned.grasp[a] >= 0 || planned.grasp[1 - a] < 0) continue;
      const Eigen::Vector3d c =
          scene.arm(a + 1).base.inverse() * bodyPose(d, scene.needleBody()).translation();
      Joints knock = PsmKinematics::home();
      knock[0] = std::atan2(c.x(), -c.z());
      knock[1] = -std::atan2(c.y(), std::hypot(c.x(), c.z()));
      knock[2] = std::min(PsmKinematics::upperLimits()[2], c.norm() + 0.02);
      const double f = std::min(1.0, d->time - at_s_);
      cmd[a].q = cmd[a].q + f * (knock - cmd[a].q);
      cmd[a].v = Joints::Zero();
    }
  }

 private:
  double at_s_;
};

class ExecutionTest : public SceneFixture {
 protected:
  Plan planFor(const Problem& p, HeldBy* goal) const {
    const HybridState s = resolveState(ctx(), query(), p.start, "t", "start");
    const HybridState g = resolveState(ctx(), query(), regraspGoalOf(p), "t", "goal");
    *goal = g.held;
    RegraspPlanner planner(ctx());
    const PlanningResult r = planner.solve(s, g, 30.0, p.seed);
    EXPECT_TRUE(r.solved);
    return buildPlan(planner.primitives(), r, "s");
  }
  static bool mentions(const Verdict& v, const std::string& what) {
    for (const std::string& f : v.failures)
      if (f.find(what) != std::string::npos) return true;
    return false;
  }
};

// Regression on executed grasps: fixed-seed problems needing 1, 2, 3 handoffs and the paper
// example execute in dynamics and verify; the final grasp is the goal grasp within 0.5 mm / 1 deg.
TEST_F(ExecutionTest, PlansForOneTwoThreeHandoffsAndThePaperExampleExecuteAndVerify) {
  std::vector<std::pair<std::string, Problem>> problems;
  problems.emplace_back("paper example", readProblem(defaultProblemPath()));
  for (int n = 1; n <= 3; ++n) {
    ProblemGenerator gen(ctx(), 100 + static_cast<unsigned>(n));
    problems.emplace_back(std::to_string(n) + " handoffs", drawRegrasp(gen, n));
  }
  Executor executor(scene_);
  for (const auto& [name, problem] : problems) {
    HeldBy goal;
    const Plan plan = planFor(problem, &goal);
    const Verdict v = executeAndVerify(executor, plan, goal, ctx().grasps);
    EXPECT_TRUE(v.verified) << name << ": " << (v.failures.empty() ? "" : v.failures[0]);
    EXPECT_FALSE(v.needle_dropped) << name;
    EXPECT_LT(v.final_grasp_error_mm, 0.5) << name;
    EXPECT_LT(v.final_grasp_error_deg, 1.0) << name;
    EXPECT_GT(v.final_grasp_error_mm, 0.0) << name << ": measured, not copied from the plan";
    EXPECT_EQ(v.unexpected_contacts, 0) << name;
    EXPECT_NEAR(v.sim_time_s, plan.motions.back().trajectory.back().t + Executor::kSettleTime,
                0.01);
    std::printf(
        "[ note ] %s: %d handoffs, sim %.2f s, tracking %.3f mm, needle %.3f mm / %.3f deg, final "
        "%.4f mm / %.4f deg\n",
        name.c_str(), plan.handoffs, v.sim_time_s, v.max_tracking_error_mm, v.max_needle_error_mm,
        v.max_needle_error_deg, v.final_grasp_error_mm, v.final_grasp_error_deg);
  }
}

// Regression on an executed grasp: trial 12 of the seed-1 one-handoff benchmark hands over
// between grasps one arc step (5.3 mm) apart, across a sector boundary. When the jaws came in
// wide open from home, no direct handoff existed and the plan took 3; it now takes the one
// Table I says and executes.
TEST_F(ExecutionTest, AdjacentGraspsAreHandedOverDirectlyAndVerify) {
  ProblemGenerator gen(ctx(), ProblemGenerator::trialSeed(1, 1, 12));
  const Problem p = drawRegrasp(gen, 1);
  const double arc_gap = std::abs(ctx().grasps[p.start.grasp].params.arc -
                                  ctx().grasps[regraspGoalOf(p).grasp].params.arc);
  ASSERT_NEAR(arc_gap, GraspGrid{}.arc_step, 1e-9) << "the premise: neighbouring grasps";
  const HybridState s = resolveState(ctx(), query(), p.start, "t", "start");
  const HybridState g = resolveState(ctx(), query(), regraspGoalOf(p), "t", "goal");
  RegraspPlanner planner(ctx());
  const PlanningResult r = planner.solve(s, g, 30.0, p.seed);
  ASSERT_TRUE(r.solved);
  EXPECT_EQ(r.handoffs(), 1);
  Executor executor(scene_);
  const Verdict v =
      executeAndVerify(executor, buildPlan(planner.primitives(), r, "s"), g.held, ctx().grasps);
  EXPECT_TRUE(v.verified) << (v.failures.empty() ? "" : v.failures[0]);
  EXPECT_EQ(v.unexpected_contacts, 0);
}

TEST_F(ExecutionTest, VerifierCatchesAReceiverThatClosesAfterTheGiverLetsGo) {
  HeldBy goal;
  const Plan good = planFor(readProblem(defaultProblemPath()), &goal);
  Plan bad = good;
  // In the first handoff the receiver takes hold only once the giver has backed away.
  for (Motion& m : bad.motions) {
    if (m.type != Motion::Type::kHandoff) continue;
    const int r = m.receiver.arm - 1, g = m.giver.arm - 1;
    size_t released = 0;
    for (size_t i = 0; i < m.trajectory.size(); ++i)
      if (m.trajectory[i].grasp[g] < 0 && released == 0) released = i;
    for (size_t i = 0; i < m.trajectory.size(); ++i)
      if (i < released + 60) m.trajectory[i].grasp[r] = -1;
    break;
  }
  Executor executor(scene_);
  const Verdict v = executeAndVerify(executor, bad, goal, ctx().grasps);
  EXPECT_FALSE(v.verified);
  EXPECT_TRUE(v.needle_dropped);
  EXPECT_TRUE(mentions(v, "needle dropped"));
  EXPECT_TRUE(mentions(v, "no gripper held the needle"));
}

TEST_F(ExecutionTest, VerifierCatchesATransferPushedThroughTheEndoscope) {
  Joints q;
  q << 0.1, -0.05, 0.16, 0.3, 0.0, 0.2;
  Joints qe;
  qe << -0.2, 0.6, 0.2, 0.3, 0.0, 0.2;
  const HeldBy held{1, 147};
  // Joint-space interpolation straight into the column: a plan no checker made.
  std::vector<WorldSample> samples;
  const int n = 200;
  for (int i = 0; i <= n; ++i) {
    WorldSample s;
    s.q[0] = q + (qe - q) * (double(i) / n);
    s.grasp[0] = 147;
    s.needle = ctx().needleFromJoints(1, s.q[0], 147);
    samples.push_back(s);
  }
  Plan plan;
  plan.waypoints = {HybridState{ctx().needleFromJoints(1, q, 147), held},
                    HybridState{ctx().needleFromJoints(1, qe, 147), held}};
  Motion m;
  m.held = held;
  m.trajectory = timeSamples(samples, 0.0);
  plan.motions.push_back(m);
  EXPECT_FALSE(checkPlan(ctx(), query(), plan).ok) << "the independent re-check sees it too";
  Executor executor(scene_);
  const Verdict v = executeAndVerify(executor, plan, held, ctx().grasps);
  EXPECT_FALSE(v.verified);
  EXPECT_GE(v.unexpected_contacts, 1);
  EXPECT_TRUE(mentions(v, "endoscope_column"));
}

TEST_F(ExecutionTest, VerifierCatchesAPlanEndingInTheWrongGrasp) {
  HeldBy goal;
  const Plan plan = planFor(readProblem(defaultProblemPath()), &goal);
  Executor executor(scene_);
  Verifier verifier(plan);
  const double t = executor.run(plan, ctx().grasps, verifier.monitors(*scene_));
  ASSERT_TRUE(verifier.verdict(goal, ctx().grasps, t).verified);
  // The same run judged against goals it did not reach.
  const HeldBy wrong{goal.arm, goal.grasp == 147 ? 146 : 147};
  const Verdict v = verifier.verdict(wrong, ctx().grasps, t);
  EXPECT_FALSE(v.verified);
  EXPECT_TRUE(mentions(v, "final grasp is off the goal grasp"));
  const Verdict other_arm =
      verifier.verdict(HeldBy{otherArm(goal.arm), goal.grasp}, ctx().grasps, t);
  EXPECT_TRUE(mentions(other_arm, "does not hold the needle at the end"));
}

// Faults in execution: the verifier catches each one on an otherwise good plan.
TEST_F(ExecutionTest, VerifierCatchesAReceivingWeldThatFails) {
  HeldBy goal;
  const Plan plan = planFor(readProblem(defaultProblemPath()), &goal);
  int receiver = 0;
  for (const Motion& m : plan.motions)
    if (m.type == Motion::Type::kHandoff) {
      receiver = m.receiver.arm;  // the first receiver
      break;
    }
  ASSERT_NE(receiver, 0);
  WeldNeverEngages fault(receiver);
  Executor executor(scene_);
  const Verdict v = executeAndVerify(executor, plan, goal, ctx().grasps, withFaults(&fault));
  EXPECT_FALSE(v.verified);
  EXPECT_TRUE(mentions(v, "grasp weld failed to engage"));
  EXPECT_TRUE(v.needle_dropped);
}

TEST_F(ExecutionTest, VerifierCatchesAnActuatorThatSaturates) {
  HeldBy goal;
  const Plan plan = planFor(readProblem(defaultProblemPath()), &goal);
  WeakServos fault(1);
  Executor executor(scene_);
  const Verdict v = executeAndVerify(executor, plan, goal, ctx().grasps, withFaults(&fault));
  EXPECT_FALSE(v.verified);
  EXPECT_TRUE(mentions(v, "saturated")) << (v.failures.empty() ? "" : v.failures[0]);
  // The same executor, fault cleared, runs the plan clean again.
  EXPECT_TRUE(executeAndVerify(executor, plan, goal, ctx().grasps).verified);
}

TEST_F(ExecutionTest, VerifierCatchesTheNeedleKnockedByTheRestingArm) {
  HeldBy goal;
  const Plan plan = planFor(readProblem(defaultProblemPath()), &goal);
  KnockWithRestingArm fault(0.5);
  Executor executor(scene_);
  const Verdict v = executeAndVerify(executor, plan, goal, ctx().grasps, withFaults(&fault));
  EXPECT_FALSE(v.verified);
  EXPECT_TRUE(mentions(v, "unexpected contact")) << (v.failures.empty() ? "" : v.failures[0]);
  EXPECT_TRUE(mentions(v, "needle"));
}

TEST_F(ExecutionTest, KeyFramesShowTheNeedleInTheEndoscope) {
  HeldBy goal;
  const Plan plan = planFor(readProblem(defaultProblemPath()), &goal);
  OffscreenRenderer renderer(scene_, 320, 240);
  std::vector<std::string> labels;
  int frames_with_needle = 0;
  Executor executor(scene_);
  executor.run(plan, ctx().grasps, {}, withFrames([&](const std::string& label, const mjData* d) {
                 labels.push_back(label);
                 int n = 0;
                 for (int id : renderer.renderGeomIds(d, "endoscope"))
                   if (id >= 0 && scene_->isNeedleGeom(id)) ++n;
                 if (n > 20) ++frames_with_needle;
               }));
  // The start, each motion's end, each handoff's both-hold instant, the end.
  ASSERT_EQ(labels.size(), plan.motions.size() + 2 + static_cast<size_t>(plan.handoffs));
  EXPECT_EQ(labels.front(), "000_start");
  EXPECT_NE(labels.back().find("_end"), std::string::npos);
  EXPECT_EQ(frames_with_needle, static_cast<int>(labels.size()));
}

}  // namespace nr
