// Owns planning one arm's free path in a handoff (between home and its pre-grasp, jaws closed;
// or, in a re-grip, between two pre-grasps)
// when the straight joint-space line is blocked: OMPL's RRT-Connect on the six joints within
// their limits, the other arm holding the needle where it is as an obstacle, then OMPL's
// PathSimplifier. Both are seeded and bounded by iterations, not time, so the same question on
// any machine gets the same route. Every configuration and segment is judged by the world's
// rules (World::check, checkMotion on the segment's samples), as the whole handoff is again
// afterwards.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "motion/motion_primitives.h"

namespace ompl::base {
class SpaceInformation;
}

namespace nr {

struct ArmPathBudget {
  int iterations = 150;     // RRT-Connect iterations
  int shortcut_steps = 30;  // PathSimplifier::shortcutPath attempts
  double range = 0.4;       // RRT-Connect's step in joint space (rad, m mixed)
};

class ArmPathPlanner {
 public:
  ArmPathPlanner(const MotionPrimitives& mp, SceneQuery& query, ArmPathBudget budget = {})
      : mp_(mp), query_(query), budget_(budget) {}
  // Waypoints strictly between home and `to` for `arm`, the rest of the world as in `others`
  // (whose `arm` fields are replaced: jaws closed, holding nothing); nothing when no route was
  // found within the budget.
  std::optional<std::vector<Joints>> plan(int arm, const Joints& to, const WorldSample& others,
                                          unsigned seed) const;
  // The same between `from` and `to` (a re-grip's, from one pre-grasp to the other).
  std::optional<std::vector<Joints>> plan(int arm, const Joints& from, const Joints& to,
                                          const WorldSample& others, unsigned seed) const;
  // plan()'s two halves. found(): RRT-Connect's waypoints as it found them; simplified(): those
  // shortened by the PathSimplifier. plan() is simplified(found()), so a caller that asks for
  // many routes and keeps few, as a search does, can shorten only those it keeps and get the
  // routes plan() would have given them.
  std::optional<std::vector<Joints>> found(int arm, const Joints& from, const Joints& to,
                                           const WorldSample& others, unsigned seed) const;
  std::vector<Joints> simplified(int arm, const Joints& from, const Joints& to,
                                 const std::vector<Joints>& via, const WorldSample& others,
                                 unsigned seed) const;

 private:
  // The joint space with `others` as the obstacles, sampled from `seed`.
  std::shared_ptr<ompl::base::SpaceInformation> space(int arm, const WorldSample& others,
                                                      unsigned seed) const;
  // found() and simplified() in a space already made.
  std::optional<std::vector<Joints>> foundIn(
      const std::shared_ptr<ompl::base::SpaceInformation>& si, const Joints& from,
      const Joints& to) const;
  std::vector<Joints> simplifiedIn(const std::shared_ptr<ompl::base::SpaceInformation>& si,
                                   const Joints& from, const Joints& to,
                                   const std::vector<Joints>& via, unsigned seed) const;
  const MotionPrimitives& mp_;
  SceneQuery& query_;
  ArmPathBudget budget_;
};

}  // namespace nr
