// Owns checking a handoff (the needle still; the receiver leaves home, approaches and closes;
// the giver opens, retreats and goes home) and routing it: when one arm's straight free path
// between home and its pre-grasp is blocked while the rest holds, that path is planned around
// what blocks it (ArmPathPlanner, seeded from the solve's seed and the motion) and the handoff
// is checked again along it.
#pragma once

#include <atomic>
#include <vector>

#include "motion/motion_check.h"
#include "motion/motion_primitives.h"
#include "planning/motion_answers.h"

namespace nr {

class HandoffRouter {
 public:
  // Routing starts once `motion_checks` (the thread's count) reaches `route_after`: most
  // problems are solved before, straight.
  HandoffRouter(const MotionPrimitives& mp, SceneQuery& query,
                const std::atomic<long>& motion_checks, bool plan_routes, long route_after)
      : mp_(mp),
        query_(query),
        motion_checks_(motion_checks),
        plan_routes_(plan_routes),
        route_after_(route_after) {}
  // A new solve: the seed of the routes it plans.
  void startSolve(unsigned seed) {
    seed_ = seed;
    routes_planned_ = 0;
  }
  bool routing() const { return plan_routes_ && motion_checks_ >= route_after_; }
  // The handoff from `giver` to `receiver` at `at` (the lower-numbered arm giving: the
  // canonical direction); `ends` as MotionEnds, `key` the motion's (it seeds the routes);
  // `in_tissue`: a tip handoff's drive (the needle stays in the tissue on its circle).
  MotionAnswer check(const Pose& at, const HeldBy& giver, const HeldBy& receiver,
                     const MotionEnds& ends, const MotionKey& key,
                     const NeedleDrive* in_tissue = nullptr) const;
  long routesPlanned() const { return routes_planned_; }

 private:
  // The part at the needle of the handoff in samples_, and its two free paths.
  bool coreHolds(const HandoffLayout& layout, const HeldBy& giver, const HeldBy& receiver) const;
  MotionCheck freePaths(const HandoffLayout& layout, const HeldBy& giver,
                        const HeldBy& receiver) const;
  // A route for `arm`'s free path around what blocks it, or false.
  bool route(int arm, const Pose& at, const HeldBy& giver, const HeldBy& receiver,
             const MotionKey& key, HandoffRoute* route) const;
  const MotionPrimitives& mp_;
  SceneQuery& query_;
  const std::atomic<long>& motion_checks_;
  bool plan_routes_;
  long route_after_;
  unsigned seed_ = 1;
  mutable long routes_planned_ = 0;
  mutable std::vector<WorldSample> samples_, piece_;  // scratch
};

}  // namespace nr
