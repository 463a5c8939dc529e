#include "tasks/regrasp/regrasp_task.h"

#include <stdexcept>

#include "core/run_errors.h"
#include "io/paths.h"
#include "planning/plan_builder.h"
#include "tasks/regrasp/regrasp_bench.h"
#include "tasks/regrasp/regrasp_goal.h"
#include "world/problem_states.h"

namespace nr {

namespace {

class RegraspRun : public TaskRun {
 public:
  RegraspRun(const HybridState& start, const HybridState& goal) {
    start_ = start;
    goal_ = goal;
  }
  TaskPlanning plan(RegraspPlanner& planner, const PlanRequest& q) override {
    TaskPlanning out;
    out.planning = planner.solve(start_, goal_, q.time_limit_s, q.seed, q.stop);
    if (q.stop && q.stop->load()) throw Interrupted();
    if (out.planning.solved) out.plan = buildPlan(planner.primitives(), out.planning, q.scene);
    return out;
  }
  HybridState end(const Plan&) const override { return goal_; }
  void checkPlan(const World&, const Plan& plan, PlanFaults& fail) const override {
    for (const Motion& m : plan.motions)
      if (m.inTissue()) {
        fail("stitch", "the plan drives a stitch, but the problem asks for none");
        return;
      }
  }
  // The last closure's grasp ends the task as it is when it is the goal's arm, within the final
  // tolerance of the goal grasp along the wire and in roll, in its sector.
  bool accepts(const World& world, const HybridState& b, const LoopPoint&) const override {
    const VerifyTolerances tol = VerifyTolerances::underNoise();
    const GraspDifference e = graspDifference(world.grasps[goal_.held.grasp].needle_in_tip,
                                              world.grasps[b.held.grasp].needle_in_tip);
    return b.held.arm == goal_.held.arm && e.sector == world.grasps.sector(goal_.held.grasp) &&
           e.slide_m * 1000 <= tol.final_slide_m * 1000 &&
           e.roll_rad * kRadToDeg <= tol.final_roll_deg;
  }
  // On to the goal; keeping the believed grasp, to the goal's pose with it, where its holder can
  // take that pose (its joints there may pass a limit the planned grasp's do not: then the plan
  // goes on as it is).
  RestResult rest(const RestRequest& q, Plan& rest) const override {
    if (!q.keep) return appendRegraspLeg(q, q.from, goal_, rest);
    const HybridState end_here{goal_.needle, q.from.held};
    SceneQuery query(q.world.scene);
    if (q.from.held.arm != goal_.held.arm ||
        !q.world.checkState(query, end_here.needle, end_here.held, false, nullptr, 0.0).ok())
      return RestResult{};
    return appendRegraspLeg(q, q.from, end_here, rest);
  }
};

class RegraspTask : public Task {
 public:
  RegraspTask() : Task("regrasp", defaultScenePath, regraspTrials, regraspBench) {}
  std::unique_ptr<TaskRun> prepare(const TaskContext& c, const Problem& p) const override {
    return std::make_unique<RegraspRun>(
        resolveState(c.world, c.query, p.start, p.file, "start"),
        resolveState(c.world, c.query, regraspGoalOf(p), p.file, "goal"));
  }
  // A plan given whole is held to the problem's start and goal, as a planned one.
  std::unique_ptr<TaskRun> forPlan(const TaskContext& c, const Problem& p,
                                   const Plan&) const override {
    return prepare(c, p);
  }
  std::unique_ptr<TaskRun> ownPlan(const TaskContext&, const Plan& plan) const override {
    if (plan.waypoints.empty()) return nullptr;
    return std::make_unique<RegraspRun>(plan.waypoints.front(), plan.waypoints.back());
  }
};

}  // namespace

const Task& regraspTask() {
  static const RegraspTask task;
  return task;
}

Problem drawRegrasp(ProblemGenerator& gen, int handoffs) {
  if (handoffs < 1 || handoffs > 3) throw std::invalid_argument("handoffs must be 1, 2 or 3");
  const World& world = gen.world();
  Problem p;
  p.scene = world.scene->path();
  const int start_arm = gen.drawArm();
  p.start = gen.drawState(start_arm, [](int) { return true; });
  const int s_sector = world.grasps.sector(p.start.grasp);
  const int goal_arm = handoffs == 2 ? start_arm : otherArm(start_arm);
  p.goal = std::make_shared<const RegraspGoal>(gen.drawState(goal_arm, [&](int g) {
    const int s = world.grasps.sector(g);
    return handoffs == 3 ? s == s_sector : s != s_sector;
  }));
  p.seed = gen.drawSeed();
  return p;
}

}  // namespace nr
