// Owns validity on OMPL's terms, as thin adapters over the world's one rule: a
// StateValidityChecker for hybrid states (World::checkState) and a MotionValidator that looks a
// motion up in the solve's shared answers and otherwise hands it to the TransferChecker or the
// HandoffRouter. Each pair of them serves one thread of a solve: it asks that thread's scene
// query and counts that thread's checks, and while the thread's CancelToken is cancelled it
// answers "invalid" at once and remembers nothing.
#pragma once

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include <atomic>
#include <memory>
#include <vector>

#include "core/cancel_token.h"
#include "planning/handoff_router.h"
#include "planning/hybrid_state_space.h"
#include "planning/motion_answers.h"
#include "planning/transfer_checker.h"

namespace nr {

// The states a search starts and ends at, which may lie inside the planning clearance.
struct ProblemEnds {
  std::vector<HybridState> states;
  bool contains(const Pose& needle, const HeldBy& held) const;
};

// What one thread of a search asks, for the notes and the benchmark.
struct CheckCounters {
  std::atomic<long> state_checks{0}, motion_checks{0};
  void reset() {
    state_checks = 0;
    motion_checks = 0;
  }
};

class RegraspStateValidityChecker : public ompl::base::StateValidityChecker {
 public:
  RegraspStateValidityChecker(const ompl::base::SpaceInformationPtr& si, const MotionPrimitives& mp,
                              SceneQuery& query, CheckCounters& counters,
                              const CancelToken& cancel);
  bool isValid(const ompl::base::State* state) const override;
  bool isValid(const Pose& needle, const HeldBy& held) const;
  // The problem's start and goal: they may lie inside the clearance (world/motion_check.h).
  void setEnds(const ProblemEnds& ends) { ends_ = ends; }
  // A solve's tether (planner_config.h): a state outside it is invalid, but for its ends
  // (the caller's to check: the solve starts where the thread leaves the needle).
  void setTether(const std::optional<NeedleTether>& tether) { tether_ = tether; }

 private:
  const MotionPrimitives& mp_;
  SceneQuery& query_;
  CheckCounters& counters_;
  const CancelToken& cancel_;
  ProblemEnds ends_;
  std::optional<NeedleTether> tether_;
};

class RegraspMotionValidator : public ompl::base::MotionValidator {
 public:
  // With `plan_routes`, a handoff whose straight free path is blocked gets it planned once the
  // thread has made `route_after` motion checks (HandoffRouter). With a `partner`, long
  // transfers are checked in halves on two threads (TransferChecker).
  RegraspMotionValidator(const ompl::base::SpaceInformationPtr& si, const MotionPrimitives& mp,
                         SceneQuery& query, CheckCounters& counters, CancelToken& cancel,
                         bool plan_routes = false, long route_after = 0,
                         const TransferChecker::Partner* partner = nullptr);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

  // Checks a motion between two hybrid states given directly; the end states are checked too.
  // Both directions check the same samples in the same order (the canonical one of
  // MotionPrimitives), so they give the same answer; it is kept in the solve's answers.
  bool check(const Pose& a, const HeldBy& ha, const Pose& b, const HeldBy& hb) const;
  // The route a valid handoff between these states takes (straight unless it was planned);
  // checks the motion first if it has not been.
  HandoffRoute route(const Pose& a, const HeldBy& ha, const HeldBy& hb) const;
  long routesPlanned() const { return handoffs_.routesPlanned(); }
  // Starts a solve: the seed of the routes it plans, and the answers it shares with the solve's
  // other threads (what the last solve found is forgotten).
  void startSolve(unsigned seed, std::shared_ptr<MotionAnswers> answers) {
    handoffs_.startSolve(seed);
    answers_ = std::move(answers);
  }
  // The problem's start and goal: motions from or to them may begin inside the clearance.
  void setEnds(const ProblemEnds& ends) { ends_ = ends; }
  // A solve's tether: a motion to or from a state outside it is invalid (its ends excepted).
  void setTether(const std::optional<NeedleTether>& tether) { tether_ = tether; }

 private:
  MotionAnswer answer(const Pose& a, const HeldBy& ha, const Pose& b, const HeldBy& hb,
                      const MotionKey& key) const;
  CheckCounters& counters_;
  const CancelToken& cancel_;
  ProblemEnds ends_;
  std::optional<NeedleTether> tether_;
  std::shared_ptr<MotionAnswers> answers_ = std::make_shared<MotionAnswers>();
  TransferChecker transfers_;
  HandoffRouter handoffs_;
};

}  // namespace nr
