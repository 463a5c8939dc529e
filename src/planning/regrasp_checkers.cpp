#include "planning/regrasp_checkers.h"

#include <ompl/base/SpaceInformation.h>

namespace nr {
namespace ob = ompl::base;

namespace {

// OMPL keeps orientations as quaternions: a state read back is the one written up to rounding.
constexpr double kSameEnd = 1e-9;

}  // namespace

bool ProblemEnds::contains(const Pose& needle, const HeldBy& held) const {
  for (const HybridState& e : states)
    if (e.held == held && translationDistance(e.needle, needle) < kSameEnd &&
        rotationDistance(e.needle, needle) < kSameEnd)
      return true;
  return false;
}

MotionKey motionKey(const Pose& a, const HeldBy& ha, const Pose& b, const HeldBy& hb) {
  // The two ends in canonical order, so that a -> b and b -> a share one key.
  const bool swap = ha == hb ? MotionPrimitives::poseBefore(b, a) : hb.arm < ha.arm;
  MotionKey key;
  size_t k = 0;
  for (const auto& [pose, held] : {swap ? std::make_pair(b, hb) : std::make_pair(a, ha),
                                   swap ? std::make_pair(a, ha) : std::make_pair(b, hb)}) {
    const PoseData p = toPoseData(pose);
    for (int i = 0; i < 3; ++i) key[k++] = p.position[i];
    for (int i = 0; i < 4; ++i) key[k++] = p.orientation_wxyz[i];
    key[k++] = holderKey(held);
  }
  return key;
}

RegraspStateValidityChecker::RegraspStateValidityChecker(const ob::SpaceInformationPtr& si,
                                                         const MotionPrimitives& mp,
                                                         SceneQuery& query, CheckCounters& counters,
                                                         const CancelToken& cancel)
    : ob::StateValidityChecker(si), mp_(mp), query_(query), counters_(counters), cancel_(cancel) {}

bool RegraspStateValidityChecker::isValid(const ob::State* state) const {
  return isValid(HybridStateSpace::pose(state), HybridStateSpace::heldBy(state));
}

bool RegraspStateValidityChecker::isValid(const Pose& needle, const HeldBy& held) const {
  if (cancel_.cancelled()) return false;
  ++counters_.state_checks;
  const bool end = ends_.contains(needle, held);
  if (tether_ && !end && !tether_->holds(needle)) return false;
  const double required = end ? 0.0 : SceneModel::kPlanningClearance;
  return mp_.world().checkState(query_, needle, held, false, nullptr, required).ok();
}

RegraspMotionValidator::RegraspMotionValidator(const ob::SpaceInformationPtr& si,
                                               const MotionPrimitives& mp, SceneQuery& query,
                                               CheckCounters& counters, CancelToken& cancel,
                                               bool plan_routes, long route_after,
                                               const TransferChecker::Partner* partner)
    : ob::MotionValidator(si),
      counters_(counters),
      cancel_(cancel),
      transfers_(mp, query, cancel, partner),
      handoffs_(mp, query, counters.motion_checks, plan_routes, route_after) {}

bool RegraspMotionValidator::check(const Pose& a, const HeldBy& ha, const Pose& b,
                                   const HeldBy& hb) const {
  if (cancel_.cancelled()) return false;  // not remembered: it was not checked
  ++counters_.motion_checks;
  // The trees extend from the start without a state check of the new end: the tether's is here.
  const auto tethered = [this](const Pose& p, const HeldBy& h) {
    return !tether_ || ends_.contains(p, h) || tether_->holds(p);
  };
  if (!tethered(a, ha) || !tethered(b, hb)) return false;
  const MotionKey key = motionKey(a, ha, b, hb);
  MotionAnswer known;
  if (answers_->find(key, &known) && !(known.unrouted && handoffs_.routing())) {
    return known.ok;
  }
  const MotionAnswer found = answer(a, ha, b, hb, key);
  // Cancelled meanwhile, its query answered "collides": the answer is not one.
  if (cancel_.cancelled()) return false;
  answers_->store(key, found);
  return found.ok;
}

MotionAnswer RegraspMotionValidator::answer(const Pose& a, const HeldBy& ha, const Pose& b,
                                            const HeldBy& hb, const MotionKey& key) const {
  if (ha == hb) {
    const bool swap = MotionPrimitives::poseBefore(b, a);
    const Pose& first = swap ? b : a;
    const Pose& last = swap ? a : b;
    MotionAnswer found;
    found.ok = transfers_.check(first, last, ha,
                                MotionEnds{ends_.contains(first, ha), ends_.contains(last, ha)});
    return found;
  }
  // A handoff leaves the needle where it is.
  if (translationDistance(a, b) > kSameEnd || rotationDistance(a, b) > kSameEnd)
    return MotionAnswer{};
  const bool swap = hb.arm < ha.arm;
  const HeldBy& giver = swap ? hb : ha;
  const HeldBy& receiver = swap ? ha : hb;
  // The giver holds at the first sample, the receiver at the last.
  return handoffs_.check(a, giver, receiver,
                         MotionEnds{ends_.contains(a, giver), ends_.contains(a, receiver)}, key);
}

HandoffRoute RegraspMotionValidator::route(const Pose& a, const HeldBy& ha,
                                           const HeldBy& hb) const {
  const MotionKey key = motionKey(a, ha, a, hb);
  MotionAnswer known;
  if (answers_->find(key, &known)) return known.route;
  check(a, ha, a, hb);
  answers_->find(key, &known);
  return known.route;
}

bool RegraspMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const bool ok = check(HybridStateSpace::pose(s1), HybridStateSpace::heldBy(s1),
                        HybridStateSpace::pose(s2), HybridStateSpace::heldBy(s2));
  ++(ok ? valid_ : invalid_);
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
