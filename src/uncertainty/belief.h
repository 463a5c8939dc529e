// Owns the closed loop's belief: per arm, the grasp its looks since its last closure say it holds
// (their weighted mean: one look is the latest observation), how precise that is, whether it has
// moved from the grasp a plan assumes, and the believed state of a holder, whose grasp joins the
// loop's grasp set as an extra one (in general none of the 148) only when a replan is made from
// it.
#pragma once

#include <optional>
#include <vector>

#include "core/plan.h"
#include "simulation/observation.h"

namespace nr {

// What a series of looks at one grasp says: the mean of their estimates, each weighted by the
// inverse variance of the needle point it puts worst (an exact look decides alone), and how far
// that mean may put a point of the needle, at one standard deviation.
struct FusedGrasp {
  Pose grasp = Pose::Identity();
  double point_sigma_m = 0;
};
FusedGrasp fuseLooks(const std::vector<Observation>& looks);

class Belief {
 public:
  explicit Belief(const GraspSet& grasps) : grasps_(grasps) {}
  // The first look after a closure (or at the start): what the arm held before is forgotten.
  // A look that did not see the grasp gives the grasp meant, with the closure's spread.
  void observed(const Observation& o);
  // One more look at the grasp the arm still holds; one that did not see it changes nothing.
  void lookedAgain(const Observation& o);
  // An arm that missed holds nothing.
  void missed(int arm);
  const std::optional<Pose>& of(int arm) const { return grasp_(arm); }
  // How many looks the belief of `arm` rests on, and how far it may put a point of the needle.
  int looks(int arm) const { return static_cast<int>(looks_(arm).size()); }
  // Whether a look since arm's closure saw its grasp (otherwise the belief is the grasp meant).
  bool seen(int arm) const {
    for (const Observation& o : looks_(arm))
      if (o.seen) return true;
    return false;
  }
  double pointSigma(int arm) const { return sigma_(arm); }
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
  void fuse(int arm);
  GraspSet grasps_;
  PerArm<std::vector<Observation>> looks_;
  PerArm<std::optional<Pose>> grasp_;
  PerArm<double> sigma_;
};

}  // namespace nr
