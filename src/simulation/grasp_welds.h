// Owns the grasps in dynamics: each arm's psmN_grasp weld between its wrist-yaw body and the
// needle, switched on at the jaw-to-needle pose of that instant (so the constraint holds the
// grasp it has instead of snapping) and off on release. A weld engages only when the needle is
// really between the jaws where the planned grasp puts it (within kEngageM / kEngageRad), as
// closing jaws take hold of a needle only where it is. Under a grasp-error model the jaws take
// the grasp they really caught instead (hold): the weld keeps the needle where it is while the
// other gripper still holds it, and settles it into the caught grasp once that one has let go
// and backed away (settle, at the end of the handoff), so the needle turns in the jaws clear
// of the other instrument.
// In MuJoCo 2.2.2 eq_active and eq_data live in mjModel, so this writes to the executor's own
// model copy.
#pragma once

#include <limits>
#include <optional>

#include "core/plan.h"
#include "scene/scene_query.h"

namespace nr {

class GraspWelds {
 public:
  GraspWelds(const SceneModel& scene, mjModel* m) : scene_(scene), m_(m) {}
  void releaseAll();
  static constexpr double kEngageM = 0.001, kEngageRad = 0.0349065850398865915;  // 1 mm, 2 deg
  // Switches arm's weld on, holding the needle where it is now relative to the wrist, when the
  // needle sits within the tolerance of `needle_in_tip` (the planned grasp); false otherwise.
  bool engage(int arm, const mjData* d, const Pose& needle_in_tip);
  // Switches arm's weld on where the needle is now, to hold it at `needle_in_tip` (the grasp
  // really caught) once no other weld is on: at once when none is, else at settle().
  void hold(int arm, const mjData* d, const Pose& needle_in_tip);
  void release(int arm);
  // The tissue's hold (scenes with a tissue_hold weld): the needle held where it is now, in the
  // pad, while no arm holds it; and let go when one takes it. False in a scene without one.
  bool holdInTissue(const mjData* d);
  void releaseTissue();
  bool tissueHolds() const;
  // Each weld that holds the needle alone and waits for its caught grasp moves it there.
  void settle(const mjData* d);
  bool on(int arm) const { return m_->eq_active[scene_.arm(arm).grasp_weld] != 0; }
  // The needle in the tool tip that arm's weld holds, when it was set by hold(); none for a
  // weld that holds the planned grasp (engage).
  const std::optional<Pose>& held(int arm) const { return held_(arm); }
  // When a weld last settled the needle into a caught grasp (-inf: never).
  double settledAt() const { return settled_at_; }

 private:
  // Writes weld `eq` (body1 to the needle) to hold the needle where it is now, and switches it on.
  void weldHere(int eq, int body1, const mjData* d);
  // Writes arm's weld to hold the needle at `needle_in_tip` and switches it on.
  void weld(int arm, const mjData* d, const Pose& needle_in_tip);
  const SceneModel& scene_;
  mjModel* m_;
  PerArm<std::optional<Pose>> held_, pending_;
  double settled_at_ = -std::numeric_limits<double>::infinity();
};

}  // namespace nr
