// Owns the grasps in dynamics: each arm's psmN_grasp weld between its wrist-yaw body and the
// needle, switched on at the jaw-to-needle pose of that instant (so the constraint holds the
// grasp it has instead of snapping) and off on release. A weld engages only when the needle is
// really between the jaws where the planned grasp puts it (within kEngageM / kEngageRad), as
// closing jaws take hold of a needle only where it is. In MuJoCo 2.2.2 eq_active and eq_data
// live in mjModel, so this writes to the executor's own model copy.
#pragma once

#include "world/scene_query.h"

namespace nr {

class GraspWelds {
 public:
  GraspWelds(const SceneModel& scene, mjModel* m) : scene_(scene), m_(m) {}
  void releaseAll();
  static constexpr double kEngageM = 0.001, kEngageRad = 0.0349065850398865915;  // 1 mm, 2 deg
  // Switches arm's weld on, holding the needle where it is now relative to the wrist, when the
  // needle sits within the tolerance of `needle_in_tip` (the planned grasp); false otherwise.
  bool engage(int arm, const mjData* d, const Pose& needle_in_tip);
  void release(int arm);
  bool on(int arm) const { return m_->eq_active[scene_.arm(arm).grasp_weld] != 0; }

 private:
  const SceneModel& scene_;
  mjModel* m_;
};

}  // namespace nr
