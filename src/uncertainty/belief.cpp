#include "uncertainty/belief.h"

#include "grasps/grasp_capture.h"
#include "simulation/grasp_noise.h"

namespace nr {

namespace {

bool within(const GraspDifference& d, double mm, double deg) {
  return d.slide_m * 1000 <= mm && d.roll_rad * kRadToDeg <= deg;
}

}  // namespace

bool Belief::movedFrom(int arm, int assumed) const {
  const GraspDifference e = graspDifference(grasps_[assumed].needle_in_tip, *grasp_(arm));
  return !within(e, NoiseSettings::kReplanMm, NoiseSettings::kReplanDeg);
}

bool Belief::near(int arm, int want, double slide_mm, double roll_deg) const {
  const GraspDifference e = graspDifference(grasps_[want].needle_in_tip, *grasp_(arm));
  return e.sector == grasps_.sector(want) && within(e, slide_mm, roll_deg);
}

Belief::Believed Belief::believed(int arm, const Joints& q, const Pose& base) const {
  Believed b{grasps_, {}};
  const int extra = b.grasps.addExtra(*grasp_(arm));
  b.state = HybridState{heldNeedle(base, q, b.grasps[extra]), HeldBy{arm, extra}};
  return b;
}

}  // namespace nr
