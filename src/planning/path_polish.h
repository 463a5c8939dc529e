// Owns the polish of a solved hybrid path, on every thread of its solve:
//   1. fewer handoffs where the path spends more between two of its states than their holders
//      need (HybridPathSimplifier::reduceHandoffs), its candidates tested on all threads, the
//      first in serial order winning, as one thread would find it;
//   2. when the path still spends more than Table I needs between its ends, the direct search
//      for a pose where exactly the needed handoffs can happen (fewestHandoffs on all threads,
//      the first to find one ending the others; a leg the straight transfer cannot make is
//      searched like a problem of its own, briefly);
//   3. the merge of chains of transfers under one holder, long transfers checked in halves on
//      two threads when there are two.
// Steps 1 and 3 share the polish's budget (PlannerConfig::polish_budget_s); step 2 has its own.
#pragma once

#include <functional>
#include <vector>

#include "planning/deadline.h"
#include "planning/hybrid_path_simplifier.h"
#include "planning/planner_config.h"
#include "planning/solve_threads.h"

namespace nr {

// A HybridPathSimplifier::FirstOf that tests candidates on every thread of a solve, each on its
// own simplifier: thread 0 on the caller, thread i on worker i - 1 of `pool`. Whichever thread
// tests which candidate, the first in serial order that holds wins, as in the serial loop. Once
// the caller's thread is done, a thread still testing a candidate after the winner is cancelled
// (`cancels[i]`), so that it ends within a query; each thread's token is re-armed before it gets
// candidates. Two threads may still answer one candidate differently: whether a handoff's free
// path is planned depends on how many checks that thread has made, and a test begun after the
// polish's deadline fails; the path is then valid but not always the one one thread would make.
class SharedFirstOf {
 public:
  SharedFirstOf(WorkerPool* pool, std::vector<const HybridPathSimplifier*> simplifiers,
                std::vector<CancelToken*> cancels);
  size_t operator()(size_t n, const HybridPathSimplifier::Test& test) const;

 private:
  WorkerPool* pool_;
  std::vector<const HybridPathSimplifier*> simplifiers_;
  std::vector<CancelToken*> cancels_;
};

class PathPolish {
 public:
  // A leg of the direct search between two states of one holder, searched on thread `thread`
  // within `limit_s` from `seed`.
  using LegSearch = std::function<PlanningResult(
      size_t thread, const HybridState& a, const HybridState& b, double limit_s, unsigned seed)>;
  struct Budget {
    std::function<double()> time_left;  // of the solve's time limit
    double limit_s = 0;                 // the solve's time limit
    double searched_s = 0;              // what the tree search took
  };

  PathPolish(const World& world, const PlannerConfig& config, SolveThreads& threads)
      : world_(world), config_(config), threads_(threads) {}
  // Polishes `path` (from `start` to `goal`); without `legs`, no direct search (a leg's own
  // polish). Returns whether the direct search replaced the path.
  bool polish(std::vector<HybridState>& path, const HybridState& start, const HybridState& goal,
              unsigned seed, const Budget& budget, const LegSearch* legs);

 private:
  void reduceHandoffs(std::vector<HybridState>& path, SteadyTime deadline);
  bool directSearch(std::vector<HybridState>& path, unsigned seed, const Budget& budget,
                    const LegSearch& legs);
  const World& world_;
  const PlannerConfig& config_;
  SolveThreads& threads_;
};

}  // namespace nr
