#include "planning/regrasp_checkers.h"

#include <ompl/base/SpaceInformation.h>

#include <algorithm>

namespace nr {
namespace ob = ompl::base;

bool samplesCollisionFree(SceneQuery& query, const std::vector<WorldSample>& samples,
                          long* checked) {
  // Coarse-to-fine order: a colliding motion usually collides over a stretch, so probing the
  // middle first, then quarters, finds it after a few queries instead of after half of them.
  const size_t n = samples.size();
  if (n == 0) return true;
  std::vector<char> done(n, 0);
  long count = 0;
  bool ok = true;
  for (size_t stride = std::max<size_t>(1, n / 2);; stride /= 2) {
    for (size_t i = 0; i < n && ok; i += stride) {
      if (done[i]) continue;
      done[i] = 1;
      ++count;
      if (query.inCollision(samples[i].config(), samples[i].allowed())) ok = false;
    }
    if (!ok || stride == 1) break;
  }
  if (checked) *checked += count;
  return ok;
}

RegraspStateValidityChecker::RegraspStateValidityChecker(const ob::SpaceInformationPtr& si,
                                                         const MotionPrimitives& mp,
                                                         CheckCounters& counters)
    : ob::StateValidityChecker(si), mp_(mp), counters_(counters) {}

bool RegraspStateValidityChecker::isValid(const ob::State* state) const {
  return isValid(HybridStateSpace::pose(state), HybridStateSpace::heldBy(state));
}

bool RegraspStateValidityChecker::isValid(const Pose& needle, const HeldBy& held) const {
  ++counters_.state_checks;
  if (!mp_.context().grasps.contains(held.grasp) || (held.arm != 1 && held.arm != 2)) return false;
  if (!mp_.context().needleInView(needle)) return false;
  const IkResult ik = mp_.holdingJoints(held.arm, needle, held.grasp);
  if (!ik.ok()) return false;
  SceneConfig c;
  c.q[held.arm - 1] = ik.q;
  c.needle = needle;
  return !mp_.context().queries.local().inCollision(c, AllowedContacts::holding(held.arm));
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
    // Interpolated from the lexicographically smaller end, so that a -> b and b -> a query
    // bit-identical samples and cannot disagree on a borderline contact.
    const Eigen::Vector3d& ta = a.translation();
    const Eigen::Vector3d& tb = b.translation();
    const bool swap =
        std::lexicographical_compare(tb.data(), tb.data() + 3, ta.data(), ta.data() + 3);
    f = swap ? mp_.transfer(b, a, ha, &samples) : mp_.transfer(a, b, ha, &samples);
  } else {
    // A handoff leaves the needle where it is.
    if (translationDistance(a, b) > 1e-9 || rotationDistance(a, b) > 1e-9) return false;
    // Checked in a fixed order of the two holders: the samples form the same set either way
    // (approach is retreat backwards), and the order makes the answer identical too.
    const bool forward = ha.arm < hb.arm;
    f = forward ? mp_.handoff(a, ha, hb, &samples) : mp_.handoff(a, hb, ha, &samples);
  }
  if (f != MotionFailure::kNone) return false;
  long checked = 0;
  const bool ok = samplesCollisionFree(mp_.context().queries.local(), samples, &checked);
  counters_.samples_checked += checked;
  return ok;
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
