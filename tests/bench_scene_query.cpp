// Microseconds per geometric query (mj_kinematics + mj_collision + contact filtering).
#include <benchmark/benchmark.h>

#include "grasps/grasp_set.h"
#include "io/paths.h"
#include "world/scene_query.h"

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

}  // namespace
}  // namespace nr

BENCHMARK_MAIN();
