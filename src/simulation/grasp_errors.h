// Owns what really happens when a gripper closes on the needle under a grasp-error model
// (docs/DESIGN.md, "Uncertainty"): whether its jaws catch the wire (the capture window) and the
// grasp they take, offset by a slide and roll drawn from the world's stream; and the start
// grasp's own error. A needle in the tissue is held there: jaws that close on it take it where
// it is, without slide or roll. The truth: only the simulation holds it.
#pragma once

#include <optional>

#include "grasps/grasp_capture.h"
#include "kinematics/se3.h"
#include "simulation/grasp_noise.h"

namespace nr {

class GraspErrorModel {
 public:
  GraspErrorModel(const NoiseSettings& settings, unsigned seed) : draws_(settings, seed) {}
  // The grasp the start holder really has, holding `held` as planned.
  Pose start(const Grasp& held);
  // The grasp a gripper really takes, closing where `aimed` puts its jaws on a needle that really
  // sits at `needle_in_tip` (in its tool tip); `last`: no handoff follows in the plan in force;
  // `in_tissue`: the needle is held by the tissue. None for a miss.
  std::optional<Pose> close(const Grasp& aimed, const Pose& needle_in_tip, bool last,
                            bool in_tissue = false);
  // A closure that catches nothing whatever the jaws' aim (a test's fault).
  std::optional<Pose> missed() {
    ++closures_;
    ++misses_;
    return std::nullopt;
  }
  int closures() const { return closures_; }  // the start among them
  int misses() const { return misses_; }

 private:
  ClosureDraws draws_;
  int closures_ = 0, misses_ = 0;
};

}  // namespace nr
