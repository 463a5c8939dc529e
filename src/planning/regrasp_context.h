// Owns what every planning part needs to know about the world: the compiled scene (shared,
// read-only), the grasp set, and a pool of per-thread scene queries, since OMPL may call
// validity checks from several threads and each mjData must have one user.
#pragma once

#include <cmath>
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
  // The surgeon must see the needle: its centre inside the endoscope's view cone (kViewMargin
  // of the half field of view) and at least kViewMinDistance ahead of the lens.
  static constexpr double kViewMargin = 1.0, kViewMinDistance = 0.015;
  bool needleInView(const Pose& needle) const {
    const Pose& cam = scene->endoscopeCamera();
    const Eigen::Vector3d v = cam.inverse() * needle.translation();
    const double ahead = -v.z();
    if (ahead < kViewMinDistance) return false;
    return std::atan2(v.head<2>().norm(), ahead) <= kViewMargin * 0.5 * scene->endoscopeFovyRad();
  }
};

}  // namespace nr
