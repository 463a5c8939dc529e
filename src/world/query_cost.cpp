#include "world/query_cost.h"

#include <chrono>
#include <random>

namespace nr {

std::vector<WorldSample> costModelSamples(const World& world, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<WorldSample> samples;
  while (static_cast<int>(samples.size()) < count) {
    const HeldBy held{1 + static_cast<int>(rng() % 2), 147};
    const Joints q = PsmKinematics::uniformWithinLimits(rng);
    samples.push_back(world.holding(held, q, world.needleFromJoints(held.arm, q, held.grasp)));
  }
  return samples;
}

QueryCost measureQueryCost(const World& world, const std::vector<WorldSample>& samples) {
  constexpr int kRepeats = 5;
  using clock = std::chrono::steady_clock;
  auto perQueryUs = [&](clock::duration d) {
    return std::chrono::duration<double, std::micro>(d).count() /
           (kRepeats * static_cast<double>(samples.size()));
  };
  QueryCost c;
  SceneQuery query(world.scene);
  long hits = 0;
  for (const bool distances : {false, true}) {
    const auto t0 = clock::now();
    for (int rep = 0; rep < kRepeats; ++rep)
      for (const WorldSample& s : samples)
        hits += query.proximity(s, nullptr, distances).nearest < SceneModel::kPlanningClearance;
    (distances ? c.distance_query_us : c.clearance_query_us) = perQueryUs(clock::now() - t0);
  }

  const mjModel* m = world.scene->model();
  const OwnedData data = makeData(m);
  mjData* d = data.get();
  const auto t1 = clock::now();
  for (int rep = 0; rep < kRepeats; ++rep)
    for (const WorldSample& s : samples) {
      writeSample(*world.scene, s, d->qpos);
      mj_kinematics(m, d);
      mj_collision(m, d);
      hits += d->ncon;
    }
  c.full_query_us = perQueryUs(clock::now() - t1);
  // Keeps the loops from being optimised away.
  if (hits < 0) c.full_query_us = -1;
  return c;
}

}  // namespace nr
