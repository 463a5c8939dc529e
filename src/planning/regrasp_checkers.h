// Owns validity on OMPL's terms: a StateValidityChecker (the needle in the endoscope's view,
// the holder reaches it within joint limits, the other arm is at home, nothing collides but the
// holder's jaws with the needle) and a MotionValidator that checks every sample of a transfer or
// handoff from MotionPrimitives. Both are thread-safe: scene queries come from a per-thread pool.
#pragma once

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include <atomic>

#include "planning/hybrid_state_space.h"
#include "planning/motion_primitives.h"

namespace nr {

// Counts what planning costs, for the notes and the benchmark's cost model.
struct CheckCounters {
  std::atomic<long> state_checks{0}, motion_checks{0}, samples_checked{0};
};

class RegraspStateValidityChecker : public ompl::base::StateValidityChecker {
 public:
  RegraspStateValidityChecker(const ompl::base::SpaceInformationPtr& si, const MotionPrimitives& mp,
                              CheckCounters& counters);
  bool isValid(const ompl::base::State* state) const override;
  bool isValid(const Pose& needle, const HeldBy& held) const;

 private:
  const MotionPrimitives& mp_;
  CheckCounters& counters_;
};

class RegraspMotionValidator : public ompl::base::MotionValidator {
 public:
  RegraspMotionValidator(const ompl::base::SpaceInformationPtr& si, const MotionPrimitives& mp,
                         CheckCounters& counters);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

  // Checks a motion between two hybrid states given directly; the end states are checked too.
  bool check(const Pose& a, const HeldBy& ha, const Pose& b, const HeldBy& hb) const;

 private:
  const MotionPrimitives& mp_;
  CheckCounters& counters_;
};

// Every sample collision-free but for allowed contacts. Used by the motion validator and by
// the independent re-check of finished plans.
bool samplesCollisionFree(SceneQuery& query, const std::vector<WorldSample>& samples,
                          long* checked = nullptr);

}  // namespace nr
