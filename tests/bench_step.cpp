// Microseconds per physics step of an execution as the executor takes it: the paper example's
// plan executed and verified in full (mj_step, the trajectory controller, the welds and every
// monitor), under each integrator MuJoCo 2.2.2 offers for it, set on the executor's own model
// copy. The scene's own integrator is the first; what each step costs beside mj_step is read
// off a profile (perf record on simulate-and-verify --no-render).
#include <benchmark/benchmark.h>

#include <stdexcept>

#include "io/paths.h"
#include "planning/plan_builder.h"
#include "planning/regrasp_planner.h"
#include "scene/scene_query.h"
#include "simulation/verifier.h"
#include "tasks/goals.h"
#include "tasks/regrasp/regrasp_goal.h"
#include "world/problem_states.h"

namespace nr {
namespace {

class Integrator : public FaultHook {
 public:
  explicit Integrator(int integrator) : integrator_(integrator) {}
  void prepare(mjModel* m, const SceneModel&) override {
    if (integrator_ >= 0) m->opt.integrator = integrator_;
  }

 private:
  int integrator_;
};

struct PaperRun {
  std::shared_ptr<const SceneModel> scene = SceneModel::load(defaultScenePath());
  World world{scene, GraspSet::paper()};
  Plan plan;
  HybridState goal;
  PaperRun() {
    SceneQuery query(scene);
    const Problem p = readProblem(defaultProblemPath());
    const HybridState start = resolveState(world, query, p.start, "bench", "start");
    goal = resolveState(world, query, regraspGoalOf(p), "bench", "goal");
    RegraspPlanner planner(world);
    const PlanningResult r = planner.solve(start, goal, 30.0, p.seed);
    if (!r.solved) throw std::runtime_error("the paper example did not plan");
    plan = buildPlan(planner.primitives(), r, "bench");
  }
};

void BM_ExecutePaperExample(benchmark::State& state) {
  static const PaperRun run;
  Executor executor(run.scene);
  Integrator integrator(static_cast<int>(state.range(0)));
  ExecutionOptions options;
  options.faults = &integrator;
  double steps = 0;
  for (auto _ : state) {
    const Verdict v =
        executeAndVerify(executor, run.plan, run.goal.held, run.world.grasps, options);
    if (!v.verified) state.SkipWithError(("not verified: " + v.failures.front()).c_str());
    steps += v.sim_time_s / run.scene->model()->opt.timestep;
  }
  // Seconds per step, printed with its SI prefix (19.4us).
  state.counters["step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(state.range(0) < 0              ? "the scene's"
                 : state.range(0) == mjINT_EULER ? "Euler"
                                                 : "implicit");
}
BENCHMARK(BM_ExecutePaperExample)
    ->Arg(-1)
    ->Arg(mjINT_IMPLICIT)
    ->Arg(mjINT_EULER)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace nr

BENCHMARK_MAIN();
