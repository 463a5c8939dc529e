#include "planning/path_polish.h"

#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "core/seeds.h"

namespace nr {

bool PathPolish::polish(std::vector<HybridState>& path, const HybridState& start,
                        const HybridState& goal, unsigned seed, const Budget& budget,
                        const LegSearch* legs) {
  // The polish shares the solve's time limit, and takes at most its own budget of it.
  const SteadyTime deadline = deadlineIn(std::min(budget.time_left(), config_.polish_budget_s));
  reduceHandoffs(path, deadline);
  // What is left of the polish's budget, for the merge: the direct search's time is its own.
  const double polish_left_s = secondsUntil(deadline);
  bool fewer = false;
  if (legs && config_.fewest_handoff_attempts > 0 &&
      countHandoffs(path) > handoffCount(world_.grasps, start.held, goal.held))
    fewer = directSearch(path, seed, budget, *legs);
  // The merge has what reduceHandoffs left of the polish's budget, within the time limit.
  // (Counted from the polish's start, the direct search's time, itself budgeted, was taken from
  // the merge's: on a machine ten times slower than ours the merge was cut short.) With two
  // threads, the others are idle by now and a merge is a few long transfer checks, often one:
  // each is checked on two threads at once (its halves).
  const SteadyTime merge_deadline =
      deadlineIn(std::min(budget.time_left(), std::max(0.0, polish_left_s)));
  SolveThread& first = threads_[0];
  const HybridPathSimplifier merger(world_, *first.checker,
                                    first.paired ? *first.paired : *first.validator, merge_deadline,
                                    &first.cancel);
  merger.mergeTransfers(path);
  return fewer;
}

void PathPolish::reduceHandoffs(std::vector<HybridState>& path, SteadyTime deadline) {
  // Every thread tests candidates, each on its own checkers (the answers are common).
  std::vector<std::unique_ptr<HybridPathSimplifier>> own;
  std::vector<const HybridPathSimplifier*> simplifiers;
  std::vector<CancelToken*> cancels;
  for (size_t i = 0; i < threads_.size(); ++i) {
    SolveThread& t = threads_[i];
    own.push_back(std::make_unique<HybridPathSimplifier>(world_, *t.checker, *t.validator, deadline,
                                                         &t.cancel));
    simplifiers.push_back(own.back().get());
    cancels.push_back(&t.cancel);
  }
  if (threads_.size() > 1) own[0]->setFirstOf(SharedFirstOf(threads_.pool(), simplifiers, cancels));
  own[0]->reduceHandoffs(path);
}

SharedFirstOf::SharedFirstOf(WorkerPool* pool, std::vector<const HybridPathSimplifier*> simplifiers,
                             std::vector<CancelToken*> cancels)
    : pool_(pool), simplifiers_(std::move(simplifiers)), cancels_(std::move(cancels)) {
  if (simplifiers_.size() != cancels_.size() ||
      (simplifiers_.size() > 1 &&
       (!pool_ || pool_->workers() + 1 < static_cast<int>(simplifiers_.size()))))
    throw std::invalid_argument(
        "SharedFirstOf: a simplifier and a token per thread, a worker each");
}

size_t SharedFirstOf::operator()(size_t n, const HybridPathSimplifier::Test& test) const {
  const size_t count = simplifiers_.size();
  if (n < 2 || count < 2) {  // nothing to share
    for (size_t i = 0; i < n; ++i)
      if (test(i, *simplifiers_[0])) return i;
    return n;
  }
  constexpr size_t kNone = static_cast<size_t>(-1);
  std::mutex mutex;
  size_t next = 0, best = n;
  bool failed = false;
  std::vector<size_t> claimed(count, kNone);
  // Each candidate is claimed under the lock (a test costs tens of microseconds), so that which
  // candidates are still being tested is known when the winner is.
  auto work = [&](size_t t) {
    for (;;) {
      size_t i;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (failed || next >= std::min(n, best)) return;
        i = next++;
        claimed[t] = i;
      }
      const bool ok = test(i, *simplifiers_[t]);
      std::lock_guard<std::mutex> lock(mutex);
      claimed[t] = kNone;
      if (ok) {
        best = std::min(best, i);
        return;
      }
    }
  };
  for (size_t t = 1; t < count; ++t) cancels_[t]->reset();
  pool_->run(
      static_cast<int>(count),
      [&](int t) {
        work(static_cast<size_t>(t));
        if (t != 0) return;
        // Every candidate before `best` is tested or being tested; those after it are moot.
        std::lock_guard<std::mutex> lock(mutex);
        for (size_t h = 1; h < count; ++h)
          if (claimed[h] != kNone && claimed[h] > best) cancels_[h]->cancel();
      },
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        failed = true;
      });
  return best;
}

bool PathPolish::directSearch(std::vector<HybridState>& path, unsigned seed, const Budget& budget,
                              const LegSearch& legs) {
  // Its own share of the limit, and in proportion to what the search took (with a floor, for
  // searches of a millisecond): a search for a way the tree did not find.
  const double share =
      std::min({config_.fewest_handoff_share * budget.limit_s,
                std::max(config_.fewest_handoff_floor_s,
                         config_.fewest_handoff_search_multiple * budget.searched_s),
                budget.time_left()});
  const SteadyTime until = deadlineIn(share);
  // The threads share one sequence of poses and one budget: together they try what one thread
  // would (one thread alone, exactly that), sooner. The first to find a way ends the others.
  DirectPoses poses(std::mt19937(seed * kDirectPoseSpread + 7), config_.fewest_handoff_attempts);
  const size_t count = threads_.size();
  std::vector<std::vector<HybridState>> ways(count, path);
  std::vector<char> replaced(count, 0);
  std::atomic<bool> found{false};
  threads_.resetAll();
  auto fewest = [&](int i) {
    SolveThread& t = threads_[static_cast<size_t>(i)];
    const HybridPathSimplifier direct(world_, *t.checker, *t.validator, until, &t.cancel);
    unsigned searched = 0;
    auto connect = [&](const HybridState& a, const HybridState& b, std::vector<HybridState>* out) {
      const double left = secondsUntil(until);
      if (left <= 0) return false;
      const PlanningResult way =
          legs(static_cast<size_t>(i), a, b, std::min(left, config_.leg_limit_s),
               derivedSeed(seed + static_cast<unsigned>(i), ++searched));
      t.counters.state_checks += way.state_checks;
      t.counters.motion_checks += way.motion_checks;
      if (!way.solved || way.handoffs() != 0) return false;
      out->insert(out->end(), way.path.begin() + 1, way.path.end() - 1);
      return true;
    };
    bool none = false;
    if (direct.fewestHandoffs(ways[static_cast<size_t>(i)], poses, connect) &&
        found.compare_exchange_strong(none, true)) {
      replaced[static_cast<size_t>(i)] = 1;
      threads_.cancelAll();
    }
  };
  if (count == 1)
    fewest(0);
  else
    threads_.pool()->run(static_cast<int>(count), fewest, [&] { threads_.cancelAll(); });
  threads_[0].cancel.reset();  // it merges next
  for (size_t i = 0; i < count; ++i)
    if (replaced[i]) {
      path = ways[i];
      return true;
    }
  return false;
}

}  // namespace nr
