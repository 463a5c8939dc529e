// Owns what every planning part needs to know about the world: the compiled scene (shared,
// read-only), the grasp set, and a pool of per-thread scene queries, since OMPL may call
// validity checks from several threads and each mjData must have one user.
#pragma once

#include <memory>
#include <mutex>
#include <thread>
#include <unordered_map>

#include "grasps/grasp_set.h"
#include "grasps/handoff_rules.h"
#include "simulation/scene_query.h"

namespace nr {

class SceneQueryPool {
 public:
  explicit SceneQueryPool(std::shared_ptr<const SceneModel> scene) : scene_(std::move(scene)) {}
  SceneQuery& local() const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& q = queries_[std::this_thread::get_id()];
    if (!q) q = std::make_unique<SceneQuery>(scene_);
    return *q;
  }
  long totalQueries() const {
    std::lock_guard<std::mutex> lock(mutex_);
    long n = 0;
    for (const auto& kv : queries_) n += kv.second->queries();
    return n;
  }

 private:
  std::shared_ptr<const SceneModel> scene_;
  mutable std::mutex mutex_;
  mutable std::unordered_map<std::thread::id, std::unique_ptr<SceneQuery>> queries_;
};

struct RegraspContext {
  RegraspContext(std::shared_ptr<const SceneModel> s, const GraspSet& g)
      : scene(std::move(s)), grasps(g), queries(scene) {}
  std::shared_ptr<const SceneModel> scene;
  const GraspSet& grasps;
  SceneQueryPool queries;

  const Pose& base(int arm) const { return scene->arm(arm).base; }
  // Tool-tip pose (in the arm's base frame) that holds the needle at `needle` with `grasp`.
  Pose tipInBase(int arm, const Pose& needle, int grasp) const {
    return base(arm).inverse() * needle * grasps[grasp].needle_in_tip.inverse();
  }
  Pose needleFromJoints(int arm, const Joints& q, int grasp) const {
    return base(arm) * PsmKinematics::forward(q) * grasps[grasp].needle_in_tip;
  }
};

}  // namespace nr
