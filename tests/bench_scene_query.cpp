// Microseconds per geometric query: the planner's own (a planning model variant, distances up
// to the query margin, the sample's contacts) and a plain mj_kinematics + mj_collision on the
// physics model, at the same states.
#include <benchmark/benchmark.h>

#include "io/paths.h"
#include "scene/scene_query.h"
#include "world/query_cost.h"

namespace nr {
namespace {

void BM_SceneQueryHome(benchmark::State& state) {
  auto scene = SceneModel::load(defaultScenePath());
  SceneQuery query(scene);
  WorldSample c;
  c.needle.translation() << 0.05, 0.05, -0.03;
  for (auto _ : state) benchmark::DoNotOptimize(query.inCollision(c));
}
BENCHMARK(BM_SceneQueryHome);

// The common planner case: one arm deep in the workspace holding the needle.
void BM_SceneQueryHolding(benchmark::State& state) {
  auto scene = SceneModel::load(defaultScenePath());
  SceneQuery query(scene);
  WorldSample c;
  c.q[0] << 0.1, -0.05, 0.16, 0.3, 0.0, 0.2;
  c.grasp[0] = 147;
  c.needle =
      scene->arm(1).base * PsmKinematics::forward(c.q[0]) * GraspSet::paper()[147].needle_in_tip;
  for (auto _ : state) benchmark::DoNotOptimize(query.inCollision(c));
}
BENCHMARK(BM_SceneQueryHolding);

// The cost model's states (regrasp-bench): one arm holding the needle somewhere in reach; a
// query with distances (the motion checks'), one for validity alone, and a plain full-model one.
void BM_SceneQueryCostModel(benchmark::State& state) {
  auto scene = SceneModel::load(defaultScenePath());
  const World world(scene, GraspSet::paper());
  const std::vector<WorldSample> samples = costModelSamples(world, 2000, 12345);
  SceneQuery query(scene);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(query.proximity(samples[i++ % samples.size()]));
}
BENCHMARK(BM_SceneQueryCostModel);

void BM_ValidityQueryCostModel(benchmark::State& state) {
  auto scene = SceneModel::load(defaultScenePath());
  const World world(scene, GraspSet::paper());
  const std::vector<WorldSample> samples = costModelSamples(world, 2000, 12345);
  SceneQuery query(scene);
  size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(query.proximity(samples[i++ % samples.size()], nullptr, false));
}
BENCHMARK(BM_ValidityQueryCostModel);

void BM_FullModelQueryCostModel(benchmark::State& state) {
  auto scene = SceneModel::load(defaultScenePath());
  const World world(scene, GraspSet::paper());
  const std::vector<WorldSample> samples = costModelSamples(world, 2000, 12345);
  const mjModel* m = scene->model();
  mjData* d = mj_makeData(m);
  size_t i = 0;
  for (auto _ : state) {
    writeSample(*scene, samples[i++ % samples.size()], d->qpos);
    mj_kinematics(m, d);
    mj_collision(m, d);
    benchmark::DoNotOptimize(d->ncon);
  }
  mj_deleteData(d);
}
BENCHMARK(BM_FullModelQueryCostModel);

}  // namespace
}  // namespace nr

BENCHMARK_MAIN();
