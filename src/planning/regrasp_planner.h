// Owns one regrasp query on OMPL: builds the hybrid space, its checkers and OMPL's own
// RRT-Connect, solves within a time limit from a seed, and returns the hybrid path with what the
// solve cost. Configurations: the paper's settings, and the project's default. It touches no
// global state: OMPL's log level is the tools' to set, once, on their main thread.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "planning/helper_threads.h"
#include "planning/hybrid_state_space.h"
#include "world/motion_primitives.h"

namespace nr {

struct PlannerConfig {
  std::string name = "default";
  HybridSpaceParams space;
  double range = 100.0;  // RRT-Connect step, in the units of the hybrid distance
  bool simplify = true;  // drop redundant transfers after solving
  // Plan a handoff's free path (home <-> pre-grasp) when the straight one is blocked, once a
  // search has made this many motion checks (most problems are solved before, straight; a
  // count, not a time, so the same seed gives the same plan anywhere).
  bool plan_routes = false;
  long route_after_motion_checks = 0;
  // When the plan spends more handoffs than Table I needs: poses where both end holders hold
  // are tried for a direct way (HybridPathSimplifier::fewestHandoffs), this many at most, in at
  // most this share of the time limit, before the extra handoffs are accepted.
  int fewest_handoff_attempts = 0;
  double fewest_handoff_share = 0.1;
  // And in at most this many times what the search took, or the floor if that is more (the
  // share and the time left still bound it). Where no direct way exists its attempts can cost
  // milliseconds each: one spent 3.9 s of a minute's share after a search of 5 ms. (On the
  // benchmark's 300 problems and 600 others, with one and two planner threads, a way found
  // took at most 3.7 times the search, and 47 ms.)
  double fewest_handoff_search_multiple = 20;
  double fewest_handoff_floor_s = 0.1;
  // A leg of the direct search that the straight transfer cannot make is searched for this long
  // at most: a pose whose leg is hard is one of many.
  double leg_limit_s = 0.1;
  // The polish (reduceHandoffs, then mergeTransfers) takes at most this much of the time left
  // after the search: it is a polish, not a second search. The direct search between them has
  // its own budget, above, and does not spend this one.
  double polish_budget_s = 0.2;
  // Threads on one solve: each grows the same two RRT-Connect trees from its own samples (its
  // own seed), and the first to connect them wins (ParallelRRTConnect). One thread is OMPL's
  // RRT-Connect, deterministic given the seed while none of the budgets in seconds above binds
  // (on a machine slow enough, one does, and the plan is the one that budget allowed); more
  // threads are not.
  int planner_threads = 1;
  MotionResolution resolution;
  static PlannerConfig paper();
  static PlannerConfig defaults();
};

struct PlanningResult {
  bool solved = false;
  double time_s = 0;
  int tree_nodes = 0;
  long state_checks = 0, motion_checks = 0;
  long scene_queries = 0;     // counted, over all threads
  long distance_queries = 0;  // of those, with distances (motion checks)
  int searches = 1;           // threads that searched
  std::vector<HybridState> path;
  // Per step of the path: the route a handoff takes (straight for transfers and most handoffs).
  std::vector<HandoffRoute> routes;
  long routes_planned = 0;   // free paths planned while solving
  bool fewer_found = false;  // the direct search replaced a path with extra handoffs
  int handoffs() const;
};

class RegraspPlanner {
 public:
  RegraspPlanner(const World& ctx, PlannerConfig config = PlannerConfig::defaults());
  ~RegraspPlanner();
  // Ends at the time limit, or early when `stop` becomes true (Ctrl-C in the benchmark). One
  // solve at a time per planner (each thread its own planner).
  PlanningResult solve(const HybridState& start, const HybridState& goal, double time_limit_s,
                       unsigned seed, const std::atomic<bool>* stop = nullptr) const;
  const MotionPrimitives& primitives() const { return primitives_; }
  const PlannerConfig& config() const { return config_; }

 private:
  // One search on as many threads as `queries` (each thread asks its own), and its polish on
  // all of them (the first candidate that checks, in one thread's order). A `leg` is a search
  // between two states of one holder for the direct search: no direct search of its own; its
  // tree stops between iterations once `abandon` is set (another thread found the way).
  PlanningResult search(const std::vector<SceneQuery*>& queries, const HybridState& start,
                        const HybridState& goal, double time_limit_s, unsigned seed,
                        const std::atomic<bool>* stop, bool leg = false,
                        const std::atomic<bool>* abandon = nullptr) const;
  struct SearchThread;
  // A thread's space, checkers and validator, asking `query`, ready for a search.
  SearchThread makeThread(SceneQuery& query) const;
  const World& ctx_;
  PlannerConfig config_;
  MotionPrimitives primitives_;
  // The queries of the threads beyond the first, and the threads (one solve at a time per
  // planner).
  mutable std::vector<std::unique_ptr<SceneQuery>> helper_queries_;
  mutable std::unique_ptr<HelperThreads> helpers_;
  // The last search's threads, one per query, kept for the next (rebuilt for another query).
  mutable std::vector<SearchThread> kept_threads_;
};

}  // namespace nr
