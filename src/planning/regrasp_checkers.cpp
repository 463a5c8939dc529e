#include "planning/regrasp_checkers.h"

#include <ompl/base/SpaceInformation.h>

#include "world/motion_check.h"

namespace nr {
namespace ob = ompl::base;

RegraspStateValidityChecker::RegraspStateValidityChecker(const ob::SpaceInformationPtr& si,
                                                         const MotionPrimitives& mp,
                                                         CheckCounters& counters)
    : ob::StateValidityChecker(si), mp_(mp), counters_(counters) {}

bool RegraspStateValidityChecker::isValid(const ob::State* state) const {
  return isValid(HybridStateSpace::pose(state), HybridStateSpace::heldBy(state));
}

bool RegraspStateValidityChecker::isValid(const Pose& needle, const HeldBy& held) const {
  ++counters_.state_checks;
  return mp_.world().checkState(needle, held).ok();
}

RegraspMotionValidator::RegraspMotionValidator(const ob::SpaceInformationPtr& si,
                                               const MotionPrimitives& mp, CheckCounters& counters)
    : ob::MotionValidator(si), mp_(mp), counters_(counters) {}

bool RegraspMotionValidator::check(const Pose& a, const HeldBy& ha, const Pose& b,
                                   const HeldBy& hb) const {
  ++counters_.motion_checks;
  thread_local std::vector<WorldSample> samples;
  samples.clear();
  MotionFailure f;
  if (ha == hb) {
    f = mp_.transfer(a, b, ha, &samples);
  } else {
    // A handoff leaves the needle where it is.
    if (translationDistance(a, b) > 1e-9 || rotationDistance(a, b) > 1e-9) return false;
    f = mp_.handoff(a, ha, hb, &samples);
  }
  if (f != MotionFailure::kNone) return false;
  return nr::checkMotion(mp_.world(), samples).ok;
}

bool RegraspMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const bool ok = check(HybridStateSpace::pose(s1), HybridStateSpace::heldBy(s1),
                        HybridStateSpace::pose(s2), HybridStateSpace::heldBy(s2));
  if (ok)
    ++valid_;
  else
    ++invalid_;
  return ok;
}

bool RegraspMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                         std::pair<ob::State*, double>& lastValid) const {
  // RRT-Connect never asks where a motion fails; answer conservatively with the start.
  const bool ok = checkMotion(s1, s2);
  if (!ok) {
    if (lastValid.first) si_->copyState(lastValid.first, s1);
    lastValid.second = 0.0;
  }
  return ok;
}

}  // namespace nr
