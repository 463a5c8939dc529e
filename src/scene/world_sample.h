// Owns one instant of the whole world as the checks see it: both arms (joints, jaws, grasps,
// grasp zones) and the needle pose, and the contacts that instant allows.
#pragma once

#include "core/plan.h"
#include "kinematics/needle_drive.h"

namespace nr {

// Contacts that are expected and not collisions: the jaws of an arm that holds the needle, or
// that is grasping or releasing it (its final approach, closing, opening and retreat).
struct AllowedContacts {
  bool jaws_needle[2] = {false, false};
};

struct WorldSample : ArmsState {
  Pose needle = Pose::Identity();
  // A sample of a needle drive: the needle may be in the tissue pad, on this drive's circle
  // (which outlives the sample). `drive_step`: a configuration inside the step between two
  // drive samples, as the executor interpolates them (in the pad along the circle, up to the
  // interpolation's small deviation, which the verifier measures in the executed run).
  const NeedleDrive* drive = nullptr;
  bool drive_step = false;
  // A pull's lift (with `drive`): the needle leaves the tissue along the normal, off the
  // circle; it may be within the clearance of the surface, never below it.
  bool lifting = false;
  AllowedContacts allowed() const {
    AllowedContacts a;
    for (int k = 0; k < 2; ++k) a.jaws_needle[k] = grasp[k] >= 0 || at_needle[k];
    return a;
  }
};

}  // namespace nr
