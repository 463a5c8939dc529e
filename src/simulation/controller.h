// Owns the arms' servo commands at every physics step: the planned joints and jaws interpolated
// between the timeline's samples, the planned joint velocity fed forward to the velocity
// servos, and the arms' gravity and velocity-product forces fed forward through qfrc_applied,
// as a real arm controller does, so the servos only correct tracking error. The needle gets no
// force from it.
#pragma once

#include "scene/scene_model.h"
#include "simulation/timeline.h"

namespace nr {

struct ArmCommand {
  Joints q = PsmKinematics::home(), v = Joints::Zero();
  double jaw = 0;
};

class TrajectoryController {
 public:
  TrajectoryController(const SceneModel& scene, const Timeline& timeline)
      : scene_(scene), tl_(timeline) {}
  // Moves one sample on when the next one's time has come; returns whether it moved (call it
  // until it returns false, applying each sample's grasp flags in order).
  bool advance(double t);
  size_t index() const { return k_; }
  const TrajectorySample& current() const { return tl_.samples[k_]; }
  // The commanded joints, velocities and jaws at time t.
  void command(double t, ArmCommand out[2]) const;
  // Writes commands to the actuators and the feed-forward forces (needs mj_forward's bias).
  void apply(const ArmCommand cmd[2], const mjModel* m, mjData* d) const;

 private:
  const SceneModel& scene_;
  const Timeline& tl_;
  size_t k_ = 0;
};

}  // namespace nr
