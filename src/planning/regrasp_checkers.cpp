#include "planning/regrasp_checkers.h"

#include <ompl/base/SpaceInformation.h>

#include <array>

#include "world/motion_check.h"

namespace nr {
namespace ob = ompl::base;

RegraspStateValidityChecker::RegraspStateValidityChecker(const ob::SpaceInformationPtr& si,
                                                         const MotionPrimitives& mp,
                                                         SceneQuery& query, CheckCounters& counters)
    : ob::StateValidityChecker(si), mp_(mp), query_(query), counters_(counters) {}

bool RegraspStateValidityChecker::isValid(const ob::State* state) const {
  return isValid(HybridStateSpace::pose(state), HybridStateSpace::heldBy(state));
}

bool RegraspStateValidityChecker::isValid(const Pose& needle, const HeldBy& held) const {
  if (counters_.abandoned()) return false;
  ++counters_.state_checks;
  return mp_.world().checkState(query_, needle, held).ok();
}

RegraspMotionValidator::RegraspMotionValidator(const ob::SpaceInformationPtr& si,
                                               const MotionPrimitives& mp, SceneQuery& query,
                                               CheckCounters& counters)
    : ob::MotionValidator(si), mp_(mp), query_(query), counters_(counters) {}

bool RegraspMotionValidator::check(const Pose& a, const HeldBy& ha, const Pose& b,
                                   const HeldBy& hb) const {
  if (counters_.abandoned()) return false;  // not remembered: it was not checked
  ++counters_.motion_checks;
  // The key of the motion, its two ends in canonical order.
  const bool swap = ha == hb ? MotionPrimitives::poseBefore(b, a) : hb.arm < ha.arm;
  std::array<double, 16> key;
  size_t k = 0;
  for (const auto& [pose, held] : {swap ? std::make_pair(b, hb) : std::make_pair(a, ha),
                                   swap ? std::make_pair(a, ha) : std::make_pair(b, hb)}) {
    const PoseData p = toPoseData(pose);
    for (int i = 0; i < 3; ++i) key[k++] = p.position[i];
    for (int i = 0; i < 4; ++i) key[k++] = p.orientation_wxyz[i];
    key[k++] = held.arm * 1000 + held.grasp;
  }
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    const auto it = cache_.find(key);
    if (it != cache_.end()) {
      ++cache_hits_;
      return it->second;
    }
  }
  const bool ok = checkSamples(a, ha, b, hb);
  std::lock_guard<std::mutex> lock(cache_mutex_);
  cache_.emplace(key, ok);
  return ok;
}

bool RegraspMotionValidator::checkSamples(const Pose& a, const HeldBy& ha, const Pose& b,
                                          const HeldBy& hb) const {
  thread_local std::vector<WorldSample> samples;
  samples.clear();
  MotionFailure f;
  if (ha == hb) {
    const bool swap = MotionPrimitives::poseBefore(b, a);
    f = mp_.transfer(swap ? b : a, swap ? a : b, ha, &samples);
  } else {
    // A handoff leaves the needle where it is.
    if (translationDistance(a, b) > 1e-9 || rotationDistance(a, b) > 1e-9) return false;
    const bool swap = hb.arm < ha.arm;
    f = mp_.handoff(a, swap ? hb : ha, swap ? ha : hb, &samples);
  }
  if (f != MotionFailure::kNone) return false;
  return nr::checkMotion(mp_.world(), query_, samples).ok;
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
