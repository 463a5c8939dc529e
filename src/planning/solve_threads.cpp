#include "planning/solve_threads.h"

#include <ompl/base/SpaceInformation.h>

#include "core/seeds.h"

namespace nr {
namespace ob = ompl::base;

SolveThread::SolveThread(const World& world, const PlannerConfig& config,
                         const MotionPrimitives& mp, SceneQuery& q, CancelToken& token,
                         const TransferChecker::Partner* partner)
    : query(q), cancel(token) {
  query.setCancel(&cancel);
  space = std::make_shared<HybridStateSpace>(world, config.space);
  si = std::make_shared<ob::SpaceInformation>(space);
  checker = std::make_shared<RegraspStateValidityChecker>(si, mp, query, counters, cancel);
  validator = std::make_shared<RegraspMotionValidator>(
      si, mp, query, counters, cancel, config.plan_routes, config.route_after_motion_checks);
  if (partner)
    paired = std::make_shared<RegraspMotionValidator>(si, mp, query, counters, cancel,
                                                      config.plan_routes,
                                                      config.route_after_motion_checks, partner);
  si->setStateValidityChecker(checker);
  si->setMotionValidator(validator);
  auto check = checker;
  const CancelToken* moot = &cancel;
  space->setHoldTest([check, moot](const Pose& p, const HeldBy& h) -> std::optional<bool> {
    const bool ok = check->isValid(p, h);
    // A cancelled thread's "does not hold" is not a check; the threads share what they remember.
    if (!ok && moot->cancelled()) return std::nullopt;
    return ok;
  });
  si->setup();
}

SolveThreads::SolveThreads(const World& world, const PlannerConfig& config,
                           const MotionPrimitives& mp, int count, WorkerPool* pool)
    : pool_(pool) {
  for (int i = 0; i < count; ++i) {
    queries_.push_back(std::make_unique<SceneQuery>(world.scene));
    tokens_.push_back(std::make_unique<CancelToken>());
  }
  if (count > 1)
    partner_ = std::make_unique<TransferChecker::Partner>(
        TransferChecker::Partner{pool, queries_[1].get(), tokens_[1].get()});
  for (int i = 0; i < count; ++i)
    threads_.push_back(std::make_unique<SolveThread>(world, config, mp, *queries_[i], *tokens_[i],
                                                     i == 0 ? partner_.get() : nullptr));
}

SolveThreads::SolveThreads(const World& world, const PlannerConfig& config,
                           const MotionPrimitives& mp, SolveThread& on) {
  threads_.push_back(std::make_unique<SolveThread>(world, config, mp, on.query, on.cancel));
}

void SolveThreads::prepare(const HybridState& start, const HybridState& goal, unsigned seed,
                           const std::optional<NeedleTether>& tether) {
  const ProblemEnds ends{{start, goal}};
  // One set of motion answers for all threads, and one seed for the routes they plan: a
  // handoff's route is the same whichever thread checks it first.
  const auto answers = std::make_shared<MotionAnswers>();
  for (size_t i = 0; i < threads_.size(); ++i) {
    SolveThread& t = *threads_[i];
    // The first thread uses the seed itself, as a single search does.
    t.space->setSeed(i == 0 ? seed : derivedSeed(seed, static_cast<unsigned>(i)));
    if (i == 0) {
      t.space->setRoute(start.held, goal.held);
      t.space->forgetHoldAnswers();
    } else {
      t.space->setRoute(*threads_[0]->space);
      t.space->shareHoldAnswers(*threads_[0]->space);
    }
    t.counters.reset();
    for (const auto& v : {t.validator, t.paired}) {
      if (!v) continue;
      v->startSolve(seed, answers);
      v->setEnds(ends);
      v->setTether(tether);
    }
    t.checker->setEnds(ends);
    t.checker->setTether(tether);
    t.space->setTether(tether);
  }
  // A leg's token is its searching thread's, which the direct search re-arms.
  if (!tokens_.empty()) resetAll();
}

}  // namespace nr
