// Owns the closed loop's belief: per arm, the grasp it was last observed to hold (INTERFACES.md:
// the belief is the latest observation), whether it has moved from the grasp a plan assumes, and
// the believed state of a holder, whose grasp joins the loop's grasp set as an extra one (in
// general none of the 148) only when a replan is made from it.
#pragma once

#include <optional>

#include "core/plan.h"
#include "simulation/observation.h"

namespace nr {

class Belief {
 public:
  explicit Belief(const GraspSet& grasps) : grasps_(grasps) {}
  void observed(const Observation& o) { grasp_(o.arm) = o.grasp; }
  // An arm that missed holds nothing.
  void missed(int arm) { grasp_(arm).reset(); }
  const std::optional<Pose>& of(int arm) const { return grasp_(arm); }
  // More than 0.2 mm or 1 deg from grasp `assumed` of the set.
  bool movedFrom(int arm, int assumed) const;
  // Within `slide_mm` / `roll_deg` of grasp `want` of the set, in its sector.
  bool near(int arm, int want, double slide_mm, double roll_deg) const;
  // The set the plans refer to, its extras the beliefs replans were made from.
  const GraspSet& grasps() const { return grasps_; }
  // A copy of the set with arm's belief added, and the believed state of arm at joints `q`.
  struct Believed {
    GraspSet grasps;
    HybridState state;
  };
  Believed believed(int arm, const Joints& q, const Pose& base) const;
  // A replan from a believed state was followed: its grasps are the set's now.
  void adopt(const GraspSet& grasps) { grasps_ = grasps; }

 private:
  GraspSet grasps_;
  PerArm<std::optional<Pose>> grasp_;
};

}  // namespace nr
