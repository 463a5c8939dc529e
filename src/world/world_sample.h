// Owns one instant of the whole world as the checks see it: both arms (joints, jaws, grasps,
// grasp zones) and the needle pose, and the contacts that instant allows.
#pragma once

#include "core/plan.h"

namespace nr {

// Contacts that are expected and not collisions: the jaws of an arm that holds the needle, or
// that is grasping or releasing it (its final approach, closing, opening and retreat).
struct AllowedContacts {
  bool jaws_needle[2] = {false, false};
};

struct WorldSample : ArmsState {
  Pose needle = Pose::Identity();
  AllowedContacts allowed() const {
    AllowedContacts a;
    for (int k = 0; k < 2; ++k) a.jaws_needle[k] = grasp[k] >= 0 || at_needle[k];
    return a;
  }
};

}  // namespace nr
