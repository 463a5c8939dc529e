// Owns validity on OMPL's terms, as thin adapters over the world's one rule: a
// StateValidityChecker for hybrid states (World::checkState) and a MotionValidator that checks
// the samples MotionPrimitives makes for a transfer or handoff (world/motion_check.h). Each pair
// of them serves one planner on one thread and asks its own scene query, given at construction
// (OMPL's RRT-Connect checks from the thread that runs its solve); a long transfer may be checked
// in halves, one on an idle helper thread's query (setHalves).
#pragma once

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include <array>
#include <atomic>
#include <memory>

#include "planning/arm_path_planner.h"
#include "planning/helper_threads.h"
#include "planning/hybrid_state_space.h"
#include "planning/shared_answers.h"
#include "world/motion_check.h"
#include "world/motion_primitives.h"

namespace nr {

// The states a search starts and ends at, which may lie inside the planning clearance.
struct ProblemEnds {
  std::vector<HybridState> states;
  bool contains(const Pose& needle, const HeldBy& held) const;
};

// Counts what one thread of a search asks, for the notes and the benchmark; and a flag that,
// once set, makes every further check answer "invalid" at once (another thread has connected
// the trees, or found the direct way: this one should end at its next check, not after the
// connect loop it is in). A check under way is finished, and what it found is kept.
struct CheckCounters {
  std::atomic<long> state_checks{0}, motion_checks{0};
  const std::atomic<bool>* abandon = nullptr;
  // The query this thread's checks ask, cancelled with them (SceneQuery::setCancel), so that a
  // check under way ends within a query; null while its answers must be real (the first
  // planner thread's, whenever it checks the plan).
  SceneQuery* cancels = nullptr;
  bool abandoned() const { return abandon && abandon->load(std::memory_order_relaxed); }
  // Zero counts, nothing abandoned or cancelled: a new solve.
  void reset() {
    state_checks = 0;
    motion_checks = 0;
    abandonWith(nullptr);
    cancels = nullptr;
  }
  // Abandons the checks, and cancels the query, while `*flag` is set (nullptr: never).
  void abandonWith(const std::atomic<bool>* flag) {
    abandon = flag;
    if (cancels) cancels->setCancel(flag);
  }
};

class RegraspStateValidityChecker : public ompl::base::StateValidityChecker {
 public:
  RegraspStateValidityChecker(const ompl::base::SpaceInformationPtr& si, const MotionPrimitives& mp,
                              SceneQuery& query, CheckCounters& counters);
  bool isValid(const ompl::base::State* state) const override;
  bool isValid(const Pose& needle, const HeldBy& held) const;
  // The problem's start and goal: they may lie inside the clearance (world/motion_check.h).
  void setEnds(const ProblemEnds& ends) { ends_ = ends; }

 private:
  const MotionPrimitives& mp_;
  SceneQuery& query_;
  CheckCounters& counters_;
  ProblemEnds ends_;
};

// What a motion check found.
struct MotionAnswer {
  bool ok = false;
  HandoffRoute route;
  bool unrouted = false;  // failed in a free path that routing could still try
};
// A valid answer is kept over a later invalid one (an invalid one is replaced): two threads may
// check one motion at once, one of them routing it and one not yet.
struct InvalidAnswerReplaced {
  bool operator()(const MotionAnswer& kept, const MotionAnswer&) const { return !kept.ok; }
};
// The answers of one solve's motion checks, kept since RRT-Connect and the simplifier ask some
// motions again; shared by the validators of all threads of a solve, so that the route one
// thread planned for a handoff is the route the plan takes, whichever thread asks for it.
using MotionAnswers = SharedAnswers<std::array<double, 16>, MotionAnswer, InvalidAnswerReplaced>;

class RegraspMotionValidator : public ompl::base::MotionValidator {
 public:
  // With `plan_routes`, a handoff whose straight free path (home <-> pre-grasp) is blocked while
  // the rest holds gets that path planned (ArmPathPlanner, seeded from `seed` and the motion).
  // `answers`: shared with the other threads' validators of the solve (a fresh one if none).
  RegraspMotionValidator(const ompl::base::SpaceInformationPtr& si, const MotionPrimitives& mp,
                         SceneQuery& query, CheckCounters& counters, bool plan_routes = false,
                         unsigned seed = 1, long route_after = 0,
                         std::shared_ptr<MotionAnswers> answers = nullptr);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

  // Checks a motion between two hybrid states given directly; the end states are checked too.
  // Both directions check the same samples in the same order (the canonical one of
  // MotionPrimitives), so they give the same answer; it is kept, since RRT-Connect and the
  // simplifier ask some motions again.
  bool check(const Pose& a, const HeldBy& ha, const Pose& b, const HeldBy& hb) const;
  long cacheHits() const { return answers_->hits(); }
  // The route a valid handoff between these states takes (straight unless it was planned);
  // checks the motion first if it has not been.
  HandoffRoute route(const Pose& a, const HeldBy& ha, const HeldBy& hb) const;
  long routesPlanned() const { return routes_planned_; }
  // Starts a solve: the seed of the routes it plans, and the answers it shares with the solve's
  // other threads (what the last solve found is forgotten).
  void startSolve(unsigned seed, std::shared_ptr<MotionAnswers> answers) {
    seed_ = seed;
    answers_ = std::move(answers);
    routes_planned_ = 0;
  }
  // The problem's start and goal: motions from or to them may begin inside the clearance.
  void setEnds(const ProblemEnds& ends) { ends_ = ends; }

  // A second thread for long transfers, while it is idle (the polish, after the trees): a
  // transfer of at least kHalvedSteps steps is then made and checked in two halves at once, the
  // second half on helper `helper` of `helpers` and its scene `query`; the half that fails first
  // cuts the other short. Its samples are the whole transfer's (they share the middle one) and
  // each half keeps the rule of a motion (world/motion_check.h), so the answer keeps it too.
  // Null: every motion is checked here, whole.
  struct Halves {
    HelperThreads* helpers = nullptr;
    int helper = 0;
    SceneQuery* query = nullptr;
  };
  static constexpr int kHalvedSteps = 32;
  void setHalves(const Halves* halves) { halves_ = halves; }

 private:
  using Answer = MotionAnswers::Answer;
  using Key = MotionAnswers::Key;
  // Counts this thread's motion checks: with several threads, routing starts about as far into
  // the solve's time as with one (each thread asks about as fast).
  bool routing() const { return plan_routes_ && counters_.motion_checks >= route_after_; }
  static Key keyOf(const Pose& a, const HeldBy& ha, const Pose& b, const HeldBy& hb);
  Answer checkSamples(const Pose& a, const HeldBy& ha, const Pose& b, const HeldBy& hb,
                      const Key& key) const;
  Answer checkHandoff(const Pose& at, const HeldBy& giver, const HeldBy& receiver,
                      const Key& key) const;
  // `first` -> `last` in canonical order, of `steps` steps.
  bool transferInHalves(const Pose& first, const Pose& last, const HeldBy& held, int steps,
                        const MotionEnds& ends) const;
  const MotionPrimitives& mp_;
  SceneQuery& query_;
  CheckCounters& counters_;
  bool plan_routes_;
  ProblemEnds ends_;
  unsigned seed_;
  long route_after_;
  std::shared_ptr<MotionAnswers> answers_;
  mutable long routes_planned_ = 0;
  const Halves* halves_ = nullptr;
};

}  // namespace nr
